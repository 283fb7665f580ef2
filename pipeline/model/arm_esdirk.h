// Stiff one-step integrator for the arm: an ESDIRK method (explicit first
// stage, singly diagonally implicit, stiffly accurate, L-stable) with an
// embedded error estimate, simplified Newton on the stage equations and a
// reused Jacobian (docs/model.md §6). Generic in the ODE (StiffOdeSystem);
// the arm's system is in arm_ode.h. Plain Eigen, no Simbody.
//
// One step from (t_n, y_n) with step h and tableau (A, b, d, c), a_ii = γ:
//   F_1 = f(t_n, y_n)
//   Z_i = ψ_i + h γ f(t_n + c_i h, Z_i),  ψ_i = y_n + h Σ_{j<i} a_ij F_j   (i = 2..s)
//   F_i = (Z_i − ψ_i)/(h γ)          (the converged stage derivative)
//   y_{n+1} = Z_s                     (stiffly accurate: b = last row of A)
//   err = (I − h γ J)⁻¹ · h Σ_i (b_i − d_i) F_i
// The stage equations are solved by simplified Newton with the iteration
// matrix W = I − h γ J (J ≈ ∂f/∂y, possibly from an earlier step); the
// iteration stops when the estimated remaining error θ/(1 − θ)·‖ΔZ‖ is below
// newton_tolerance (θ = contraction rate). The error estimate is filtered by
// W⁻¹ (Shampine; Hairer–Wanner IV.8) so that stiff, strongly damped
// components do not force small steps. ‖·‖ is the RMS or max norm of e_i/tol_i
// with per-component absolute tolerances tol_i [units of y_i]; a step is
// accepted when ‖err‖ <= 1.
//
// Why a one-step method: the controller edits excitations every tick; a
// multistep method (CPodes BDF) must restart from order 1 after each edit
// (14x more steps in contact, measured), a one-step method loses nothing.
// Why L-stable ESDIRK and not BDF of order >= 3: the contact modes are lightly
// damped (ζ ≈ 0.02 at ~6 kHz); BDF3–5 are not A-stable and sustain them
// (docs/contact.md §4), ESDIRK is L-stable at every order and damps them.
//
// Determinism: no clocks, no threads, no randomness; the step sequence is a
// function of the inputs, so the same calls give bit-identical results.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <string>
#include <vector>

namespace msk {

// Butcher tableau of an ESDIRK method with embedded estimate (s stages,
// A lower triangular with A(0,0) = 0 and A(i,i) = γ for i >= 1, b = A.row(s-1)).
struct EsdirkTableau {
  std::string name;
  int order = 0;           // p of y_{n+1}
  int embedded_order = 0;  // q of the embedded solution
  // The estimate y − ŷ is O(h^(min(p, q) + 1)): the step controller's exponent.
  int error_order() const { return order < embedded_order ? order : embedded_order; }
  double gamma = 0;        // diagonal a_ii
  Eigen::MatrixXd A;       // s × s
  Eigen::VectorXd b, d, c; // weights, embedded weights, nodes (c_i = Σ_j a_ij)

  int stages() const { return static_cast<int>(b.size()); }
  // Kennedy & Carpenter 2003, ARK3(2)4L[2]SA, implicit part: 4 stages,
  // order 3, embedded 2, L-stable, stiffly accurate, stage order 2.
  static EsdirkTableau Ark324L2SA();
  // Kennedy & Carpenter 2003, ARK4(3)6L[2]SA, implicit part: 6 stages,
  // order 4, embedded 3, L-stable, stiffly accurate, stage order 2.
  static EsdirkTableau Ark436L2SA();
  // TR-BDF2 as an ESDIRK (Hosea & Shampine, Appl. Numer. Math. 20, 1996;
  // MATLAB's ode23tb): 3 stages (trapezoidal rule to c = 2γ, then BDF2),
  // γ = 1 − √2/2, order 2, L-stable, stiffly accurate; the embedded weights
  // are of order 3 and estimate the error of the order-2 solution.
  static EsdirkTableau TrBdf2();
  // 2 → TrBdf2, 3 → Ark324L2SA, 4 → Ark436L2SA.
  static EsdirkTableau OfOrder(int order);
};

// dy/dt = f(t, y), y in R^n.
class StiffOdeSystem {
 public:
  virtual ~StiffOdeSystem() = default;
  virtual int size() const = 0;
  // f(t, y) → *f (size n).
  virtual void Derivative(double t, const Eigen::VectorXd& y, Eigen::VectorXd* f) = 0;
  // ∂f/∂y at (t, y) → *J (n × n); f = f(t, y) is given (for forward differences).
  virtual void Jacobian(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& f,
                        Eigen::MatrixXd* J) = 0;
};

struct EsdirkOptions {
  enum class Norm { kRms, kMax };
  Norm norm = Norm::kRms;
  double initial_step = 1e-4;      // first step [s] (later steps come from the controller)
  double max_step = 0;             // [s]; 0 = no limit
  double min_step = 1e-13;         // below this the integration fails [s]
  int max_newton_iterations = 10;  // per stage
  // Stop when θ/(1−θ)‖ΔZ‖ <= this (after one iteration: ‖ΔZ‖ <= this), in
  // units of the tolerance [-]. 0.3 vs 0.1: 25 % fewer evaluations in contact,
  // results within 0.2 µm of the 1e-8 reference either way (docs/model.md §6).
  double newton_tolerance = 0.3;
  // Recompute J before the next step when the last step's worst Newton
  // contraction rate θ exceeded this (a stale J converging slowly costs more
  // derivative evaluations than a fresh one).
  double jacobian_refresh_rate = 0.5;
  double safety = 0.9;             // step controller safety factor [-]
  double max_growth = 5.0;         // largest step ratio after an accepted step [-]
  double max_shrink = 0.2;         // smallest step ratio after a rejected step [-]
  double newton_failure_shrink = 0.25;  // step ratio after Newton fails with a fresh J [-]
  // Keep h unchanged when the controller proposes a ratio in [1, hold_ratio]
  // (saves the LU factorisation of W; RADAU5's rule).
  double hold_ratio = 1.2;
  long max_steps_per_call = 2000000;  // AdvanceTo throws NumericalError beyond this

