#include "pipeline/control/movement_plan.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "pipeline/core/error.h"

namespace msk {
namespace {


void Positive(double v, const std::string& field) {
  if (!(v > 0) || !std::isfinite(v)) throw InputError("", field, "expected a number > 0, got " + FormatNumber(v));
}

// Number of samples k·h ≤ duration (+1 for t = 0), tolerant to round-off in duration/h.
int SamplesUpTo(double duration, double h) { return static_cast<int>(std::floor(duration / h + 1e-9)) + 1; }

// IK errors with the movement's name: NumericalError prefixed, InputError at /movements/<name>.
template <typename Solve>
auto WithContext(const std::string& movement, Solve&& solve) {
  try {
    return solve();
  } catch (const NumericalError& e) {
    throw NumericalError("movement " + movement + ": " + e.what());
  } catch (const InputError& e) {
    throw InputError(e.file(), "/movements/" + movement, e.what());
  }
}

const PoseVector kInitialWeight = (PoseVector() << 1, 1, 1, 1, 1, 0).finished();  // θz free

}  // namespace

void MovementPlanOptions::validate() const {
  Positive(sample_interval, "sample_interval");
  Positive(peg_radius, "peg_radius");
  for (int c = 0; c < 5; ++c)
    if (!std::isfinite(initial_pose[c]))
      throw InputError("", "initial_pose/" + PoseComponentNames()[c], "expected a finite number");
  Positive(approach.speed, "approach/speed");
  if (!(approach.stop_above_contact >= 0) || !std::isfinite(approach.stop_above_contact))
    throw InputError("", "approach/stop_above_contact", "expected a height >= 0 m");
  Positive(approach.ramp_time, "approach/ramp_time");
  for (const auto& [name, b] : {std::make_pair("theta_x", theta_x), std::make_pair("theta_y", theta_y)}) {
    if (b.centre && !b.centre->allFinite()) throw InputError("", std::string(name) + "/centre", "expected finite angles");
    Positive(b.amplitude, std::string(name) + "/amplitude");
    Positive(b.duration, std::string(name) + "/duration");
    if (b.duration < 4 * sample_interval)
      throw InputError("", std::string(name) + "/duration", "expected at least 4 samples");
  }
  for (int j : held_joints)
    if (j < 0) throw InputError("", "held_joints", "expected joint indices >= 0");
  if (basic_position && !basic_position->allFinite())
    throw InputError("", "basic_position", "expected a finite position [m]");
  if (!(basic_start_lift >= 0) || !std::isfinite(basic_start_lift))
    throw InputError("", "basic_start_lift", "expected a height >= 0 m");
}

Eigen::VectorXd Movement::time() const {
  Eigen::VectorXd t(targets.num_samples());
  for (int k = 0; k < t.size(); ++k) t[k] = k * targets.dt;
  return t;
}

double LowestPointHeight(const PoseVector& pose, double peg_radius) {
  const double cos_tilt = std::cos(pose[kPoseThetaX]) * std::cos(pose[kPoseThetaY]);
  const double sin_tilt = std::sqrt(std::max(0.0, 1 - cos_tilt * cos_tilt));
  return pose[kPoseZ] - peg_radius * sin_tilt;
}

IkTargets PlanApproach(const MovementPlanOptions& o) {
  o.validate();
  const double h = o.sample_interval, v = o.approach.speed;
  const double travel = LowestPointHeight(o.initial_pose, o.peg_radius) - o.approach.stop_above_contact;
  if (!(travel > 0))
    throw InputError("", "initial_state",
                     "the peg's lowest point starts " + FormatNumber(travel + o.approach.stop_above_contact) +
                         " m above the hole's top face, not above the approach's stop height " +
                         FormatNumber(o.approach.stop_above_contact) + " m");
  const double ramp = std::min(o.approach.ramp_time, 2 * travel / v);
  const double duration = ramp + (travel - 0.5 * v * ramp) / v;
  const int n = SamplesUpTo(duration, h);
  if (n < 4)
    throw InputError("", "approach/speed", "the approach lasts " + FormatNumber(duration) +
                                               " s: fewer than 4 samples at the controller rate");
  IkTargets t;
  t.dt = h;
  t.pose.resize(n, 6);
  for (int k = 0; k < n; ++k) {
    const double time = k * h;
    double distance;
    if (time < ramp) {
      const double s = time / ramp, s4 = s * s * s * s;
      distance = ramp * s4 * (s * s - 3 * s + 2.5);
    } else {
      distance = 0.5 * ramp + (time - ramp);
    }
    t.pose.row(k) = o.initial_pose.transpose();
    t.pose(k, kPoseZ) = o.initial_pose[kPoseZ] - v * distance;
    t.pose(k, kPoseThetaZ) = 0;  // free
  }
  t.pose_weight << 1, 1, 1, 1, 1, 0;
  return t;
}

IkTargets PlanBasicMovement(const MovementPlanOptions& o, int axis, const PoseVector& start,
                            const Eigen::VectorXd& q0) {
  o.validate();
  MSK_DEMAND(axis == kPoseThetaX || axis == kPoseThetaY, "basic movements rotate about x or y");
  const BasicMovementOptions& b = axis == kPoseThetaX ? o.theta_x : o.theta_y;
  const RestToRestPath profile = MakeBasicProfile(b.profile, b.amplitude, b.duration);
  const double h = o.sample_interval;
  const int n = SamplesUpTo(b.duration, h);
  IkTargets t;
  t.dt = h;
  t.pose.resize(n, 6);
  for (int k = 0; k < n; ++k) {
    t.pose.row(k) = start.transpose();
    t.pose(k, axis) = start[axis] + profile.Evaluate(k * h).position;
  }
  t.pose_weight << 0, 0, 0, 1, 1, 1;
  const int nq = static_cast<int>(q0.size());
  t.joint_weight = Eigen::VectorXd::Zero(nq);
  for (int j : o.held_joints) {
    if (j >= nq) throw InputError("", "held_joints", "joint index " + std::to_string(j) + " >= " + std::to_string(nq));
    t.joint_weight[j] = 1;
  }
  t.joint_target = q0.transpose().replicate(n, 1);
  return t;
}

Movement SolveApproach(const PoseKinematics& kinematics, const MovementPlanOptions& options,
                       const IkOptions& ik_options, const Eigen::VectorXd& seed, Eigen::VectorXd* initial_q) {
  options.validate();
  const Eigen::VectorXd q0 = WithContext("initial_state", [&] {
    return SolvePoseIk(kinematics, options.initial_pose, kInitialWeight, seed, ik_options);
  });
  Movement approach;
  approach.name = "approach";
  approach.targets = WithContext("approach", [&] { return PlanApproach(options); });
  approach.solution = WithContext("approach", [&] { return SolveTrajectoryIk(kinematics, approach.targets, q0, ik_options); });
  if (initial_q) *initial_q = q0;
  return approach;
}

MovementSet PlanMovements(const PoseKinematics& kinematics, const MovementPlanOptions& options,
                          const IkOptions& ik_options, const Eigen::VectorXd& seed) {
  options.validate();
  MovementSet set;
  Movement approach = SolveApproach(kinematics, options, ik_options, seed, &set.initial_q);
  PoseVector raised = options.initial_pose;
  if (options.basic_position) raised.head<3>() = *options.basic_position;
  raised[kPoseZ] += options.basic_start_lift;
  set.basic_start_q = WithContext("basic_start", [&] {
    return SolvePoseIk(kinematics, raised, kInitialWeight, set.initial_q, ik_options);
  });
  // Each basic movement starts at rest at its centre pose.
  auto centre_q = [&](const std::string& name, const BasicMovementOptions& b) -> Eigen::VectorXd {
    if (!b.centre) return set.basic_start_q;
    PoseVector centre = raised;
    centre[kPoseThetaX] = (*b.centre)[0];
    centre[kPoseThetaY] = (*b.centre)[1];
    return WithContext(name, [&] { return SolvePoseIk(kinematics, centre, kInitialWeight, set.basic_start_q, ik_options); });
  };
  set.theta_x_start_q = centre_q("theta_x", options.theta_x);
  set.theta_y_start_q = centre_q("theta_y", options.theta_y);

  set.movements.push_back(std::move(approach));
  for (int axis : {static_cast<int>(kPoseThetaX), static_cast<int>(kPoseThetaY)}) {
    Movement m;
    m.name = axis == kPoseThetaX ? "theta_x" : "theta_y";
    const Eigen::VectorXd& q_b = axis == kPoseThetaX ? set.theta_x_start_q : set.theta_y_start_q;
    m.targets = PlanBasicMovement(options, axis, kinematics.Pose(q_b), q_b);
    m.solution = WithContext(m.name, [&] {
      return SolveTrajectoryIk(kinematics, m.targets, q_b, ik_options);
    });
    set.movements.push_back(std::move(m));
  }
  set.min_lowest_point_height = std::numeric_limits<double>::infinity();
  set.min_basic_lowest_point_height = std::numeric_limits<double>::infinity();
  for (const Movement& m : set.movements) {
    for (Eigen::Index k = 0; k < m.solution.pose.rows(); ++k) {
      const double low = LowestPointHeight(m.solution.pose.row(k).transpose(), options.peg_radius);
      set.min_lowest_point_height = std::min(set.min_lowest_point_height, low);
      if (m.name != "approach") set.min_basic_lowest_point_height = std::min(set.min_basic_lowest_point_height, low);
    }
  }
  if (set.min_basic_lowest_point_height < options.approach.stop_above_contact)
    throw InputError("", "basic_start_lift",
                     "the basic movements bring the peg's lowest point to " +
                         FormatNumber(set.min_basic_lowest_point_height) + " m above the hole's top face, below " +
                         FormatNumber(options.approach.stop_above_contact) + " m: raise basic_start_lift (" +
                         FormatNumber(options.basic_start_lift) + " m) so they stay contact-free");
  return set;
}

Eigen::VectorXd LimitSpringMargins(const Eigen::MatrixXd& q, const Eigen::VectorXd& lower_limit,
                                   const Eigen::VectorXd& upper_limit) {
  MSK_DEMAND(q.cols() == lower_limit.size() && q.cols() == upper_limit.size() && q.rows() > 0,
             "LimitSpringMargins: sizes");
  Eigen::VectorXd margin(q.cols());
  for (Eigen::Index c = 0; c < q.cols(); ++c)
    margin[c] = std::min(q.col(c).minCoeff() - lower_limit[c], upper_limit[c] - q.col(c).maxCoeff());
  return margin;
}

}  // namespace msk
