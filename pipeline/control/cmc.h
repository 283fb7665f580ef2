// Computed muscle control (docs/method.md §3): excitations that make a musculoskeletal plant
// (cmc_plant.h) track a prescribed joint trajectory q_d(t), and the activations they produce.
//
// For every sample k of the movement (t_k = k·h, the controller rate), at the plant's state:
//  1. desired accelerations at the end of the look-ahead window T (Eq. 15):
//       q̈*(t_k+T) = q̈_d(t_k+T) + K_v[q̇_d(t_k) − q̇(t_k)] + K_p[q_d(t_k) − q(t_k)]
//     (q̈_d between samples linearly interpolated, held at its last value past the end);
//  2. static optimisation (Eq. 16–17, static_optimization.h): u ∈ [0.02, 1]^n_m and reserve
//     controls x minimising Σa(t_k+T)² + Σx² (or Σu² + Σx², MuscleCost) such that the
//     accelerations at t_k + T equal q̈*:
//       q̈(t_k+T) = q̈₀ + B_m·F(t_k+T) + B_r·T_o·x,   F(t_k+T) = F_offset + F_slope ⊙ a⁺,
//     a⁺ = a(t_k+T; u) the activation reached after holding u for T (activation_window.h).
//     The terms are predicted at the end of the window assuming the target is met, i.e. that
//     the accelerations ramp linearly from q̈(t_k) to q̈* over the window:
//       state (state_prediction, default on): q̈₀, B_m, B_r from the plant at
//         q(T) = q + Tq̇ + T²(q̈(t_k)/3 + q̈*/6),  q̇(T) = q̇ + (T/2)(q̈(t_k) + q̈*)
//         (CmcPlant::LinearizeAt; so joint damping, gravity and moment-arm changes over
//         the window are in the map); off: the map at t_k;
//       forces (ForceModel):
//         kWindowIntegrated (default): the secant through two predictions of F(t_k+T) by
//           the plant, each muscle's own states (activation, fiber length) integrated over
//           the window along the same kinematics (CmcPlant::PredictTendonForces), at
//           u¹ = a(t_k) (hold) and u² = the previous window's excitation (or u¹ ± 0.01 when
//           they coincide), re-fitted through the solution and solved again `force_refits`
//           times: this captures the lag of the tendon force behind activation;
//         kFrozen: F_offset + F_slope·a⁺ at the frozen fiber state of t_k
//           (thelen_muscle.h ActuationAtState), the classic static-optimisation model.
//     On the arm's wrist (tiny inertia, forces balancing gravity) the frozen current-state
//     model misses q̈(t+T) by ~4 rad/s² RMS and tracks deviation in theta_x to 2.2° RMS; the
//     predicted model to ~0.6 rad/s² and 0.18° (docs/cmc.md has the ablation table).
//     The window's problem also carries ½w‖a⁺ − a(t)‖² (optimizer.activation_change_weight,
//     w = 10): without it the one-window-ahead inversion of the lagging force makes the
//     excitations ring (~14 Hz co-contraction limit cycle). Warm-started from the previous
//     sample's solution;
//  3. the plant is integrated forward over [t_k, t_k+h] with u and the reserve torques
//     T_o·x held (zero-order hold), the real model with all its states.
// With h = T this is OpenSim's CMC step; with h < T it is the receding-horizon form (the
// window still looks T ahead; the controls are re-solved every h).
// The initial state is q_d(0), q̇_d(0) with activations from the steady-state static
// optimisation at q̈_d(0) (a = u, T = ∞), iterated with the plant's fiber equilibrium.
//
// Recorded per sample k (state at t_k, controls applied over [t_k, t_k+h]): t, U and A
// [n_m × n] (Eq. 18), tendon forces, q, q̇, tracking error q_d − q, reserve torques T_o·x,
// net joint torques (muscle generalised forces B_r⁻¹B_m F(t_k) + reserve torques), the
// optimiser's iterations, cost, KKT residual.
//
// Errors: bad options/trajectory → InputError; a window whose reserves must exceed
// max_reserve_torque (the muscles cannot produce q̈*: "infeasible window") or a plant
// failure → NumericalError naming the sample, time and coordinate.
// Units: SI (rad, s, N, N·m).
#pragma once

#include <Eigen/Core>

#include <functional>
#include <string>
#include <vector>

#include "pipeline/control/cmc_plant.h"
#include "pipeline/control/static_optimization.h"
#include "pipeline/core/outcome.h"

