// The static optimisation of one CMC window (docs/method.md Eq. 16–17), solved with Ceres.
//
//   min  Σᵢ cᵢ² + Σⱼ xⱼ²
//   s.t. q̈(u, x) = q̈*                                                (Eq. 17)
//        u_min ≤ uᵢ ≤ u_max                                           (default [0.02, 1])
// with the accelerations an affine map of the actuator forces at the current state
// (positions, velocities and fiber states frozen over the window, docs/design.md §6):
//   q̈ = q̈₀ + B_m·F + B_r·diag(T_o)·x,        F = F_offset + F_slope ⊙ a⁺,
// a⁺ = a(t+T; u) the activation reached after holding u for the look-ahead window T
// (activation_window.h: Eq. 1–2 in closed form), F the tendon forces [N], and reserve
// ("virtual") actuators producing generalised torques T_o·x [N·m] with a small optimal
// torque T_o, so the reserve controls x are heavily penalised (Eq. 16).
//
// Which muscle quantity is penalised, cᵢ:
//  kActivation (default): cᵢ = a⁺ᵢ, the activation at t+T. Because u ↦ a⁺ is strictly
//    increasing, the bounds on u are the bounds a⁺ ∈ [a(t+T; u_min), a(t+T; u_max)], and
//    the problem is an exact, strictly convex, box-constrained QP in a⁺; u is then recovered
//    from a⁺ by the inverse map (ExcitationForActivation). This is the classic static-
//    optimisation criterion (Σ activation², OpenSim's StaticOptimization) evaluated where the
//    equality is imposed.
//  kExcitation: cᵢ = uᵢ, Eq. 16 read literally. The map u ↦ a⁺ has a kink at u = a(t)
//    (τ_act(0.5+1.5a) up vs τ_deact/(0.5+1.5a) down), which makes the problem non-convex:
//    its optimum never sits at u = a(t), so even a static posture cannot be held with
//    constant activations and the excitations chatter from window to window (measured on
//    the analytic plant, docs/cmc.md). Kept for comparison.
//
// Formulation as solved: B_r·diag(T_o) is square and invertible (B_r = M⁻¹ when the reserves
// are generalised forces), so the equality fixes x exactly,
//   x = d − C·a⁺,  C = (B_r T_o)⁻¹ B_m diag(F_slope),  d = (B_r T_o)⁻¹ (q̈* − q̈₀ − B_m F_offset),
// and the problem becomes a bound-constrained least-squares problem in the n_m muscle
// variables v (v = a⁺ or u) alone: min ½‖[c(v); d − C·a⁺(v)]‖². The equality holds to
// round-off at every iterate (it is not a penalty).
// Solver: a primal active-set method whose subproblems (the free variables, the others held
// at their bounds) Ceres solves without bounds (Levenberg–Marquardt, dense QR, analytic
// Jacobian). Ceres' own bound handling projects each step onto the box and was measured to
// stop short of the optimum when bounds are active (projected gradient 1.7e-2 on a planted
// problem), so bounds are handled by the outer loop: step towards the subproblem minimiser up
// to the first blocking bound, or release the bound with the most negative multiplier, until
// the KKT conditions hold (projected gradient ≤ gradient_tolerance × gradient_scale,
// `kkt_residual`). The warm
// start's bounded variables seed the active set. For kActivation every subproblem is linear
// (one Gauss–Newton step).
// Optional activation-change term (options.activation_change_weight = w ≥ 0, msk's addition,
// used by CMC against excitation ringing): the cost gets ½w‖a⁺ − a(t)‖², an extra residual
// block √w(a⁺ − a(t)); for kActivation the problem stays a QP.
// T = +∞ gives the steady-state problem a⁺ = u (used for the initial state).
//
// Units: q̈ [rad/s²], B_m [(rad/s²)/N], B_r [(rad/s²)/(N·m)], F [N], T_o [N·m], u, x, a [-].
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "pipeline/control/activation_window.h"
#include "pipeline/core/outcome.h"

