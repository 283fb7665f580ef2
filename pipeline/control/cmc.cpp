#include "pipeline/control/cmc.h"

#include <Eigen/LU>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "pipeline/core/error.h"
#include "pipeline/core/require.h"
#include "pipeline/core/units.h"

namespace msk {
namespace {


void CheckTrajectory(const JointTrajectory& m, int nq) {
  if (!(m.dt > 0) || !std::isfinite(m.dt)) throw InputError("", "dt", "expected a sample interval > 0 s");
  const Eigen::Index n = m.q.rows();
  if (n < 2) throw InputError("", "q_d", "expected at least 2 samples");
  auto check = [&](const Eigen::MatrixXd& x, const char* field) {
    if (x.rows() != n || x.cols() != nq)
      throw InputError("", field, "expected [" + std::to_string(n) + " x " + std::to_string(nq) + "], got [" +
                                      std::to_string(x.rows()) + " x " + std::to_string(x.cols()) + "]");
    for (Eigen::Index k = 0; k < n; ++k)
      for (int i = 0; i < nq; ++i)
        if (!std::isfinite(x(k, i)))
          throw InputError("", std::string(field) + "[" + std::to_string(k) + "][" + std::to_string(i) + "]",
                           "expected a finite number, got " + FormatNumber(x(k, i)));
  };
  check(m.q, "q_d");
  check(m.qdot, "qdot_d");
  check(m.qddot, "qddot_d");
}

// q̈_d at time t (linear interpolation; held at the ends).
Eigen::VectorXd DesiredAccelerationAt(const JointTrajectory& m, double t) {
  const int n = m.num_samples();
  const double s = t / m.dt;
  if (s <= 0) return m.qddot.row(0).transpose();
  if (s >= n - 1) return m.qddot.row(n - 1).transpose();
  const int k = static_cast<int>(std::floor(s));
  const double f = s - k;
  return ((1 - f) * m.qddot.row(k) + f * m.qddot.row(k + 1)).transpose();
}

StaticOptimizationProblem MakeProblem(const PlantLinearization& lin, const Eigen::VectorXd& target,
                                      const Eigen::VectorXd& activation, double horizon,
                                      const std::vector<ActivationDynamics>& dynamics,
                                      const Eigen::VectorXd& reserve_optimal_torque) {
  StaticOptimizationProblem p;
  p.qddot_target = target;
  p.qddot_passive = lin.qddot_passive;
  p.qddot_per_force = lin.qddot_per_force;
  p.qddot_per_reserve = lin.qddot_per_reserve;
  p.force_offset = lin.force_offset;
  p.force_slope = lin.force_slope;
  p.activation = activation;
  p.horizon = horizon;
  p.activation_dynamics = dynamics;
  p.reserve_optimal_torque = reserve_optimal_torque;
  return p;
}

// Below kMinSecant apart in a⁺ the secant is replaced by the forward difference with an
// excitation step kTangentStep (Δa⁺ ≈ 4e-3 over 10 ms), so the model varies continuously
// between windows (a large fallback step made the slope jump and the controls chatter).
constexpr double kMinSecant = 1e-3;
constexpr double kTangentStep = 0.01;

// The secant force model F(t+T) ≈ offset + slope·a⁺ through two window-integrated
// predictions (header, ForceModel::kWindowIntegrated); overwrites lin's force terms.
void FitWindowForceModel(const CmcPlant& plant, const Eigen::VectorXd& activation,
                         const Eigen::VectorXd& previous_u, const CmcOptions& o,
                         const std::vector<ActivationDynamics>& dynamics, const Eigen::VectorXd& qddot_now,
                         const Eigen::VectorXd& qddot_target, PlantLinearization* lin) {
  const int nm = static_cast<int>(activation.size());
  const double lo = o.optimizer.excitation_min, hi = o.optimizer.excitation_max, T = o.window;
  Eigen::VectorXd u1(nm), u2(nm), a1(nm), a2(nm);
  for (int i = 0; i < nm; ++i) {
    u1[i] = std::clamp(activation[i], lo, hi);
    u2[i] = std::clamp(previous_u[i], lo, hi);
    a1[i] = ActivationAfterWindow(u1[i], activation[i], T, dynamics[i]).activation;
    a2[i] = ActivationAfterWindow(u2[i], activation[i], T, dynamics[i]).activation;
    if (std::abs(a2[i] - a1[i]) < kMinSecant) {  // too close for a secant: a tangent step
      u2[i] = u1[i] + (u1[i] + kTangentStep <= hi ? kTangentStep : -kTangentStep);
      a2[i] = ActivationAfterWindow(u2[i], activation[i], T, dynamics[i]).activation;
    }
  }
  const Eigen::VectorXd f1 = plant.PredictTendonForces(u1, T, qddot_now, qddot_target);
  const Eigen::VectorXd f2 = plant.PredictTendonForces(u2, T, qddot_now, qddot_target);
  for (int i = 0; i < nm; ++i) {
    // Tendon force cannot fall with activation; a negative secant is round-off: use 0.
    const double slope = std::max(0.0, (f2[i] - f1[i]) / (a2[i] - a1[i]));
    lin->force_slope[i] = slope;
    lin->force_offset[i] = f1[i] - slope * a1[i];
  }
}

}  // namespace

void CmcOptions::validate() const {
  RequireInput(window > 0, "window", "a look-ahead window > 0 s", window);
  RequireInput(kp >= 0, "kp", "a gain >= 0", kp);
  RequireInput(kv >= 0, "kv", "a gain >= 0", kv);
  RequireInput(reserve_optimal_torque > 0, "reserve_optimal_torque", "an optimal torque > 0 N m",
               reserve_optimal_torque);
  RequireInput(max_reserve_torque > 0, "max_reserve_torque", "a torque > 0 N m", max_reserve_torque);
  RequireInputCount(initial_iterations >= 1, "initial_iterations", "an integer >= 1", initial_iterations);
  RequireInput(lock_optimal_torque > 0, "lock_optimal_torque", "an optimal torque > 0 N m", lock_optimal_torque);
  for (int c : locked_coordinates)
    RequireInputCount(c >= 0, "locked_coordinates", "coordinate indices >= 0", c);
  RequireInputCount(force_refits >= 0, "force_refits", "a count >= 0", force_refits);
  optimizer.validate();
}

CmcResult RunCmc(CmcPlant& plant, const JointTrajectory& movement, const CmcOptions& options,
                 const CmcProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  options.validate();
  const int nq = plant.num_coordinates(), nm = plant.num_muscles();
  CheckTrajectory(movement, nq);
  const int n = movement.num_samples();
  const double h = movement.dt;
  const std::vector<ActivationDynamics> dynamics = plant.activation_dynamics();
  MSK_DEMAND(static_cast<int>(dynamics.size()) == nm, "one activation model per muscle");
  const std::vector<std::string> names = plant.coordinate_names();
  // T_o per coordinate; a locked coordinate's reserve is its (cost-free) lock.
  Eigen::VectorXd reserve_scale = Eigen::VectorXd::Constant(nq, options.reserve_optimal_torque);
  std::vector<bool> locked(static_cast<size_t>(nq), false);
  for (int c : options.locked_coordinates) {
    if (c >= nq) throw InputError("", "locked_coordinates", "index " + std::to_string(c) + " >= " + std::to_string(nq));
    reserve_scale[c] = options.lock_optimal_torque;
    locked[static_cast<size_t>(c)] = true;
  }

  // ---- initial state: steady-state static optimisation at q̈_d(0), fibers in equilibrium.
  const Eigen::VectorXd q0 = movement.q.row(0).transpose(), qd0 = movement.qdot.row(0).transpose();
  Eigen::VectorXd a = Eigen::VectorXd::Constant(nm, options.optimizer.excitation_min);
  Eigen::VectorXd reserve_prev = Eigen::VectorXd::Zero(nq);  // reserves acting now
  // The activation-change penalty belongs to the windows: the steady state is Eq. 16 alone.
  StaticOptimizationOptions steady = options.optimizer;
  steady.activation_change_weight = 0;
  for (int it = 0; it < options.initial_iterations; ++it) {
    plant.Reset(0.0, q0, qd0, a);
    const PlantLinearization lin = plant.Linearize();
    const StaticOptimizationResult so = SolveStaticOptimization(
        MakeProblem(lin, movement.qddot.row(0).transpose(), a, std::numeric_limits<double>::infinity(),
                    dynamics, reserve_scale),
        a, steady);
    a = so.excitation;  // steady state: a = u
    reserve_prev = so.reserve_torque;
  }
  // The steady-state solution holds q̈ = q̈_d(0) with its reserves: they act from t = 0.
  plant.Reset(0.0, q0, qd0, a, reserve_prev);

  CmcResult r;
  r.coordinate_names = names;
  r.muscle_names = plant.muscle_names();
  r.locked_coordinates = options.locked_coordinates;
  r.t.resize(n);
  r.excitation.resize(nm, n);
  r.activation.resize(nm, n);
  r.muscle_force.resize(nm, n);
  r.predicted_force.resize(nm, n);
  r.q.resize(n, nq);
  r.qdot.resize(n, nq);
  r.q_desired = movement.q;
  r.tracking_error.resize(n, nq);
  r.reserve_torque.resize(n, nq);
  r.net_torque.resize(n, nq);
  r.solver_iterations.resize(n);
  r.solver_cost.resize(n);
  r.kkt_residual.resize(n);
  CmcSummary& s = r.summary;

  Eigen::VectorXd warm = a;    // the optimised variable (a⁺ or u) of the previous window
  Eigen::VectorXd warm_u = a;  // the previous window's excitations
  for (int k = 0; k < n; ++k) {
    const double t = k * h;
    const Eigen::VectorXd q = plant.q(), qdot = plant.qdot(), act = plant.activation();
    const Eigen::VectorXd force = plant.tendon_force();
    if (!q.allFinite() || !qdot.allFinite() || !act.allFinite())
      throw NumericalError("CMC: the plant state is not finite at sample " + std::to_string(k) +
                           " (t = " + FormatNumber(t) + " s)");
    const PlantLinearization now = plant.Linearize();
    const Eigen::VectorXd target =
        DesiredAccelerationAt(movement, t + options.window) +
        options.kv * (movement.qdot.row(k).transpose() - qdot) +
        options.kp * (movement.q.row(k).transpose() - q);
    // q̈(t) with the forces and reserves acting now.
    const Eigen::VectorXd qddot_now =
        now.qddot_passive + now.qddot_per_force * force + now.qddot_per_reserve * reserve_prev;
    PlantLinearization lin = now;
    if (options.state_prediction) {
      // The state at t+T if the acceleration ramps from q̈(t) to the target (header).
      const double T = options.window;
      const Eigen::VectorXd q_end = q + T * qdot + T * T * (qddot_now / 3 + target / 6);
      const Eigen::VectorXd qdot_end = qdot + 0.5 * T * (qddot_now + target);
      const PlantLinearization end = plant.LinearizeAt(q_end, qdot_end);
      lin.qddot_passive = end.qddot_passive;
      lin.qddot_per_force = end.qddot_per_force;
      lin.qddot_per_reserve = end.qddot_per_reserve;
    }
    if (options.force_model == ForceModel::kWindowIntegrated)
      FitWindowForceModel(plant, act, warm_u, options, dynamics, qddot_now, target, &lin);
    StaticOptimizationResult so = SolveStaticOptimization(
        MakeProblem(lin, target, act, options.window, dynamics, reserve_scale), warm,
        options.optimizer);
    int iterations = so.iterations;
    for (int r = 0; r < options.force_refits && options.force_model == ForceModel::kWindowIntegrated; ++r) {
      // Refit the secant through the solution just found and solve again.
      FitWindowForceModel(plant, act, so.excitation, options, dynamics, qddot_now, target, &lin);
      so = SolveStaticOptimization(
          MakeProblem(lin, target, act, options.window, dynamics, reserve_scale),
          StaticOptimizationVariable(so, options.optimizer), options.optimizer);
      iterations += so.iterations;
    }
    so.iterations = iterations;
    std::string over;
    for (int i = 0; i < nq; ++i)
      if (!locked[static_cast<size_t>(i)] && std::abs(so.reserve_torque[i]) > options.max_reserve_torque)
        over += (over.empty() ? "" : ", ") + names[i] + " " + FormatNumber(so.reserve_torque[i]) + " N m (q̈* " +
                FormatNumber(target[i]) + " rad/s^2)";
    if (!over.empty())
      throw NumericalError("CMC: infeasible window at sample " + std::to_string(k) + " (t = " + FormatNumber(t) +
                           " s): the muscles cannot produce the desired accelerations; the reserves would need " +
                           over + ", more than max_reserve_torque " + FormatNumber(options.max_reserve_torque) + " N m");
    // Muscle generalised forces B_r⁻¹·B_m·F at this state.
    const Eigen::VectorXd muscle_torque =
        now.qddot_per_reserve.partialPivLu().solve(now.qddot_per_force * force);

    r.t[k] = t;
    r.excitation.col(k) = so.excitation;
    r.activation.col(k) = act;
    r.muscle_force.col(k) = force;
    r.predicted_force.col(k) = so.predicted_force;
    r.q.row(k) = q.transpose();
    r.qdot.row(k) = qdot.transpose();
    r.tracking_error.row(k) = movement.q.row(k) - q.transpose();
    r.reserve_torque.row(k) = so.reserve_torque.transpose();
    r.net_torque.row(k) = (muscle_torque + so.reserve_torque).transpose();
    r.solver_iterations[k] = so.iterations;
    r.solver_cost[k] = so.cost;
    r.kkt_residual[k] = so.kkt_residual;
    s.total_iterations += so.iterations;
    s.max_window_iterations = std::max(s.max_window_iterations, so.iterations);
    s.nonconverged_windows += so.outcome.converged() ? 0 : 1;
    s.worst_kkt_residual = std::max(s.worst_kkt_residual, so.kkt_residual);

    if (k + 1 < n) plant.Advance(so.excitation, so.reserve_torque, h);
    warm = StaticOptimizationVariable(so, options.optimizer);
    warm_u = so.excitation;
    reserve_prev = so.reserve_torque;
    if (progress) progress(k + 1, n);
  }

  s.outcome = s.nonconverged_windows == 0
                  ? Outcome::Converged("every window's static optimisation converged (worst KKT residual " +
                                       FormatNumber(s.worst_kkt_residual) + ")")
                  : Outcome::NotConverged(std::to_string(s.nonconverged_windows) + " of " + std::to_string(n) +
                                          " windows' static optimisation did not converge (worst KKT residual " +
                                          FormatNumber(s.worst_kkt_residual) + ")");
  s.rms_error = (r.tracking_error.array().square().colwise().sum() / n).sqrt().transpose();
  s.peak_error = r.tracking_error.cwiseAbs().colwise().maxCoeff().transpose();
  s.peak_reserve = r.reserve_torque.cwiseAbs().colwise().maxCoeff().transpose();
  s.peak_net_torque = r.net_torque.cwiseAbs().colwise().maxCoeff().transpose();
  s.min_activation = r.activation.minCoeff();
  s.max_activation = r.activation.maxCoeff();
  s.min_excitation = r.excitation.minCoeff();
  s.max_excitation = r.excitation.maxCoeff();
  s.duration_s = (n - 1) * h;
  if (std::abs(options.window - h) <= 1e-12 * h) {
    const Eigen::MatrixXd e = r.predicted_force.leftCols(n - 1) - r.muscle_force.rightCols(n - 1);
    s.force_prediction_rms = std::sqrt(e.squaredNorm() / e.size());
  } else {
    s.force_prediction_rms = std::numeric_limits<double>::quiet_NaN();
  }
  s.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::vector<std::string> CheckCmcCriteria(const CmcResult& r, const CmcCriteria& c) {
  std::vector<std::string> failures;
  const CmcSummary& s = r.summary;
  for (Eigen::Index i = 0; i < s.rms_error.size(); ++i) {
    const std::string name = i < static_cast<Eigen::Index>(r.coordinate_names.size())
                                 ? r.coordinate_names[i]
                                 : std::to_string(i);
    if (s.rms_error[i] > c.max_rms_error)
      failures.push_back(name + ": tracking RMS " + FormatNumber(s.rms_error[i] * kDegPerRad) + " deg > " +
                         FormatNumber(c.max_rms_error * kDegPerRad));
    if (s.peak_error[i] > c.max_peak_error)
      failures.push_back(name + ": tracking peak " + FormatNumber(s.peak_error[i] * kDegPerRad) + " deg > " +
                         FormatNumber(c.max_peak_error * kDegPerRad));
    const bool locked = std::find(r.locked_coordinates.begin(), r.locked_coordinates.end(), i) != r.locked_coordinates.end();
    if (!locked && s.peak_reserve[i] > c.max_reserve_ratio * s.peak_net_torque[i])
      failures.push_back(name + ": peak reserve " + FormatNumber(s.peak_reserve[i]) + " N m > " +
                         FormatNumber(c.max_reserve_ratio) + " x peak net torque " + FormatNumber(s.peak_net_torque[i]) + " N m");
  }
  if (s.min_activation < c.min_activation - 1e-12 || s.max_activation > c.max_activation + 1e-12)
    failures.push_back("activations span [" + FormatNumber(s.min_activation) + ", " + FormatNumber(s.max_activation) +
                       "], outside [" + FormatNumber(c.min_activation) + ", " + FormatNumber(c.max_activation) + "]");
  return failures;
}

}  // namespace msk
