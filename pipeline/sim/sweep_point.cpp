#include "pipeline/model/simbody_guard.h"

#include "pipeline/sim/sweep_point.h"

#include <cmath>
#include <memory>

#include "pipeline/control/arm_plant.h"
#include "pipeline/core/error.h"
#include "pipeline/kinematics/arm_kinematics.h"
#include "pipeline/model/arm.h"
#include "pipeline/sim/assembly_options.h"
#include "pipeline/sim/assembly_trial.h"

namespace msk {
namespace {

// The approach as msk-cmc sees it after movements.h5: sampled at t_k = k·h, its dt computed
// from the stored times (bit-identical to the shipped pipeline's).
JointTrajectory ApproachTrajectory(const Movement& approach) {
  const Eigen::VectorXd t = approach.time();
  JointTrajectory m;
  m.q = approach.solution.q;
  m.qdot = approach.solution.qdot;
  m.qddot = approach.solution.qddot;
  m.dt = (t[t.size() - 1] - t[0]) / static_cast<double>(t.size() - 1);
  return m;
}

// The model with the hole translated by `offset` along its own x and y axes: a peg at c in
// the old hole frame is at c − offset in the new one.
ModelSpec WithHoleMoved(ModelSpec spec, const Eigen::Vector2d& offset) {
  FrameTransform& h = spec.hole.in_ground;
  for (int i = 0; i < 3; ++i) h.origin[i] += h.rotation[i][0] * offset.x() + h.rotation[i][1] * offset.y();
  return spec;
}

}  // namespace

SweepPointResult RunSweepPoint(const SweepPoint& point, const SweepContext& c) {
  SweepPointResult r;
  const Arm arm(c.model);
  Movement approach;
  CmcResult cmc;
  try {
    MovementPlanOptions plan = c.plan;
    plan.initial_pose = point.arm_pose;
    const ArmPoseKinematics kinematics(arm);
    Eigen::VectorXd q0;
    approach = SolveApproach(kinematics, plan, c.ik, arm.q(arm.DefaultState()), &q0);
    r.start_q = q0;
  } catch (const Error& e) {  // NumericalError or InputError of the IK: not reachable
    r.status = "start-unreachable";
    r.message = e.what();
    return r;
  }
  Condition condition;
  condition.name = point.feedback;
  condition.feedback = point.feedback;
  AssemblyControllerOptions o = AssemblyOptionsFrom(c.experiment, condition);
  o.W = c.W_C;
  o.G = Eigen::Matrix2d::Identity();
  o.dysfunctional.assign(static_cast<size_t>(arm.num_muscles()), false);
  for (int m : point.dysfunctional) o.dysfunctional[static_cast<size_t>(m)] = true;
  ApproachResult stage1;
  std::unique_ptr<Arm> trial_arm;  // the arm with the hole moved (sweep_grid.h), from stage 1 on
  try {
    ArmPlant plant(arm);
    cmc = RunCmc(plant, ApproachTrajectory(approach), c.cmc);
    r.start_q = cmc.q.row(0).transpose();  // what the trial starts from (as msk-trials' /initial_q)
    trial_arm = std::make_unique<Arm>(WithHoleMoved(c.model, point.hole_offset));
    const SimTK::State initial = RestingStartState(*trial_arm, cmc.q.row(0).transpose(), cmc.activation.col(0),
                                                   cmc.excitation.col(0), "approach");
    stage1 = RunApproach(*trial_arm, initial, cmc.excitation, o);
  } catch (const NumericalError& e) {
    r.status = "approach-failed";
    r.message = e.what();
    return r;
  }
  r.touched = stage1.touched;
  r.touch_pose = PegPoseVector(trial_arm->PegPoseInHole(stage1.final_state));
  Eigen::VectorXd u0;
  try {
    u0 = TonicExcitation(*trial_arm, stage1, o);
  } catch (const NumericalError& e) {
    r.status = "trial-failed";
    r.message = e.what();
    return r;
  }
  const int N = LearningTicks(o);
  const double clearance = trial_arm->geometry().hole_radius - trial_arm->geometry().peg_radius;
  const std::vector<const StageGains*> gains_of_tick = GainsOfTicks(o);
  LearningWindow previous;
  for (int k = 1; k <= point.controller.trials(); ++k) {
    Eigen::MatrixXd h_ff = Eigen::MatrixXd::Zero(N, 2);
    if (point.controller.learned)
      h_ff = c.learned_h_ff.at(point.feedback);
    else if (k > 1)
      h_ff = NextFeedforward(previous, gains_of_tick, o, k, c.experiment.ilc_q_filter_hz,
                             c.experiment.ilc_learn_above_depth);  // Eq. 33–34, Q
    AssemblyTrialResult trial;
    try {
      trial = RunAssemblyTrial(*trial_arm, stage1, o, h_ff, u0);
    } catch (const NumericalError& e) {  // e.g. the posture hold finds no excitation: this point fails
      // Recorded as a failed trial of its own, so that the point's last trial is this one.
      AssemblyTrialMetrics failed;
      failed.status = r.status = "trial-failed";
      failed.insertion_depth = failed.mean_orientation_error = failed.max_penetration = std::nan("");
      r.trials.push_back(failed);
      r.message = "trial " + std::to_string(k) + ": " + e.what();
      return r;
    }
    r.trials.push_back(ComputeTrialMetrics(trial, c.experiment.success_depth, clearance));
    r.final_pose = trial.record.pose.row(trial.record.rows() - 1).transpose();
    r.status = r.trials.back().status;
    r.message = r.status == "completed" ? "" : trial.summary.message;
    previous = std::move(trial.window);
  }
  return r;
}

}  // namespace msk
