#include "pipeline/control/activation_window.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "pipeline/core/error.h"
#include "pipeline/core/require.h"

namespace msk {

void ActivationDynamics::validate() const {
  RequireInput(activation_time_constant > 0, "activation_time_constant", "a time constant > 0 s",
               activation_time_constant);
  RequireInput(deactivation_time_constant > 0, "deactivation_time_constant", "a time constant > 0 s",
               deactivation_time_constant);
  RequireInput(minimum_activation >= 0 && minimum_activation < 1, "minimum_activation", "0 <= a_min < 1",
               minimum_activation);
}

namespace {

// Newton on a convex increasing function from a point right of its root: the iterates
// decrease monotonically to the root. `eval` returns (value, slope).
template <class F>
double NewtonFromAbove(F eval, double s) {
  for (int it = 0; it < 60; ++it) {
    const auto [value, slope] = eval(s);
    const double step = value / slope;
    const double next = std::max(0.0, s - step);
    if (std::abs(next - s) <= 1e-15 * std::max(1.0, s)) return next;
    s = next;
  }
  return s;  // 60 monotone Newton steps are far beyond what double precision needs
}

}  // namespace

WindowActivation ActivationAfterWindow(double excitation, double activation, double horizon,
                                       const ActivationDynamics& d, bool clamp_excitation) {
  MSK_DEMAND(std::isfinite(excitation) && std::isfinite(activation), "non-finite u or a");
  MSK_DEMAND(horizon >= 0, "window length must be >= 0");
  const double a0 = std::clamp(activation, d.minimum_activation, 1.0);
  double u = excitation, clamp_slope = 1.0;
  if (clamp_excitation) {
    u = std::clamp(excitation, d.minimum_activation, 1.0);
    // Clamping u makes a₁ flat in the raw excitation outside [a_min, 1].
    clamp_slope = (excitation >= d.minimum_activation && excitation <= 1.0) ? 1.0 : 0.0;
  } else {
    MSK_DEMAND(u > -1.0 / 3.0, "the unclamped activation map needs u > -1/3");
  }
  WindowActivation out;
  if (std::isinf(horizon)) {
    out.activation = u;
    out.slope = clamp_slope;
    return out;
  }
  if (horizon == 0) {
    out.activation = a0;
    out.slope = 0;
    return out;
  }
  const double delta = std::abs(u - a0);
  const double cu = 0.5 + 1.5 * u;
  double r = 1, ds_du = 0, s = 0;
  if (u >= a0) {
    const double c = horizon / d.activation_time_constant;
    s = NewtonFromAbove(
        [&](double x) {
          const double e = std::exp(-x);
          return std::make_pair(cu * x - 1.5 * delta * (1 - e) - c, cu - 1.5 * delta * e);
        },
        (c + 1.5 * delta) / cu);
    r = std::exp(-s);
    const double a1 = u - delta * r;
    // f_u at fixed s (∂Δ/∂u = 1), f_s = 0.5 + 1.5a₁.
    const double f_u = 1.5 * s - 1.5 * (1 - r);
    ds_du = -f_u / (0.5 + 1.5 * a1);
    out.activation = a1;
    // a₁ = u − Δ·e^{−s}: ∂a₁/∂u = 1 − r + Δ·r·∂s/∂u.
    out.slope = (1 - r + delta * r * ds_du) * clamp_slope;
  } else {
    const double c = cu * horizon / d.deactivation_time_constant;
    const double ca0 = 0.5 + 1.5 * a0;
    s = NewtonFromAbove(
        [&](double x) {
          const double ca1 = cu + 1.5 * delta * std::exp(-x);
          return std::make_pair(x + std::log(ca1 / ca0) - c, cu / ca1);
        },
        c + std::log(ca0 / cu));
    r = std::exp(-s);
    const double a1 = u + delta * r;
    const double ca1 = 0.5 + 1.5 * a1;
    // g_u at fixed s (∂Δ/∂u = −1), g_s = (0.5 + 1.5u)/(0.5 + 1.5a₁).
    const double g_u = 1.5 * (1 - r) / ca1 - 1.5 * horizon / d.deactivation_time_constant;
    ds_du = -g_u / (cu / ca1);
    out.activation = a1;
    // a₁ = u + Δ·e^{−s}: ∂a₁/∂u = 1 − r − Δ·r·∂s/∂u.
    out.slope = (1 - r - delta * r * ds_du) * clamp_slope;
  }
  return out;
}

double ExcitationForActivation(double target, double activation, double horizon,
                               const ActivationDynamics& d, double u_lo, double u_hi) {
  MSK_DEMAND(u_lo < u_hi && u_lo > -1.0 / 3.0, "bad excitation bracket");
  MSK_DEMAND(std::isfinite(target), "non-finite target activation");
  if (std::isinf(horizon)) return std::clamp(target, u_lo, u_hi);
  MSK_DEMAND(horizon > 0, "the inverse activation map needs a window > 0");
  const double a0 = std::clamp(activation, d.minimum_activation, 1.0);
  if (target == a0 && a0 >= u_lo && a0 <= u_hi) return a0;
  auto f = [&](double u) { return ActivationAfterWindow(u, a0, horizon, d, false); };
  double lo = u_lo, hi = u_hi;
  if (f(lo).activation >= target) return lo;
  if (f(hi).activation <= target) return hi;
  // Start from the linearised response a₁ ≈ a₀ + (u − a₀)(1 − e^{−T/τ}).
  double u = std::clamp(a0 + (target - a0) / std::max(f(a0).slope, 1e-3), lo, hi);
  for (int it = 0; it < 100; ++it) {
    const WindowActivation w = f(u);
    const double r = w.activation - target;
    if (std::abs(r) <= 1e-14) return u;
    (r > 0 ? hi : lo) = u;
    double next = w.slope > 0 ? u - r / w.slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (hi - lo <= 1e-15) return next;
    u = next;
  }
  return u;
}

}  // namespace msk
