// Whole-trajectory inverse kinematics: task-space peg-pose targets → joint trajectory q_d,
// solved for all samples at once with Ceres so that q_d, q̇_d, q̈_d are smooth.
//
// Unknowns: one parameter block qₖ ∈ R^{n_q} per sample k = 0…n−1 (rad), inside the joint
// ranges when `enforce_joint_limits` (Ceres bounds). Cost ½Σ of squared residuals:
//   pose     r_pₖ,c = w_c·(p_c(qₖ) − p*ₖ,c)/s_c     for every pose component c with w_c > 0,
//                     s_c = position_scale [m] (x, y, z) or angle_scale [rad] (θx, θy, θz);
//                     angle differences are wrapped to (−π, π];
//   joint    r_jₖ,i = v_i·(qₖ,i − q*ₖ,i)/joint_scale  for every coordinate i with v_i > 0
//                     ("hold this joint still", the basic movements' elbow and shoulder);
//   smooth   r_sₖ   = (qₖ₋₁ − 2qₖ + qₖ₊₁)/(h²·acceleration_scale), k = 1…n−2
//                     (second differences = joint accelerations; weak by default, see below).
// Pose and joint residuals use the analytic Jacobian of PoseKinematics; the smoothness
// residual is linear. Solver: Levenberg–Marquardt, SPARSE_NORMAL_CHOLESKY on SuiteSparse
// (the normal matrix is block-pentadiagonal). Before it, each sample is solved alone
// (dense, warm-started from its predecessor) to give the whole problem a starting point on
// the right branch of the IK solution.
//
// Why the smoothness residual does not bias the answer (much): when the targets pin every
// DoF the exact solution q(t) is smooth and its second differences are h²q̈. The residual's
// gradient there is ~ q⁗/scale² inside the movement and ~ q̈/(h²·scale²) at the two end
// samples (which sit in one second difference only), so the bias falls as 1/scale². With the
// default scale 1e5 rad/s² the round trip on the reference chain (h = 5 ms) is off by
// 4e-10 rad, 3e-11 m (1e4: 4e-8 rad; 1e3: 1.4e-6 rad, worst at the end samples), while the
// residual still damps sample-to-sample oscillations (eigenvalue 16/(h⁴·scale²), 1.6e3 at
// h = 1 ms) and picks the smoothest solution where the targets leave DoFs free.
//
// q̇_d, q̈_d: second-order finite differences of the solved samples
// (trajectory_derivatives.h).
//
// Errors: bad targets (NaN, wrong sizes) → InputError; a pose that cannot be reached
// (solver converged but a residual exceeds max_*_residual) → InputError naming the sample
// index, its time and the residual; the solver failing or not converging → NumericalError.
#pragma once

#include <Eigen/Core>

#include <string>

#include "pipeline/kinematics/pose_kinematics.h"

namespace msk {

using PoseTrajectory = Eigen::Matrix<double, Eigen::Dynamic, 6>;  // [n × 6], rows = samples

struct IkTargets {
  double dt = 0;                                  // sample interval h [s], > 0
  PoseTrajectory pose;                            // p*ₖ [n × 6] (m, rad)
  PoseVector pose_weight = PoseVector::Ones();    // w_c ≥ 0 (dimensionless); 0 = free
  Eigen::MatrixXd joint_target;                   // q*ₖ [n × n_q] rad; may be empty if v = 0
  Eigen::VectorXd joint_weight;                   // v_i ≥ 0 [n_q]; empty = all zero

  int num_samples() const { return static_cast<int>(pose.rows()); }
};

struct IkOptions {
  double position_scale = 1e-3;                   // s_c of x, y, z [m]
  double angle_scale = 0.017453292519943295;      // s_c of θx, θy, θz [rad] (1°)
  double joint_scale = 0.017453292519943295;      // joint-hold scale [rad] (1°)
  double acceleration_scale = 1e5;                // smoothness scale [rad/s²]
  bool smoothness = true;                         // add the second-difference residuals
  bool enforce_joint_limits = true;               // Ceres bounds from PoseKinematics ranges
  bool sequential_initialization = true;          // per-sample warm-started solves first
  int max_iterations = 200;                       // whole-trajectory LM iterations
  int max_sample_iterations = 100;                // per-sample LM iterations (initialisation)
  double function_tolerance = 1e-16;              // Ceres convergence tolerances
  double gradient_tolerance = 1e-16;
  double parameter_tolerance = 1e-14;
  double max_position_residual = 1e-6;            // reachable if |Δposition| ≤ this [m]
  double max_orientation_residual = 1e-6;         // … and |Δθ| ≤ this [rad]
  double max_joint_residual = 1e-6;               // … and held joints within this [rad]

  // Throws InputError naming the field of the first invalid value.
  void validate() const;
};

struct IkSummary {
  std::string termination;                 // Ceres termination type of the whole solve
  std::string message;                     // Ceres message
  int iterations = 0;                      // whole-trajectory LM iterations
  int initialization_iterations = 0;       // sum over per-sample solves
  double initial_cost = 0;                 // ½Σr² at the start of the whole solve
  double final_cost = 0;
  double worst_position_residual = 0;      // max_k |p_xyz(qₖ) − p*_xyz| over active comps [m]
  double worst_orientation_residual = 0;   // max_k,c |Δθ_c| over active angle comps [rad]
  double worst_joint_residual = 0;         // max_k,i |qₖ,i − q*ₖ,i| over held joints [rad]
  int worst_sample = 0;                    // sample with the largest residual/tolerance ratio
  double wall_time_s = 0;
};

struct IkResult {
  Eigen::MatrixXd q;        // q_d [n × n_q] rad
  Eigen::MatrixXd qdot;     // q̇_d [n × n_q] rad/s
  Eigen::MatrixXd qddot;    // q̈_d [n × n_q] rad/s²
  PoseTrajectory pose;      // FK(q_d) [n × 6]
  IkSummary summary;
};

// Solves the trajectory IK. `seed` [n_q] is the starting guess of sample 0 (clamped into the
// joint ranges). Needs n ≥ 4 samples (for the derivatives).
IkResult SolveTrajectoryIk(const PoseKinematics& kinematics, const IkTargets& targets,
                           const Eigen::VectorXd& seed, const IkOptions& options = {});

// Single-pose IK (the same residuals for one sample, no smoothness): q with
// pose(q) ≈ target on the weighted components. Same error policy as above.
Eigen::VectorXd SolvePoseIk(const PoseKinematics& kinematics, const PoseVector& target,
                            const PoseVector& pose_weight, const Eigen::VectorXd& seed,
                            const IkOptions& options = {});

}  // namespace msk
