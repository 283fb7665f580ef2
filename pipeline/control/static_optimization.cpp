#include "pipeline/control/static_optimization.h"

#include <ceres/ceres.h>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

#include "pipeline/core/error.h"
#include "pipeline/core/require.h"

namespace msk {
namespace {

// x = d − C·a⁺ and the map from the optimised variables v to (a⁺, ∂a⁺/∂v).
struct EliminatedProblem {
  Eigen::MatrixXd C;        // [n_q × n_m]
  Eigen::VectorXd d;        // [n_q]
  Eigen::MatrixXd reserve;  // B_r·diag(T_o), for the constraint check
  Eigen::VectorXd lower, upper;  // bounds of v
  MuscleCost cost = MuscleCost::kActivation;
  double change_weight = 0;  // √w of the activation-change residuals (0 = none)
  const StaticOptimizationProblem* p = nullptr;

  // kActivation: v = a⁺. kExcitation: v = u and a⁺ = a(t+T; u), continued smoothly outside
  // [a_min, 1] (activation_window.h) so the free-set subproblems have no kinks there; u is
  // kept in [−0.25, 2] (far outside the box, where only the direction towards a subproblem
  // minimiser matters).
  void Activation(const double* v, Eigen::VectorXd* a, Eigen::VectorXd* slope) const {
    const int n = p->num_muscles();
    a->resize(n);
    slope->resize(n);
    for (int i = 0; i < n; ++i) {
      if (cost == MuscleCost::kActivation) {
        (*a)[i] = v[i];
        (*slope)[i] = 1;
        continue;
      }
      const double ui = std::clamp(v[i], -0.25, 2.0);
      const WindowActivation w = ActivationAfterWindow(ui, p->activation[i], p->horizon,
                                                       p->activation_dynamics[i], false);
      (*a)[i] = w.activation;
      (*slope)[i] = w.slope;
    }
  }
};

void CheckFinite(const Eigen::MatrixXd& m, const char* field) {
  if (!m.allFinite()) throw InputError("", field, "expected finite numbers");
}

// The header promises InputError for bad problem data: the sizes are the caller's data, not an
// invariant of this file. Each message names the field and both sizes.
void CheckSize(Eigen::Index actual, Eigen::Index expected, const char* field, const char* what) {
  if (actual != expected)
    throw InputError("", field, std::string("expected ") + what + " = " + std::to_string(expected) + ", got " +
                                    std::to_string(actual));
}

void CheckProblem(const StaticOptimizationProblem& p) {
  const Eigen::Index nm = p.force_slope.size(), nq = p.qddot_target.size();
  if (nm == 0) throw InputError("", "force_slope", "expected one entry per muscle, got none");
  if (nq == 0) throw InputError("", "qddot_target", "expected one entry per coordinate, got none");
  CheckSize(p.qddot_passive.size(), nq, "qddot_passive", "n_q entries");
  CheckSize(p.qddot_per_force.rows(), nq, "qddot_per_force", "n_q rows");
  CheckSize(p.qddot_per_force.cols(), nm, "qddot_per_force", "n_m columns");
  CheckSize(p.qddot_per_reserve.rows(), nq, "qddot_per_reserve", "n_q rows");
  CheckSize(p.qddot_per_reserve.cols(), nq, "qddot_per_reserve", "n_q columns");
  CheckSize(p.force_offset.size(), nm, "force_offset", "n_m entries");
  CheckSize(p.activation.size(), nm, "activation", "n_m entries");
  CheckSize(static_cast<Eigen::Index>(p.activation_dynamics.size()), nm, "activation_dynamics", "n_m entries");
  CheckSize(p.reserve_optimal_torque.size(), nq, "reserve_optimal_torque", "n_q entries");
  CheckFinite(p.qddot_target, "qddot_target");
  CheckFinite(p.qddot_passive, "qddot_passive");
  CheckFinite(p.qddot_per_force, "qddot_per_force");
  CheckFinite(p.qddot_per_reserve, "qddot_per_reserve");
  CheckFinite(p.force_offset, "force_offset");
  CheckFinite(p.force_slope, "force_slope");
  CheckFinite(p.activation, "activation");
  if (!(p.reserve_optimal_torque.array() > 0).all() || !p.reserve_optimal_torque.allFinite())
    throw InputError("", "reserve_optimal_torque", "expected optimal torques > 0 N m");
  if (!(p.horizon > 0)) throw InputError("", "horizon", "expected a look-ahead window > 0 s");
}

EliminatedProblem Eliminate(const StaticOptimizationProblem& p, const StaticOptimizationOptions& o) {
  EliminatedProblem e;
  e.p = &p;
  e.cost = o.muscle_cost;
  e.change_weight = std::sqrt(o.activation_change_weight);
  e.reserve = p.qddot_per_reserve * p.reserve_optimal_torque.asDiagonal();
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(e.reserve);
  if (!lu.isInvertible())
    throw NumericalError("static optimisation: the reserve actuators do not span the "
                         "coordinates (B_r·T_o is singular)");
  e.C = lu.solve(p.qddot_per_force * p.force_slope.asDiagonal());
  e.d = lu.solve(p.qddot_target - p.qddot_passive - p.qddot_per_force * p.force_offset);
  const int nm = p.num_muscles();
  e.lower.resize(nm);
  e.upper.resize(nm);
  for (int i = 0; i < nm; ++i) {
    if (o.muscle_cost == MuscleCost::kExcitation) {
      e.lower[i] = o.excitation_min;
      e.upper[i] = o.excitation_max;
    } else {
      // u ↦ a⁺ is increasing: the box on u is a box on a⁺.
      e.lower[i] = ActivationAfterWindow(o.excitation_min, p.activation[i], p.horizon,
                                         p.activation_dynamics[i], false).activation;
      e.upper[i] = ActivationAfterWindow(o.excitation_max, p.activation[i], p.horizon,
                                         p.activation_dynamics[i], false).activation;
    }
  }
  return e;
}

// Residuals [v; x(v)] as a function of the free variables only; the others are held at
// their bounds (the active set).
class FreeSetCost : public ceres::CostFunction {
 public:
  FreeSetCost(const EliminatedProblem& e, std::vector<int> free, Eigen::VectorXd v_fixed)
      : e_(e), free_(std::move(free)), v_(std::move(v_fixed)) {
    nm_ = e.p->num_muscles();
    nq_ = e.p->num_coordinates();
    nc_ = e.change_weight > 0 ? nm_ : 0;
    set_num_residuals(nm_ + nq_ + nc_);
    mutable_parameter_block_sizes()->push_back(static_cast<int>(free_.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    Eigen::VectorXd v = v_;
    for (size_t k = 0; k < free_.size(); ++k) v[free_[k]] = parameters[0][k];
    Eigen::VectorXd a, slope;
    e_.Activation(v.data(), &a, &slope);
    for (int i = 0; i < nm_; ++i) residuals[i] = v[i];
    Eigen::Map<Eigen::VectorXd>(residuals + nm_, nq_) = e_.d - e_.C * a;
    for (int i = 0; i < nc_; ++i) residuals[nm_ + nq_ + i] = e_.change_weight * (a[i] - e_.p->activation[i]);
    if (jacobians && jacobians[0]) {
      const int nf = static_cast<int>(free_.size());
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> j(
          jacobians[0], nm_ + nq_ + nc_, nf);
      j.setZero();
      for (int k = 0; k < nf; ++k) {
        const int i = free_[k];
        j(i, k) = 1;
        j.block(nm_, k, nq_, 1) = -e_.C.col(i) * slope[i];
        if (nc_) j(nm_ + nq_ + i, k) = e_.change_weight * slope[i];
      }
    }
    return true;
  }

 private:
  const EliminatedProblem& e_;
  std::vector<int> free_;
  Eigen::VectorXd v_;
  int nm_ = 0, nq_ = 0, nc_ = 0;
};

// ∇(½‖v‖² + ½‖x(v)‖² + ½w‖a⁺(v) − a(t)‖²) = v + diag(∂a⁺/∂v)·(w(a⁺ − a(t)) − Cᵀ·x(v)).
Eigen::VectorXd Gradient(const EliminatedProblem& e, const Eigen::VectorXd& v) {
  Eigen::VectorXd a, slope;
  e.Activation(v.data(), &a, &slope);
  const Eigen::VectorXd x = e.d - e.C * a;
  const double w = e.change_weight * e.change_weight;
  return v + slope.asDiagonal() * (w * (a - e.p->activation) - e.C.transpose() * x);
}

double KktResidual(const EliminatedProblem& e, const Eigen::VectorXd& v) {
  const Eigen::VectorXd g = Gradient(e, v);
  double worst = 0;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    // Projected gradient: v − Π(v − g).
    const double projected = v[i] - std::clamp(v[i] - g[i], e.lower[i], e.upper[i]);
    worst = std::max(worst, std::abs(projected));
  }
  return worst;
}

// Excitation → optimised variable.
Eigen::VectorXd ToVariable(const EliminatedProblem& e, const Eigen::VectorXd& u) {
  if (e.cost == MuscleCost::kExcitation) return u;
  Eigen::VectorXd a, slope;
  EliminatedProblem ex = e;
  ex.cost = MuscleCost::kExcitation;
  ex.Activation(u.data(), &a, &slope);
  return a;
}

}  // namespace

void StaticOptimizationOptions::validate() const {
  RequireInput(excitation_min >= 0 && excitation_min < excitation_max, "excitation_min",
               "0 <= excitation_min < excitation_max", excitation_min);
  RequireInput(excitation_max <= 1, "excitation_max", "excitation_max <= 1", excitation_max);
  RequireInputCount(max_iterations >= 1, "max_iterations", "an integer >= 1", max_iterations);
  RequireInput(activation_change_weight >= 0, "activation_change_weight", "a weight >= 0", activation_change_weight);
  RequireInput(function_tolerance > 0, "function_tolerance", "a number > 0", function_tolerance);
  RequireInput(gradient_tolerance > 0, "gradient_tolerance", "a number > 0", gradient_tolerance);
  RequireInput(parameter_tolerance > 0, "parameter_tolerance", "a number > 0", parameter_tolerance);
}

StaticOptimizationResult SolveStaticOptimization(const StaticOptimizationProblem& problem,
                                                 const Eigen::VectorXd& warm_start,
                                                 const StaticOptimizationOptions& options) {
  CheckProblem(problem);
  const int nm = problem.num_muscles();
  CheckSize(warm_start.size(), nm, "warm_start", "n_m entries");
  const EliminatedProblem e = Eliminate(problem, options);

  Eigen::VectorXd v = warm_start;
  for (int i = 0; i < nm; ++i)
    v[i] = std::isfinite(v[i]) ? std::clamp(v[i], e.lower[i], e.upper[i]) : e.lower[i];

  // Primal active-set method (header): state −1 at the lower bound, +1 at the upper, 0 free.
  std::vector<int> state(nm, 0);
  {
    const Eigen::VectorXd g = Gradient(e, v);
    for (int i = 0; i < nm; ++i) {
      if (v[i] == e.lower[i] && g[i] > 0) state[i] = -1;
      if (v[i] == e.upper[i] && g[i] < 0) state[i] = +1;
    }
  }
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  // Tolerances relative to the problem's gradient scale 1 + |C|(|d| + |C|): with small T_o
  // the reserve residuals and C are large and an absolute 1e-12 is below round-off (Ceres
  // then ends in "invalid steps").
  const double c_max = e.C.cwiseAbs().maxCoeff();
  const double gradient_scale = 1 + c_max * (e.d.cwiseAbs().maxCoeff() + c_max);
  const double gradient_tolerance = options.gradient_tolerance * gradient_scale;
  so.gradient_tolerance = gradient_tolerance;
  so.parameter_tolerance = options.parameter_tolerance;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  // The subproblems are (nearly) linear least squares: start with a huge trust region so
  // the LM steps are Gauss–Newton steps (Ceres' default radius 1e4 damps them and converges
  // linearly, stopping on the function tolerance with gradients ~1e-9).
  so.initial_trust_region_radius = 1e12;
  so.max_trust_region_radius = 1e16;

  int total_iterations = 0, subproblems = 0;
  bool kkt = false;
  int unconverged_subproblems = 0;  // "every subproblem converged" (header) needs all of them
  const int max_outer = 4 * nm + 10;
  for (int outer = 0; outer < max_outer && !kkt; ++outer) {
    std::vector<int> free;
    for (int i = 0; i < nm; ++i) {
      if (state[i] == -1) v[i] = e.lower[i];
      if (state[i] == +1) v[i] = e.upper[i];
      if (state[i] == 0) free.push_back(i);
    }
    Eigen::VectorXd target = v;
    if (!free.empty()) {
      Eigen::VectorXd z(free.size());
      for (size_t k = 0; k < free.size(); ++k) z[k] = v[free[k]];
      ceres::Problem cp;
      cp.AddResidualBlock(new FreeSetCost(e, free, v), nullptr, z.data());
      ceres::Solver::Summary summary;
      ceres::Solve(so, &cp, &summary);
      ++subproblems;
      total_iterations += static_cast<int>(summary.iterations.size()) - 1;
      if (summary.termination_type == ceres::FAILURE ||
          summary.termination_type == ceres::USER_FAILURE)
        throw NumericalError("static optimisation failed: " + summary.message);
      if (summary.termination_type != ceres::CONVERGENCE) ++unconverged_subproblems;
      for (size_t k = 0; k < free.size(); ++k) target[free[k]] = z[k];
    }
    // Step from the feasible v towards the subproblem's minimiser, stopping at the first
    // bound it would cross; that variable joins the active set.
    double alpha = 1;
    int blocking = -1;
    for (int i : free) {
      const double step = target[i] - v[i];
      if (target[i] < e.lower[i] && step < 0) {
        const double ai = (e.lower[i] - v[i]) / step;
        if (ai < alpha) { alpha = ai; blocking = i; }
      } else if (target[i] > e.upper[i] && step > 0) {
        const double ai = (e.upper[i] - v[i]) / step;
        if (ai < alpha) { alpha = ai; blocking = i; }
      }
    }
    if (blocking >= 0) {
      for (int i : free) v[i] = std::clamp(v[i] + alpha * (target[i] - v[i]), e.lower[i], e.upper[i]);
      state[blocking] = target[blocking] < e.lower[blocking] ? -1 : +1;
      continue;
    }
    v = target;
    // Multipliers of the active bounds: ∂(½cost)/∂vᵢ must point out of the box.
    const Eigen::VectorXd g = Gradient(e, v);
    int release = -1;
    double worst = 0;
    for (int i = 0; i < nm; ++i) {
      const double wrong = state[i] == -1 ? -g[i] : state[i] == +1 ? g[i] : 0.0;
      if (wrong > worst) { worst = wrong; release = i; }
    }
    if (release >= 0 && worst > gradient_tolerance) {
      state[release] = 0;
      continue;
    }
    kkt = true;
  }

  StaticOptimizationResult r;
  Eigen::VectorXd slope;
  e.Activation(v.data(), &r.predicted_activation, &slope);
  if (options.muscle_cost == MuscleCost::kExcitation) {
    r.excitation = v;
  } else {
    r.excitation.resize(nm);
    for (int i = 0; i < nm; ++i) {
      if (state[i] == -1) r.excitation[i] = options.excitation_min;
      else if (state[i] == +1) r.excitation[i] = options.excitation_max;
      else r.excitation[i] = ExcitationForActivation(v[i], problem.activation[i], problem.horizon,
                                                     problem.activation_dynamics[i],
                                                     options.excitation_min, options.excitation_max);
    }
  }
  r.reserve_control = e.d - e.C * r.predicted_activation;
  r.reserve_torque = problem.reserve_optimal_torque.cwiseProduct(r.reserve_control);
  r.predicted_force = problem.force_offset + problem.force_slope.cwiseProduct(r.predicted_activation);
  r.cost = v.squaredNorm() + r.reserve_control.squaredNorm() +
           options.activation_change_weight * (r.predicted_activation - problem.activation).squaredNorm();
  r.kkt_residual = KktResidual(e, v);
  r.gradient_scale = gradient_scale;
  const Eigen::VectorXd qddot = problem.qddot_passive + problem.qddot_per_force * r.predicted_force +
                                e.reserve * r.reserve_control;
  r.constraint_residual = (qddot - problem.qddot_target).cwiseAbs().maxCoeff();
  r.iterations = total_iterations;
  r.subproblems = subproblems;
  r.unconverged_subproblems = unconverged_subproblems;
  if (!kkt)
    r.outcome = Outcome::NotConverged("active-set limit: no KKT point after " + std::to_string(subproblems) +
                                      " subproblems (projected gradient " + FormatNumber(r.kkt_residual) + ")");
  else if (unconverged_subproblems > 0)
    r.outcome = Outcome::NotConverged(std::to_string(unconverged_subproblems) + " of " + std::to_string(subproblems) +
                                      " subproblems hit max_iterations " + std::to_string(options.max_iterations));
  else
    r.outcome = Outcome::Converged("KKT point: projected gradient " + FormatNumber(r.kkt_residual) + " <= " +
                                   FormatNumber(gradient_tolerance));
  return r;
}

double StaticOptimizationKktResidual(const StaticOptimizationProblem& problem,
                                     const Eigen::VectorXd& excitation,
                                     const StaticOptimizationOptions& options) {
  CheckProblem(problem);
  const EliminatedProblem e = Eliminate(problem, options);
  return KktResidual(e, ToVariable(e, excitation));
}

const Eigen::VectorXd& StaticOptimizationVariable(const StaticOptimizationResult& result,
                                                  const StaticOptimizationOptions& options) {
  return options.muscle_cost == MuscleCost::kExcitation ? result.excitation
                                                        : result.predicted_activation;
}

}  // namespace msk
