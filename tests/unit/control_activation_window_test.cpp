#include "pipeline/control/activation_window.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pipeline/model/thelen_muscle.h"

namespace msk {
namespace {

// Oracle: the plant's own ODE (thelen_muscle.h, Eq. 1–2) integrated with RK4 in tiny steps.
double IntegrateThelenActivation(double u, double a0, double horizon) {
  ThelenParameters p;
  const int steps = 20000;
  const double h = horizon / steps;
  double a = a0;
  for (int i = 0; i < steps; ++i) {
    const double k1 = ActivationDerivative(u, a, p);
    const double k2 = ActivationDerivative(u, a + 0.5 * h * k1, p);
    const double k3 = ActivationDerivative(u, a + 0.5 * h * k2, p);
    const double k4 = ActivationDerivative(u, a + h * k3, p);
    a += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return a;
}

ActivationDynamics ThelenDefaults() {
  ThelenParameters p;
  ActivationDynamics d;
  d.activation_time_constant = p.activation_time_constant;
  d.deactivation_time_constant = p.deactivation_time_constant;
  d.minimum_activation = p.minimum_activation;
  return d;
}

TEST(ActivationWindow, MatchesTheIntegratedOdeOnBothBranches) {
  const ActivationDynamics d = ThelenDefaults();
  for (double T : {0.001, 0.010, 0.05}) {
    for (double a0 : {0.01, 0.1, 0.5, 0.95}) {
      for (double u : {0.02, 0.1, 0.3, 0.7, 1.0}) {
        const double expected = IntegrateThelenActivation(u, a0, T);
        const WindowActivation w = ActivationAfterWindow(u, a0, T, d);
        EXPECT_NEAR(w.activation, expected, 1e-11) << "T " << T << " a0 " << a0 << " u " << u;
        // Never overshoots u and moves towards it.
        EXPECT_LE(std::min(u, a0) - 1e-15, w.activation);
        EXPECT_LE(w.activation, std::max(u, a0) + 1e-15);
      }
    }
  }
}

TEST(ActivationWindow, SlopeMatchesFiniteDifferences) {
  const ActivationDynamics d = ThelenDefaults();
  const double h = 1e-7;
  for (double a0 : {0.05, 0.3, 0.8}) {
    for (double u : {0.02, 0.2, 0.45, 0.9}) {
      if (std::abs(u - a0) < 10 * h) continue;  // not across the kink
      const double fd = (ActivationAfterWindow(u + h, a0, 0.01, d).activation -
                         ActivationAfterWindow(u - h, a0, 0.01, d).activation) /
                        (2 * h);
      EXPECT_NEAR(ActivationAfterWindow(u, a0, 0.01, d).slope, fd, 1e-7) << a0 << " " << u;
    }
  }
}

TEST(ActivationWindow, SmallStepIsTheLinearFirstOrderResponse) {
  // Δ → 0: a₁ = u − (u − a₀)·exp(−T/τ(a₀)), slope 1 − exp(−T/τ(a₀)).
  const ActivationDynamics d = ThelenDefaults();
  const double a0 = 0.3, T = 0.01;
  const double tau_up = d.activation_time_constant * (0.5 + 1.5 * a0);
  const double tau_down = d.deactivation_time_constant / (0.5 + 1.5 * a0);
  for (double du : {1e-6, -1e-6}) {
    const double tau = du > 0 ? tau_up : tau_down;
    const WindowActivation w = ActivationAfterWindow(a0 + du, a0, T, d);
    EXPECT_NEAR((w.activation - a0) / du, 1 - std::exp(-T / tau), 1e-5);
    EXPECT_NEAR(w.slope, 1 - std::exp(-T / tau), 1e-5);
  }
  const WindowActivation same = ActivationAfterWindow(a0, a0, T, d);
  EXPECT_DOUBLE_EQ(same.activation, a0);
  EXPECT_NEAR(same.slope, 1 - std::exp(-T / tau_up), 1e-12);
}

TEST(ActivationWindow, SteadyStateAndClamping) {
  const ActivationDynamics d = ThelenDefaults();
  const WindowActivation ss = ActivationAfterWindow(0.4, 0.1, std::numeric_limits<double>::infinity(), d);
  EXPECT_DOUBLE_EQ(ss.activation, 0.4);
  EXPECT_DOUBLE_EQ(ss.slope, 1.0);
  // u below a_min acts as a_min (OpenSim control bounds), with zero slope.
  const WindowActivation low = ActivationAfterWindow(0.0, 0.2, 0.01, d);
  EXPECT_NEAR(low.activation, ActivationAfterWindow(d.minimum_activation, 0.2, 0.01, d).activation, 1e-15);
  EXPECT_EQ(low.slope, 0.0);
  EXPECT_DOUBLE_EQ(ActivationAfterWindow(0.7, 0.2, 0.0, d).activation, 0.2);
}

TEST(ActivationWindow, InverseMapRoundTrips) {
  const ActivationDynamics d = ThelenDefaults();
  for (double a0 : {0.01, 0.2, 0.7}) {
    for (double u : {0.02, 0.15, 0.2, 0.5, 1.0}) {
      const double a1 = ActivationAfterWindow(u, a0, 0.01, d).activation;
      EXPECT_NEAR(ExcitationForActivation(a1, a0, 0.01, d, 0.02, 1.0), u, 1e-10) << a0 << " " << u;
    }
    // Targets beyond reach return the bounds.
    EXPECT_EQ(ExcitationForActivation(1.0, a0, 0.01, d, 0.02, 1.0), 1.0);
    EXPECT_EQ(ExcitationForActivation(0.0, a0, 0.01, d, 0.02, 1.0), 0.02);
  }
  EXPECT_EQ(ExcitationForActivation(0.3, 0.3, 0.01, d, 0.02, 1.0), 0.3);
}

}  // namespace
}  // namespace msk
