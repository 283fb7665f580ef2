// Whole-trajectory inverse kinematics: task-space peg-pose targets → joint trajectory q_d,
// solved for all samples at once with Ceres so that q_d, q̇_d, q̈_d are smooth.
//
// Unknowns: one parameter block qₖ ∈ R^{n_q} per sample k = 0…n−1 (rad), inside the joint
// ranges when `enforce_joint_limits` (Ceres bounds). Cost ½Σ of squared residuals:
//   pose     r_pₖ,c = m_c·W_c·(p_c(qₖ) − p*ₖ,c)      for every pose component c with m_c > 0,
//                     W_c = position_weight [1/m] (x, y, z) or orientation_weight [1/rad]
//                     (θx, θy, θz), m_c the movement's per-component mask/multiplier;
//                     angle differences are wrapped to (−π, π];
//   joint    r_jₖ,i = v_i·joint_weight·(qₖ,i − q*ₖ,i)  for every coordinate i with v_i > 0
//                     ("hold this joint still", the basic movements' elbow and shoulder);
//   smooth   r_sₖ   = smoothness_weight·(qₖ₋₁ − 2qₖ + qₖ₊₁), k = 1…n−2   [weight 1/rad]
//                     (second differences between neighbours = h²·q̈).
// Pose and joint residuals use the analytic Jacobian of PoseKinematics; the smoothness
// residual is linear. Solver: Levenberg–Marquardt, SPARSE_NORMAL_CHOLESKY on SuiteSparse
// (the normal matrix is block-pentadiagonal). Before it, each sample is solved alone
// (dense, warm-started from its predecessor) to give the whole problem a starting point on
// the right branch of the IK solution.
//
// Why the smoothness residual does not bias the answer (much): when the targets pin every
// DoF the exact solution q(t) is smooth and its second differences are h²q̈. The residual's
// gradient there is ~ w²h⁴q⁗ inside the movement and ~ w²h²q̈ at the two end samples (which
// sit in one second difference only), against a pose Hessian ~ W²|J|², so the bias is
// ~ (w/W)²·h²q̈/|J|². Measured on the reference chain (2 s, W = 1000/m and 1/rad): largest
// joint error 1.6e-11 rad at h = 5 ms and 6e-11 rad at h = 10 ms with the default w = 1e-3
// (w = 0.1: 6e-7 rad; w = 1: 2e-5 rad, which fails the 1e-6 rad default tolerance). The
// residual still picks the smoothest solution where the targets leave DoFs free.
//
// q̇_d, q̈_d: second-order finite differences of the solved samples
// (trajectory_derivatives.h).
//
// Errors: bad targets (NaN, wrong sizes) → InputError; a pose that cannot be reached (a
// residual exceeds max_*_residual after the solve) or the solver failing → NumericalError
// (exit 3, schemas/experiment.schema.json) naming the sample index, its time and the residual.
#pragma once

#include <Eigen/Core>

#include <string>

#include "pipeline/core/outcome.h"
#include "pipeline/kinematics/pose_kinematics.h"

namespace msk {

using PoseTrajectory = Eigen::Matrix<double, Eigen::Dynamic, 6>;  // [n × 6], rows = samples

struct IkTargets {
  double dt = 0;                                  // sample interval h [s], > 0
  PoseTrajectory pose;                            // p*ₖ [n × 6] (m, rad)
  PoseVector pose_weight = PoseVector::Ones();    // m_c ≥ 0 (dimensionless); 0 = free
  Eigen::MatrixXd joint_target;                   // q*ₖ [n × n_q] rad; may be empty if v = 0
  Eigen::VectorXd joint_weight;                   // v_i ≥ 0 [n_q]; empty = all zero

  int num_samples() const { return static_cast<int>(pose.rows()); }
};

struct IkOptions {
  double position_weight = 1000.0;                // W of x, y, z [1/m]
  double orientation_weight = 1.0;                // W of θx, θy, θz [1/rad]
  double joint_weight = 1.0;                      // joint-hold weight [1/rad]
  double smoothness_weight = 1e-3;                // w of the second differences [1/rad]; 0 = off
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
  // Of the whole-trajectory solve (Ceres' termination and message): Converged, or
  // NoConvergence when max_iterations ran out with every residual still within its tolerance
  // (out of tolerance → NumericalError, below).
  Outcome outcome;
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
