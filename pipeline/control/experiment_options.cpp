#include "pipeline/control/experiment_options.h"

namespace msk {

MovementPlanOptions MovementPlanOptionsFrom(const Experiment& e, double peg_radius) {
  MovementPlanOptions o;
  o.sample_interval = 1.0 / e.controller_rate;
  o.initial_pose << e.initial_position[0], e.initial_position[1], e.initial_position[2],
      e.initial_orientation[0], e.initial_orientation[1], e.initial_orientation[2];
  o.peg_radius = peg_radius;
  o.approach.speed = e.approach_speed;
  o.approach.stop_above_contact = e.approach_stop_above_contact;
  for (const auto& [from, to] : {std::make_pair(&e.theta_x, &o.theta_x), std::make_pair(&e.theta_y, &o.theta_y)}) {
    to->amplitude = from->amplitude;
    to->duration = from->duration;
    to->centre = Eigen::Vector2d(from->centre[0], from->centre[1]);
  }
  if (e.basic_position) o.basic_position = Eigen::Vector3d((*e.basic_position)[0], (*e.basic_position)[1], (*e.basic_position)[2]);
  return o;
}

IkOptions IkOptionsFrom(const Experiment& e) {
  IkOptions o;
  o.position_weight = e.ik.position_weight;
  o.orientation_weight = e.ik.orientation_weight;
  o.joint_weight = e.ik.orientation_weight;
  o.smoothness_weight = e.ik.smoothness_weight;
  o.max_iterations = e.ik.max_iterations;
  o.max_position_residual = e.ik.max_position_residual;
  o.max_orientation_residual = e.ik.max_orientation_residual;
  o.max_joint_residual = e.ik.max_orientation_residual;
  return o;
}

CmcOptions CmcOptionsFrom(const Experiment& e) {
  CmcOptions o;
  o.window = e.cmc.window;
  o.kp = e.cmc.kp;
  o.kv = e.cmc.kv;
  o.optimizer.excitation_min = e.cmc.excitation_min;
  o.optimizer.excitation_max = e.cmc.excitation_max;
  o.reserve_optimal_torque = e.cmc.reserve_optimal_torque;
  return o;
}

}  // namespace msk