namespace msk {

struct StaticOptimizationProblem {
  Eigen::VectorXd qddot_target;          // q̈* [n_q]
  Eigen::VectorXd qddot_passive;         // q̈₀ [n_q] (all actuator forces zero)
  Eigen::MatrixXd qddot_per_force;       // B_m [n_q × n_m]
  Eigen::MatrixXd qddot_per_reserve;     // B_r [n_q × n_q]
  Eigen::VectorXd force_offset;          // F_offset [n_m] N
  Eigen::VectorXd force_slope;           // F_slope [n_m] N per unit activation
  Eigen::VectorXd activation;            // a(t) [n_m]
  double horizon = 0.010;                // T [s], > 0 or +∞
  std::vector<ActivationDynamics> activation_dynamics;  // [n_m]
  Eigen::VectorXd reserve_optimal_torque;  // T_o [n_q] N·m, > 0

  int num_muscles() const { return static_cast<int>(force_slope.size()); }
  int num_coordinates() const { return static_cast<int>(qddot_target.size()); }
};

enum class MuscleCost {
  kActivation,  // Σ a(t+T)² + Σ x²: exact convex QP (default)
  kExcitation,  // Σ u² + Σ x²: Eq. 16 literally, non-convex
};

struct StaticOptimizationOptions {
  MuscleCost muscle_cost = MuscleCost::kActivation;
  double excitation_min = 0.02;      // u_min [-] (docs/method.md §3)
  double excitation_max = 1.0;       // u_max [-]
  // w of an added ½w‖a(t+T) − a(t)‖² (0 = Eq. 16 alone); see the header comment.
  double activation_change_weight = 0;
  int max_iterations = 100;          // Ceres LM iterations per subproblem
  double function_tolerance = 1e-16; // Ceres relative cost change
  double gradient_tolerance = 1e-12; // KKT tolerance, relative to StaticOptimizationResult::gradient_scale
  double parameter_tolerance = 1e-14;
  // Throws InputError naming the field (0 ≤ u_min < u_max ≤ 1, tolerances > 0, …).
  void validate() const;
};

struct StaticOptimizationResult {
  Eigen::VectorXd excitation;             // u [n_m]
  Eigen::VectorXd reserve_control;        // x [n_q]
  Eigen::VectorXd reserve_torque;         // T_o ⊙ x [n_q] N·m
  Eigen::VectorXd predicted_activation;   // a(t+T; u) [n_m]
  Eigen::VectorXd predicted_force;        // F(a(t+T)) [n_m] N
  double cost = 0;                        // Σc² + Σx² (c = a⁺ or u, see MuscleCost)
  double kkt_residual = 0;                // ‖projected gradient of ½cost‖∞ at the solution
  double gradient_scale = 1;              // 1 + |C|(|d| + |C|): tolerances are relative to it
  double constraint_residual = 0;         // ‖q̈(u, x) − q̈*‖∞ [rad/s²] (round-off)
  int iterations = 0;                     // Ceres LM iterations, summed over subproblems
  int subproblems = 0;                    // active-set subproblems solved
  int unconverged_subproblems = 0;        // subproblems that hit max_iterations
  // Converged: a KKT point reached and every subproblem converged. NoConvergence: the
  // active-set loop ran out (4·n_m + 10 passes) or some subproblem hit max_iterations.
  Outcome outcome;
};

// Solves one window. `warm_start` [n_m] is the previous window's solution in the optimised
// variable (a⁺ for kActivation, u for kExcitation; clamped into the bounds).
// Bad problem data (sizes, NaN, warm start size) → InputError naming the field; singular
// B_r → NumericalError.
StaticOptimizationResult SolveStaticOptimization(const StaticOptimizationProblem& problem,
                                                 const Eigen::VectorXd& warm_start,
                                                 const StaticOptimizationOptions& options = {});

// The projected gradient of ½cost at excitations `excitation` (mapped to the optimised
// variable first): the KKT residual of that point for `problem`.
double StaticOptimizationKktResidual(const StaticOptimizationProblem& problem,
                                     const Eigen::VectorXd& excitation,
                                     const StaticOptimizationOptions& options = {});

// The optimised variable of a result (a⁺ or u), for warm-starting the next window.
const Eigen::VectorXd& StaticOptimizationVariable(const StaticOptimizationResult& result,
                                                  const StaticOptimizationOptions& options);

}  // namespace msk
