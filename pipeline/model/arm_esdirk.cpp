#include "pipeline/model/arm_esdirk.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "pipeline/core/error.h"
#include "pipeline/core/require.h"

namespace msk {
namespace {

}  // namespace

// ------------------------------------------------------------ tableaus
// Coefficients as the rationals published by Kennedy & Carpenter (Appl. Numer.
// Math. 44 (2003) 139–181, tables for ARK3(2)4L[2]SA and ARK4(3)6L[2]SA);
// tests/unit/model_arm_esdirk_test.cpp checks the order conditions.

EsdirkTableau EsdirkTableau::Ark324L2SA() {
  EsdirkTableau t;
  t.name = "ARK3(2)4L[2]SA-ESDIRK";
  t.order = 3;
  t.embedded_order = 2;
  const double g = 1767732205903.0 / 4055673282236.0;
  t.gamma = g;
  t.A = Eigen::MatrixXd::Zero(4, 4);
  t.A(1, 0) = g;
  t.A(1, 1) = g;
  t.A(2, 0) = 2746238789719.0 / 10658868560708.0;
  t.A(2, 1) = -640167445237.0 / 6845629431997.0;
  t.A(2, 2) = g;
  t.A(3, 0) = 1471266399579.0 / 7840856788654.0;
  t.A(3, 1) = -4482444167858.0 / 7529755066697.0;
  t.A(3, 2) = 11266239266428.0 / 11593286722821.0;
  t.A(3, 3) = g;
  t.b = t.A.row(3).transpose();
  t.d.resize(4);
  t.d << 2756255671327.0 / 12835298489170.0, -10771552573575.0 / 22201958757719.0,
      9247589265047.0 / 10645013368117.0, 2193209047091.0 / 5459859503100.0;
  t.c.resize(4);
  t.c << 0.0, 2 * g, 3.0 / 5.0, 1.0;
  return t;
}

EsdirkTableau EsdirkTableau::Ark436L2SA() {
  EsdirkTableau t;
  t.name = "ARK4(3)6L[2]SA-ESDIRK";
  t.order = 4;
  t.embedded_order = 3;
  const double g = 0.25;
  t.gamma = g;
  t.A = Eigen::MatrixXd::Zero(6, 6);
  t.A(1, 0) = g;
  t.A(2, 0) = 8611.0 / 62500.0;
  t.A(2, 1) = -1743.0 / 31250.0;
  t.A(3, 0) = 5012029.0 / 34652500.0;
  t.A(3, 1) = -654441.0 / 2922500.0;
  t.A(3, 2) = 174375.0 / 388108.0;
  t.A(4, 0) = 15267082809.0 / 155376265600.0;
  t.A(4, 1) = -71443401.0 / 120774400.0;
  t.A(4, 2) = 730878875.0 / 902184768.0;
  t.A(4, 3) = 2285395.0 / 8070912.0;
  t.A(5, 0) = 82889.0 / 524892.0;
  t.A(5, 1) = 0.0;
  t.A(5, 2) = 15625.0 / 83664.0;
  t.A(5, 3) = 69875.0 / 102672.0;
  t.A(5, 4) = -2260.0 / 8211.0;
  for (int i = 1; i < 6; ++i) t.A(i, i) = g;
  t.b = t.A.row(5).transpose();
  t.d.resize(6);
  t.d << 4586570599.0 / 29645900160.0, 0.0, 178811875.0 / 945068544.0, 814220225.0 / 1159782912.0,
      -3700637.0 / 11593932.0, 61727.0 / 225920.0;
  t.c.resize(6);
  t.c << 0.0, 0.5, 83.0 / 250.0, 31.0 / 50.0, 17.0 / 20.0, 1.0;
  return t;
}

EsdirkTableau EsdirkTableau::TrBdf2() {
  EsdirkTableau t;
  t.name = "TR-BDF2-ESDIRK";
  t.order = 2;
  t.embedded_order = 3;
  const double g = 1.0 - std::sqrt(2.0) / 2.0;
  const double w = std::sqrt(2.0) / 4.0;
  t.gamma = g;
  t.A = Eigen::MatrixXd::Zero(3, 3);
  t.A(1, 0) = g;
  t.A(1, 1) = g;
  t.A(2, 0) = w;
  t.A(2, 1) = w;
  t.A(2, 2) = g;
  t.b = t.A.row(2).transpose();
  t.d.resize(3);
  t.d << (1.0 - w) / 3.0, (3.0 * w + 1.0) / 3.0, g / 3.0;
  t.c.resize(3);
  t.c << 0.0, 2.0 * g, 1.0;
  return t;
}

EsdirkTableau EsdirkTableau::OfOrder(int order) {
  switch (order) {
    case 2: return TrBdf2();
    case 3: return Ark324L2SA();
    case 4: return Ark436L2SA();
    default: MSK_DEMAND(false, "EsdirkTableau::OfOrder: order 2, 3 or 4"); return {};
  }
}

// ------------------------------------------------------------ options

void EsdirkOptions::validate() const {
  RequireInput(initial_step > 0, "esdirk/initial_step", "a step > 0 [s]", initial_step);
  RequireInput(max_step >= 0, "esdirk/max_step", "a step >= 0 [s] (0 = no limit)", max_step);
  RequireInput(min_step > 0, "esdirk/min_step", "a step > 0 [s]", min_step);
  RequireInput(max_newton_iterations >= 1 && max_newton_iterations <= 50, "esdirk/max_newton_iterations", "1..50",
          max_newton_iterations);
  RequireInput(newton_tolerance > 0 && newton_tolerance < 1, "esdirk/newton_tolerance", "0 < value < 1", newton_tolerance);
  RequireInput(jacobian_refresh_rate > 0 && jacobian_refresh_rate < 1, "esdirk/jacobian_refresh_rate", "0 < value < 1",
          jacobian_refresh_rate);
  RequireInput(safety > 0 && safety <= 1, "esdirk/safety", "0 < value <= 1", safety);
  RequireInput(max_growth > 1, "esdirk/max_growth", "a ratio > 1", max_growth);
  RequireInput(max_shrink > 0 && max_shrink < 1, "esdirk/max_shrink", "0 < ratio < 1", max_shrink);
  RequireInput(newton_failure_shrink > 0 && newton_failure_shrink < 1, "esdirk/newton_failure_shrink", "0 < ratio < 1",
          newton_failure_shrink);
  RequireInput(hold_ratio >= 1, "esdirk/hold_ratio", "a ratio >= 1", hold_ratio);
  RequireInput(max_steps_per_call > 0, "esdirk/max_steps_per_call", "a count > 0", static_cast<double>(max_steps_per_call));
}

// ------------------------------------------------------------ integrator

EsdirkIntegrator::EsdirkIntegrator(StiffOdeSystem& system, const EsdirkTableau& tableau,
                                   const EsdirkOptions& options, const Eigen::VectorXd& tolerance)
    : sys_(system), tab_(tableau), opt_(options), n_(system.size()) {
  opt_.validate();
  MSK_DEMAND(tolerance.size() == n_, "EsdirkIntegrator: one tolerance per state");
  MSK_DEMAND((tolerance.array() > 0).all() && tolerance.allFinite(), "EsdirkIntegrator: tolerances must be > 0");
  MSK_DEMAND(tab_.stages() >= 2 && tab_.gamma > 0, "EsdirkIntegrator: bad tableau");
  inv_tol_ = tolerance.cwiseInverse();
  h_ = opt_.initial_step;
  if (opt_.max_step > 0) h_ = std::min(h_, opt_.max_step);
  F_.assign(tab_.stages(), Eigen::VectorXd::Zero(n_));
  prev_F_ = F_;
  prev_t_.assign(tab_.stages(), 0.0);
  psi_ = Z_ = fz_ = G_ = dZ_ = err_ = Eigen::VectorXd::Zero(n_);
  J_ = Eigen::MatrixXd::Zero(n_, n_);
}

double EsdirkIntegrator::WeightedNorm(const Eigen::VectorXd& e) const {
  if (opt_.norm == EsdirkOptions::Norm::kMax) return e.cwiseProduct(inv_tol_).cwiseAbs().maxCoeff();
  return std::sqrt(e.cwiseProduct(inv_tol_).squaredNorm() / n_);
}

void EsdirkIntegrator::Reset(double t, const Eigen::VectorXd& y) {
  MSK_DEMAND(y.size() == n_, "EsdirkIntegrator::Reset: wrong state size");
  // The previous step's stage derivatives only predict a continuation of the
  // same trajectory (an edit of the inputs keeps it, an edit of y does not).
  if (y_.size() != n_ || t != t_ || y != y_) have_prev_ = false;
  t_ = t;
  y_ = y;
  sys_.Derivative(t_, y_, &f0_);
  ++stats_.derivative_evaluations;
  jacobian_fresh_ = false;
}

void EsdirkIntegrator::RefreshJacobian() {
  sys_.Jacobian(t_, y_, f0_, &J_);
  ++stats_.jacobian_evaluations;
  have_jacobian_ = true;
  jacobian_fresh_ = true;
  lu_h_ = -1;  // W must be refactored
}

void EsdirkIntegrator::Factor(double h) {
  if (h == lu_h_) return;
  Eigen::MatrixXd W = -h * tab_.gamma * J_;
  W.diagonal().array() += 1.0;
  lu_.compute(W);
  lu_h_ = h;
  ++stats_.factorizations;
}

// Initial Newton iterate of stage i: y_n + ∫ F over [t_n, t_n + c_i h] with F
// the straight line through the two latest stage derivatives (this step's
// F_{i-1}, F_{i-2}, or for the first implicit stage F_1 = f(y_n) and the
// previous step's last stage before t_n). Extrapolating only f(y_n) (explicit
// Euler) put the first iterate several µm into or out of the 0.5 µm deep peg
// contact at h ≈ 10 ms, and Newton then failed in 40 % of the steps; this
// linear predictor cut the failures 5× (docs/model.md §6).
void EsdirkIntegrator::Predict(int i, double h) {
  const double len = tab_.c[i] * h;
  const double ta = t_ + tab_.c[i - 1] * h;
  const Eigen::VectorXd& Fa = F_[i - 1];
  double tb = ta;
  const Eigen::VectorXd* Fb = nullptr;
  if (i >= 2) {
    tb = t_ + tab_.c[i - 2] * h;
    Fb = &F_[i - 2];
  } else if (have_prev_) {
    for (int j = 0; j < tab_.stages(); ++j)
      if (prev_t_[j] < t_ && (Fb == nullptr || prev_t_[j] > tb)) {
        tb = prev_t_[j];
        Fb = &prev_F_[j];
      }
  }
  Z_ = y_;
  if (Fb == nullptr || std::abs(ta - tb) <= 1e-12 * h) {
    Z_ += len * Fa;
    return;
  }
  // ∫_{t_n}^{t_n+len} [F_b + (F_a − F_b)(τ − t_b)/(t_a − t_b)] dτ
  const double w = (t_ + 0.5 * len - tb) / (ta - tb);
  Z_ += (len * (1 - w)) * *Fb + (len * w) * Fa;
}

EsdirkIntegrator::Outcome EsdirkIntegrator::Attempt(double h, double* err_norm) {
  const int s = tab_.stages();
  const double hg = h * tab_.gamma;
  Factor(h);
  step_theta_ = 0;
  diverged_ = false;
  F_[0] = f0_;
  for (int i = 1; i < s; ++i) {
    psi_ = y_;
    for (int j = 0; j < i; ++j)
      if (tab_.A(i, j) != 0) psi_ += (h * tab_.A(i, j)) * F_[j];
    Predict(i, h);
    const double ti = t_ + tab_.c[i] * h;
    double prev = 0;
    bool converged = false;
    for (int k = 0; k < opt_.max_newton_iterations; ++k) {
      sys_.Derivative(ti, Z_, &fz_);
      ++stats_.derivative_evaluations;
      ++stats_.newton_iterations;
      if (!fz_.allFinite()) {
        diverged_ = true;
        ++stats_.newton_divergences;
        return Outcome::kNewtonFailed;
      }
      G_ = psi_ + hg * fz_ - Z_;  // W ΔZ = G
      dZ_ = lu_.solve(G_);
      Z_ += dZ_;
      const double dn = WeightedNorm(dZ_);
      if (!std::isfinite(dn)) {
        diverged_ = true;
        ++stats_.newton_divergences;
        return Outcome::kNewtonFailed;
      }
      if (k == 0) {
        // One iteration suffices only if the correction itself is below the
        // tolerance. (Trusting the previous stage's rate here, as RADAU5 does,
        // accepted unconverged stages in the contact: 6x more steps and a
        // result 4 µm off when the rate was carried over from tick to tick.)
        if (dn <= opt_.newton_tolerance) { converged = true; break; }
      } else {
        const double theta = dn / prev;
        step_theta_ = std::max(step_theta_, theta);
        if (theta >= 0.99) {
          diverged_ = true;
          ++stats_.newton_divergences;
          return Outcome::kNewtonFailed;
        }
        // Would the remaining iterations reach the tolerance at this rate?
        // (From the second rate on: the first one, far from the solution, is
        // often pessimistic.)
        const int left = opt_.max_newton_iterations - 1 - k;
        if (k >= 2 && left > 0 && std::pow(theta, left) / (1 - theta) * dn > opt_.newton_tolerance) {
          ++stats_.newton_slow;
          return Outcome::kNewtonFailed;
        }
        if (theta / (1 - theta) * dn <= opt_.newton_tolerance) { converged = true; break; }
      }
      if (dn == 0) { converged = true; break; }
      prev = dn;
    }
    if (!converged) {
      ++stats_.newton_slow;
      return Outcome::kNewtonFailed;
    }
    F_[i] = (Z_ - psi_) / hg;
  }
  err_.setZero();
  for (int j = 0; j < s; ++j) {
    const double w = tab_.b[j] - tab_.d[j];
    if (w != 0) err_ += (h * w) * F_[j];
  }
  err_ = lu_.solve(err_);  // filter: stiff components of the estimate are damped like the solution
  *err_norm = WeightedNorm(err_);
  if (!std::isfinite(*err_norm)) return Outcome::kNewtonFailed;
  return *err_norm <= 1 ? Outcome::kAccepted : Outcome::kErrorTestFailed;
}

void EsdirkIntegrator::AdvanceTo(double t_end) {
  MSK_DEMAND(f0_.size() == n_, "EsdirkIntegrator: Reset before AdvanceTo");
  MSK_DEMAND(t_end >= t_, "EsdirkIntegrator::AdvanceTo: t_end before t");
  const double q1 = 1.0 / (tab_.error_order() + 1);
  long taken = 0;
  while (t_ < t_end) {
    if (++taken > opt_.max_steps_per_call) {
      std::ostringstream m;
      m << "ESDIRK: more than " << opt_.max_steps_per_call << " steps before t = " << t_end << " s (at t = " << t_
        << " s, h = " << h_ << " s)";
      throw NumericalError(m.str());
    }
    if (!have_jacobian_) RefreshJacobian();
    // Land exactly on t_end; stretch by up to 10 % rather than leave a sliver.
    double h = h_;
    bool last = false;
    if (t_ + 1.1 * h >= t_end) {
      h = t_end - t_;
      last = true;
    }
    double en = 0;
    const Outcome out = Attempt(h, &en);
    if (out == Outcome::kAccepted) {
      for (int j = 0; j < tab_.stages(); ++j) prev_t_[j] = t_ + tab_.c[j] * h;
      prev_F_ = F_;
      have_prev_ = true;
      t_ = last ? t_end : t_ + h;
      y_ = Z_;
      sys_.Derivative(t_, y_, &f0_);
      ++stats_.derivative_evaluations;
      ++stats_.steps;
      const bool slow = step_theta_ > opt_.jacobian_refresh_rate;
      jacobian_fresh_ = false;
      if (slow) RefreshJacobian();
      double ratio = opt_.safety * std::pow(std::max(en, 1e-10), -q1);
      ratio = std::min(opt_.max_growth, std::max(opt_.max_shrink, ratio));
      // No growth right after a rejection (Hairer–Wanner): the step that
      // failed bounds the one that follows.
      if (rejected_) ratio = std::min(ratio, 1.0);
      rejected_ = false;
      double next = h * ratio;
      if (!last && ratio >= 1 && ratio <= opt_.hold_ratio) next = h;
      // A step shortened to land on t_end says little about the step the
      // solution allows: keep the earlier proposal unless this one is larger.
      if (last && ratio >= 1) next = std::max(next, h_);
      if (opt_.max_step > 0) next = std::min(next, opt_.max_step);
      h_ = next;
      continue;
    }
    rejected_ = true;
    if (out == Outcome::kNewtonFailed) {
      ++stats_.newton_failures;
      // A stale J explains slow convergence, not divergence (θ >= 0.99: the
      // iterate entered a contact that y_n, and so any J at y_n, does not
      // have): then only a smaller step helps. (Refreshing J there too cost
      // 15 % more evaluations through the first impact, measured.)
      if (!jacobian_fresh_ && !diverged_) {
        RefreshJacobian();  // retry the same step with a fresh J
      } else {
        h_ = opt_.newton_failure_shrink * h;
      }
    } else {
      ++stats_.error_test_failures;
      h_ = h * std::min(0.9, std::max(opt_.max_shrink, opt_.safety * std::pow(en, -q1)));
    }
    if (h_ < opt_.min_step) {
      std::ostringstream m;
      m << "ESDIRK: step size " << h_ << " s below the minimum " << opt_.min_step << " s at t = " << t_ << " s ("
        << (out == Outcome::kNewtonFailed ? "Newton iteration does not converge" : "error test fails") << ")";
      throw NumericalError(m.str());
    }
  }
}

}  // namespace msk