namespace msk {

// A prescribed joint-space movement sampled at a constant interval (rows = samples).
struct JointTrajectory {
  double dt = 0;            // h [s]
  Eigen::MatrixXd q;        // q_d [n × n_q] rad
  Eigen::MatrixXd qdot;     // q̇_d [n × n_q] rad/s
  Eigen::MatrixXd qddot;    // q̈_d [n × n_q] rad/s²
  int num_samples() const { return static_cast<int>(q.rows()); }
};

enum class ForceModel { kWindowIntegrated, kFrozen };

struct CmcOptions {
  double window = 0.010;                // look-ahead T [s] (OpenSim default)
  ForceModel force_model = ForceModel::kWindowIntegrated;
  double kp = 100.0;                    // K_p [1/s²]
  double kv = 20.0;                     // K_v [1/s] (2√K_p: critically damped)
  double reserve_optimal_torque = 0.05; // T_o [N·m], every DoF (docs/cmc.md: 1.0 fails the reserve criterion)
  double max_reserve_torque = 10.0;     // |T_o·x| above this in any window → NumericalError [N·m]
  // Coordinates held by a lock instead of the muscles (OpenSim's locked coordinate): their
  // reserve gets optimal torque lock_optimal_torque, so its cost (τ/T_o)² is negligible and
  // the muscles are not recruited to hold them; exempt from max_reserve_torque and from the
  // reserve criterion. Their reserve torques are recorded as the lock's torques.
  std::vector<int> locked_coordinates;
  double lock_optimal_torque = 1e4;     // [N·m]
  int initial_iterations = 4;           // steady-state SO ↔ fiber equilibrium passes at t = 0
  bool state_prediction = true;         // map at the predicted state at t+T (above)
  int force_refits = 1;                 // re-fit the secant through the solution and re-solve
  // Bounds [0.02, 1], Ceres tolerances, and the activation-change weight w = 10 (header).
  StaticOptimizationOptions optimizer = [] {
    StaticOptimizationOptions o;
    o.activation_change_weight = 10.0;
    return o;
  }();
  // Throws InputError naming the field.
  void validate() const;
};

struct CmcSummary {
  // Converged when every window's static optimisation converged (StaticOptimizationResult's
  // outcome); NoConvergence names how many did not and the worst KKT residual. A run that
  // cannot go on (infeasible window, plant failure) throws instead.
  Outcome outcome;
  Eigen::VectorXd rms_error;           // per DoF, RMS of q_d − q over the samples [rad]
  Eigen::VectorXd peak_error;          // per DoF, max |q_d − q| [rad]
  Eigen::VectorXd peak_reserve;        // per DoF, max |τ_res| [N·m]
  Eigen::VectorXd peak_net_torque;     // per DoF, max |τ_net| [N·m]
  double min_activation = 0, max_activation = 0;  // over all muscles and samples
  double min_excitation = 0, max_excitation = 0;
  long total_iterations = 0;           // Ceres LM iterations over all windows
  int max_window_iterations = 0;
  int nonconverged_windows = 0;        // optimiser did not reach its KKT tolerance
  double worst_kkt_residual = 0;
  // When h = T: RMS over samples and muscles of (predicted F(t_k+T) − simulated F(t_{k+1})) [N],
  // and the same relative to each muscle's F0-free scale (RMS of the simulated forces); else NaN.
  double force_prediction_rms = 0;
  double duration_s = 0;               // simulated movement time
  double wall_time_s = 0;
};

struct CmcResult {
  std::vector<std::string> coordinate_names, muscle_names;
  std::vector<int> locked_coordinates;  // as CmcOptions: their "reserve" is a lock
  Eigen::VectorXd t;                    // [n] s
  Eigen::MatrixXd excitation;           // U [n_m × n]
  Eigen::MatrixXd activation;           // A [n_m × n]
  Eigen::MatrixXd muscle_force;         // tendon forces [n_m × n] N
  Eigen::MatrixXd predicted_force;      // tendon forces the optimiser predicted for t_k + T [n_m × n] N
  Eigen::MatrixXd q;                    // achieved [n × n_q] rad
  Eigen::MatrixXd qdot;                 // achieved [n × n_q] rad/s
  Eigen::MatrixXd q_desired;            // q_d [n × n_q] rad
  Eigen::MatrixXd tracking_error;       // q_d − q [n × n_q] rad
  Eigen::MatrixXd reserve_torque;       // [n × n_q] N·m
  Eigen::MatrixXd net_torque;           // [n × n_q] N·m
  Eigen::VectorXi solver_iterations;    // [n]
  Eigen::VectorXd solver_cost;          // [n] Σu² + Σx²
  Eigen::VectorXd kkt_residual;         // [n]
  CmcSummary summary;
};

// Called after each sample with (k, n) — for progress reporting; may be empty.
using CmcProgress = std::function<void(int, int)>;

// Runs CMC on `plant` (which it resets and advances) for `movement`.
CmcResult RunCmc(CmcPlant& plant, const JointTrajectory& movement, const CmcOptions& options = {},
                 const CmcProgress& progress = {});

// The acceptance criteria of a CMC run (GitHub issue 4) and their evaluation.
struct CmcCriteria {
  double max_rms_error = 0.5 * 0.017453292519943295;   // [rad] per DoF
  double max_peak_error = 1.5 * 0.017453292519943295;  // [rad] per DoF
  double max_reserve_ratio = 0.10;  // peak |τ_res| / peak |τ_net| per DoF
  double min_activation = 0.01;     // activations within [min, max]
  double max_activation = 1.0;
};
// Empty when every criterion holds; otherwise one line per failure.
std::vector<std::string> CheckCmcCriteria(const CmcResult& result, const CmcCriteria& criteria = {});

}  // namespace msk
