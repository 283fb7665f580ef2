// The static optimisation of one CMC window (METHOD.md Eq. 16–17), solved with Ceres.
//
//   min_u,x  Σᵢ uᵢ² + Σⱼ xⱼ²
//   s.t.     q̈(u, x) = q̈*                                            (Eq. 17)
//            u_min ≤ uᵢ ≤ u_max                                       (default [0.02, 1])
// with the accelerations an affine map of the actuator forces at the current state
// (positions, velocities and fiber states frozen over the window, DESIGN.md §6):
//   q̈ = q̈₀ + B_m·F + B_r·diag(T_o)·x,        F = F_offset + F_slope ⊙ a(t+T; u)
// where a(t+T; u) is the activation reached after holding u for the look-ahead window T
// (activation_window.h, Eq. 1–2 in closed form), F the tendon forces [N], and the reserve
// ("virtual") actuators produce generalised torques T_o·x [N·m] with a small optimal torque
// T_o, so the reserve controls x are heavily penalised (Eq. 16).
//
// Formulation as solved: B_r·diag(T_o) is square and invertible (B_r = M⁻¹ when the reserves
// are generalised forces), so for any u the equality fixes x exactly,
//   x(u) = d − C·a(t+T; u),  C = (B_r T_o)⁻¹ B_m diag(F_slope),
//                            d = (B_r T_o)⁻¹ (q̈* − q̈₀ − B_m F_offset),
// and Eq. 16–17 become a bound-constrained nonlinear least-squares problem in u alone,
//   min_u ½‖[u; x(u)]‖²,   u ∈ [u_min, u_max]^n_m.
// The equality constraint holds to round-off at every iterate (it is not a penalty). Were
// a(u) affine this would be a strictly convex box-constrained QP; the activation map is
// monotone and mildly nonlinear (with a kink at u = a(t)).
// Solver: a primal active-set method whose subproblems (the free excitations, the others
// held at their bounds) Ceres solves without bounds (Levenberg–Marquardt, dense QR,
// analytic Jacobian [I; −C·diag(∂a/∂u)]). Ceres' own bound handling projects each step
// onto the box and was measured to stop short of the optimum when bounds are active, so
// bounds are handled by the outer loop: step towards the subproblem minimiser up to the
// first blocking bound, or release the bound with the most negative multiplier, until the
// KKT conditions hold (projected gradient ≤ gradient_tolerance, reported as
// `kkt_residual`). The warm start's bounded excitations seed the active set.
// T = +∞ gives the steady-state problem a = u (used for the initial state).
//
// Units: q̈ [rad/s²], B_m [(rad/s²)/N], B_r [(rad/s²)/(N·m)], F [N], T_o [N·m], u, x, a [-].
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "pipeline/control/activation_window.h"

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

struct StaticOptimizationOptions {
  double excitation_min = 0.02;      // u_min [-] (METHOD §3)
  double excitation_max = 1.0;       // u_max [-]
  int max_iterations = 100;          // Ceres LM iterations per subproblem
  double function_tolerance = 1e-16; // Ceres relative cost change
  double gradient_tolerance = 1e-12; // Ceres projected-gradient max-norm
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
  double cost = 0;                        // Σu² + Σx² (Eq. 16)
  double kkt_residual = 0;                // ‖projected gradient of ½cost‖∞ at u
  double constraint_residual = 0;         // ‖q̈(u, x) − q̈*‖∞ [rad/s²] (round-off)
  int iterations = 0;                     // Ceres LM iterations, summed over subproblems
  int subproblems = 0;                    // active-set subproblems solved
  std::string termination;                // CONVERGENCE | NO_CONVERGENCE (a subproblem hit
                                          // max_iterations) | ACTIVE_SET_LIMIT
  bool converged = false;                 // KKT reached and every subproblem converged
};

// Solves one window from `warm_start` (u of the previous window; clamped into the bounds).
// Bad problem data (sizes, NaN, singular B_r) → InputError / NumericalError.
StaticOptimizationResult SolveStaticOptimization(const StaticOptimizationProblem& problem,
                                                 const Eigen::VectorXd& warm_start,
                                                 const StaticOptimizationOptions& options = {});

// ½‖[u; x(u)]‖² gradient, projected on the box: the KKT residual of `u` for `problem`.
double StaticOptimizationKktResidual(const StaticOptimizationProblem& problem,
                                     const Eigen::VectorXd& excitation,
                                     const StaticOptimizationOptions& options = {});

}  // namespace msk
