// The prescribed movements CMC turns into activations (docs/method.md §2 stage 1, §3), as
// task-space peg-pose targets sampled at the controller rate, and their joint-space form by
// whole-trajectory inverse kinematics (pipeline/kinematics/inverse_kinematics.h).
//
// Poses are [x, y, z, θx, θy, θz] of the peg's bottom-face centre in the hole frame
// (pose_kinematics.h; m, rad). Samples t_k = k·h, h = sample_interval (1/controller rate).
//
// approach (Eq. 10–11): from the experiment's initial state straight down along −z with
//   x, y, θx, θy fixed (θz free: the peg is a cylinder, and 5 DoF cannot pin 6 numbers):
//     z(t) = z₀ − V·D(t),  D(t) = T_r·(σ⁶ − 3σ⁵ + 2.5σ⁴), σ = t/T_r   for t < T_r
//                           D(t) = T_r/2 + (t − T_r)                for t ≥ T_r
//   i.e. the speed rises from rest to V with the minimum-jerk blend (Eq. 13) over the ramp
//   T_r and then stays V. It stops when the peg's lowest point, z − r·sin(tilt) with
//   tilt = acos(cos θx·cos θy) (peg_hole_geometry.h), is `stop_above_contact` above the
//   hole's top face (the last sample at or before that instant; the peg still moves at V,
//   as stage 2 keeps moving down). If the travel is shorter than the ramp's V·T_r/2 the ramp
//   is shortened to 2·travel/V.
// theta_x / theta_y (§3 basic movements): from the posture q_b that puts the peg at the
//   initial state (or `basic_position`, if set) raised by `basic_start_lift`, with the movement's centre orientation if it
//   has one (IK, θz free; one q_b per movement), θx (resp. θy) follows
//   θ₀ + the basic profile of minimum_jerk.h (default 0 → +A → −A → 0, "accelerating in both
//   directions") while the other two orientation angles stay at their values at q_b and the
//   shoulder and elbow are held at q_b; the position is free (weights 0): 3 orientation +
//   2 joint targets pin the 5 DoF. Rotating the wrist moves the peg: from the initial state
//   itself a ±10° θy swing brings the lowest point to 0.39 mm above the top face on the
//   arm16 model, so the default lift is 10 mm, and a plan whose basic movements bring the
//   lowest point below `stop_above_contact` is refused (InputError naming basic_start_lift):
//   the basic movements must be contact-free.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "pipeline/control/minimum_jerk.h"
#include "pipeline/kinematics/inverse_kinematics.h"

namespace msk {

struct ApproachOptions {
  double speed = 0.010;               // V [m/s]
  double stop_above_contact = 0.5e-3; // lowest point above the top face at the end [m]
  double ramp_time = 0.2;             // T_r [s], speed ramp from rest
};

struct BasicMovementOptions {
  double amplitude = 10 * 0.017453292519943295;  // A [rad]
  double duration = 4.0;                         // [s]
  BasicProfile profile = BasicProfile::kSwing;
  // θx, θy [rad] of the centre pose the movement starts from and swings about; nullopt =
  // the initial state's orientation. The centre's position is the initial position raised
  // by basic_start_lift. Choosing it (with the amplitude) keeps the wrist clear of the
  // joint-limit springs (docs/cmc.md §1).
  std::optional<Eigen::Vector2d> centre;
};

struct MovementPlanOptions {
  double sample_interval = 0.01;   // h [s] (1 / controller rate)
  PoseVector initial_pose = PoseVector::Zero();  // experiment's initial state (θz unused)
  double peg_radius = 0.0375;      // r [m] (from the model)
  ApproachOptions approach;
  BasicMovementOptions theta_x, theta_y;
  // Indices of the joints held still in the basic movements (shoulder_rot, elbow_flexion).
  std::vector<int> held_joints = {0, 1};
  double basic_start_lift = 0.010;  // basic movements start this far above the initial state [m]
  // Position [m] the basic movements start from before the lift; nullopt = the initial
  // state's. Lets trials start elsewhere with the synergies of one posture (docs/trials.md).
  std::optional<Eigen::Vector3d> basic_position;
  // Throws InputError naming the field ("" file; the caller adds it).
  void validate() const;
};

// One prescribed movement: the IK targets (t_k = k·h) and, once solved, its joint form.
struct Movement {
  std::string name;       // "approach" | "theta_x" | "theta_y"
  IkTargets targets;      // pose targets [n × 6], weights, held joints
  IkResult solution;      // q_d, q̇_d, q̈_d, FK(q_d), IK summary
  Eigen::VectorXd time() const;  // t_k [n] s
};

// Height of the peg's lowest point above the hole's top face [m]: z − r·sin(tilt).
double LowestPointHeight(const PoseVector& pose, double peg_radius);

// Task-space targets of the approach (no IK yet). Throws InputError if the initial state is
// already at or below the stop height.
IkTargets PlanApproach(const MovementPlanOptions& options);

// Task-space targets of a basic movement about `axis` (kPoseThetaX or kPoseThetaY), from the
// pose `start` = FK(q₀) with the held joints at q₀.
IkTargets PlanBasicMovement(const MovementPlanOptions& options, int axis, const PoseVector& start,
                            const Eigen::VectorXd& q0);

struct MovementSet {
  Eigen::VectorXd initial_q;          // q₀ [n_q]: IK of the initial state (approach start)
  Eigen::VectorXd basic_start_q;      // q_b [n_q]: IK of the raised initial state (initial orientation)
  // q_b of theta_x and theta_y: the raised initial state with each movement's centre orientation.
  Eigen::VectorXd theta_x_start_q, theta_y_start_q;
  std::vector<Movement> movements;    // approach, theta_x, theta_y
  double min_lowest_point_height = 0; // over every sample of every movement [m]
  double min_basic_lowest_point_height = 0;  // over the basic movements [m]
};

// How far a joint trajectory q [n × n_q] stays from the joint-limit springs: per coordinate,
// min over samples of min(q − lower_limit, upper_limit − q) [rad], where the limits are the
// onsets of the CoordinateLimitForce springs (docs/model.md §2). Negative = the trajectory
// enters a spring, whose torque the muscles then fight (co-contraction that is not the
// movement's: docs/cmc.md §6).
Eigen::VectorXd LimitSpringMargins(const Eigen::MatrixXd& q, const Eigen::VectorXd& lower_limit,
                                   const Eigen::VectorXd& upper_limit);

// The approach alone: q₀ = IK of the initial state from `seed`, then the approach's targets
// and their trajectory IK from q₀ (what PlanMovements does first; msk-sweep re-solves it for
// every start state). `initial_q` (optional) receives q₀. Errors as PlanMovements.
Movement SolveApproach(const PoseKinematics& kinematics, const MovementPlanOptions& options,
                       const IkOptions& ik_options, const Eigen::VectorXd& seed, Eigen::VectorXd* initial_q = nullptr);

// Solves q₀ and q_b (single-pose IK from `seed`) and the three movements (trajectory IK).
// IK errors (unreachable, NaN) propagate (NumericalError / InputError) with the movement's
// name prefixed; basic movements that come too close to the hole → InputError.
MovementSet PlanMovements(const PoseKinematics& kinematics, const MovementPlanOptions& options,
                          const IkOptions& ik_options, const Eigen::VectorXd& seed);

}  // namespace msk