  void validate() const;  // InputError naming the field ("esdirk/<name>")
};

struct EsdirkStats {
  long steps = 0;               // accepted
  long error_test_failures = 0; // rejected by the error estimate
  long newton_failures = 0;     // rejected because Newton did not converge:
  long newton_divergences = 0;  //   θ >= 0.99 or a non-finite f
  long newton_slow = 0;         //   too slow for the iteration limit
  long derivative_evaluations = 0;  // calls of Derivative (excluding inside Jacobian)
  long jacobian_evaluations = 0;
  long factorizations = 0;      // LU of W
  long newton_iterations = 0;
  long attempts() const { return steps + error_test_failures + newton_failures; }
};

class EsdirkIntegrator {
 public:
  // tolerance: per-component absolute tolerances (n, > 0) [units of y].
  EsdirkIntegrator(StiffOdeSystem& system, const EsdirkTableau& tableau, const EsdirkOptions& options,
                   const Eigen::VectorXd& tolerance);

  // Starts (or restarts, after an edit of y or of the system's inputs) at
  // (t, y): evaluates f there and marks J stale (it is kept as the Newton
  // matrix until it fails or converges slowly). The step size is kept.
  void Reset(double t, const Eigen::VectorXd& y);
  // Integrates to exactly t_end (>= t()); the last step is shortened to land
  // on it. Throws NumericalError if the step size underflows or the step
  // limit is hit. After return, the system was last evaluated at (t(), y()).
  void AdvanceTo(double t_end);

  double t() const { return t_; }
  const Eigen::VectorXd& y() const { return y_; }
  const Eigen::VectorXd& f() const { return f0_; }  // f(t(), y())
  const EsdirkStats& stats() const { return stats_; }
  const EsdirkTableau& tableau() const { return tab_; }
  // ‖e‖ in the integrator's weighted norm (1 = tolerance).
  double WeightedNorm(const Eigen::VectorXd& e) const;

 private:
  enum class Outcome { kAccepted, kErrorTestFailed, kNewtonFailed };
  Outcome Attempt(double h, double* err_norm);
  void Predict(int stage, double h);
  void Factor(double h);
  void RefreshJacobian();

  StiffOdeSystem& sys_;
  EsdirkTableau tab_;
  EsdirkOptions opt_;
  Eigen::VectorXd inv_tol_;
  int n_ = 0;

  double t_ = 0, h_ = 0;
  Eigen::VectorXd y_, f0_;
  Eigen::MatrixXd J_;
  bool have_jacobian_ = false, jacobian_fresh_ = false;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  double lu_h_ = -1;
  double step_theta_ = 0;     // worst contraction rate in the last attempt
  bool rejected_ = false;     // the last attempt was rejected
  bool diverged_ = false;     // the last attempt's Newton iteration diverged (θ >= 0.99 or non-finite)
  EsdirkStats stats_;
  // work
  std::vector<Eigen::VectorXd> F_, prev_F_;
  std::vector<double> prev_t_;
  bool have_prev_ = false;
  Eigen::VectorXd psi_, Z_, fz_, G_, dZ_, err_;
};

}  // namespace msk
