// Oracles for activation dynamics (docs/method.md Eq. 1–2): the rate against its
// formula, the clamping, the analytic solution of the step response (the ODE is
// separable), and the small-step time constants τ_act(0.5 + 1.5a) and
// τ_deact/(0.5 + 1.5a).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "pipeline/model/thelen_muscle.h"
#include "tests/common/thelen_sample.h"

namespace msk {
namespace {

// Classic RK4 on ȧ = ActivationDerivative(u, a); returns a(t_end).
double Integrate(double u, double a0, double t_end, double dt, const ThelenParameters& p,
                 const std::function<void(double, double)>& observe = nullptr) {
  double a = a0, t = 0;
  const int n = static_cast<int>(std::lround(t_end / dt));
  for (int i = 0; i < n; ++i) {
    const double k1 = ActivationDerivative(u, a, p);
    const double k2 = ActivationDerivative(u, a + 0.5 * dt * k1, p);
    const double k3 = ActivationDerivative(u, a + 0.5 * dt * k2, p);
    const double k4 = ActivationDerivative(u, a + dt * k3, p);
    a += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t += dt;
    if (observe) observe(t, a);
  }
  return a;
}

TEST(ThelenActivation, RateMatchesEquation) {
  const ThelenParameters p = testing::SampleMuscle();
  for (double a = 0.01; a <= 1.0; a += 0.07) {
    for (double u = 0.01; u <= 1.0; u += 0.09) {
      const double tau = u > a ? 0.015 * (0.5 + 1.5 * a) : 0.050 / (0.5 + 1.5 * a);
      EXPECT_NEAR(ActivationDerivative(u, a, p), (u - a) / tau, 1e-12) << u << " " << a;
      EXPECT_NEAR(ActivationTimeConstant(u, a, p), tau, 1e-17);
    }
  }
}

TEST(ThelenActivation, ClampsActivationAndExcitationToMinimumAndOne) {
  const ThelenParameters p = testing::SampleMuscle();
  // a below a_min behaves as a_min; u below a_min as a_min: no drive below a_min.
  EXPECT_EQ(ActivationDerivative(0.0, 0.01, p), 0.0);
  EXPECT_EQ(ActivationDerivative(-1.0, 0.01, p), 0.0);
  EXPECT_EQ(ActivationDerivative(0.5, -0.2, p), ActivationDerivative(0.5, 0.01, p));
  EXPECT_GT(ActivationDerivative(0.0, 0.005, p), -1e-300);  // never pushes further down
  // Above one.
  EXPECT_EQ(ActivationDerivative(1.7, 1.0, p), 0.0);
  EXPECT_EQ(ActivationDerivative(1.7, 0.4, p), ActivationDerivative(1.0, 0.4, p));
  EXPECT_EQ(ActivationDerivative(0.3, 1.3, p), ActivationDerivative(0.3, 1.0, p));
  // A long relaxation with u = 0 settles at a_min from above (near a_min the
  // decay is exponential with τ_deact/0.515 ≈ 0.097 s: ≈ 1e-9 left after 2 s).
  double lowest = 1.0;
  const double end =
      Integrate(0.0, 0.8, 2.0, 1e-4, p, [&](double, double a) { lowest = std::min(lowest, a); });
  EXPECT_NEAR(end, 0.01, 1e-8);
  EXPECT_GE(lowest, 0.01);
}

// t(a) for a step to u from a0: separable ODE, closed form (derived in docs/muscle.md).
double ActivationTime(double u, double a0, double a, double ta) {
  return ta * (-1.5 * (a - a0) - (0.5 + 1.5 * u) * std::log((u - a) / (u - a0)));
}
double DeactivationTime(double u, double a0, double a, double td) {
  return td / (0.5 + 1.5 * u) *
         (std::log((0.5 + 1.5 * a) / (0.5 + 1.5 * a0)) - std::log((u - a) / (u - a0)));
}

TEST(ThelenActivation, StepResponseMatchesAnalyticSolution) {
  const ThelenParameters p = testing::SampleMuscle();
  double worst = 0;
  // Full activation step 0.01 → 1 and a partial one 0.2 → 0.6.
  for (auto [u, a0] : {std::pair{1.0, 0.01}, std::pair{0.6, 0.2}}) {
    Integrate(u, a0, 0.08, 1e-5, p, [&](double t, double a) {
      if (u - a > 1e-4) worst = std::max(worst, std::abs(ActivationTime(u, a0, a, 0.015) - t));
    });
  }
  // Deactivation 1 → 0.01 and 0.7 → 0.3.
  for (auto [u, a0] : {std::pair{0.01, 1.0}, std::pair{0.3, 0.7}}) {
    Integrate(u, a0, 0.4, 1e-5, p, [&](double t, double a) {
      if (a - u > 1e-4) worst = std::max(worst, std::abs(DeactivationTime(u, a0, a, 0.05) - t));
    });
  }
  EXPECT_LT(worst, 1e-9);  // seconds
}

// Time for a small step u = a0 ± δ to cover 1 − 1/e of the way.
double TimeToOneTimeConstant(double u, double a0, const ThelenParameters& p) {
  const double target = a0 + (u - a0) * (1 - std::exp(-1.0));
  double t_cross = -1, prev_t = 0, prev_a = a0;
  Integrate(u, a0, 0.5, 1e-6, p, [&](double t, double a) {
    if (t_cross < 0 && (a - target) * (prev_a - target) <= 0) {
      t_cross = prev_t + (target - prev_a) / (a - prev_a) * (t - prev_t);
    }
    prev_t = t;
    prev_a = a;
  });
  return t_cross;
}

TEST(ThelenActivation, SmallStepTimeConstants) {
  const ThelenParameters p = testing::SampleMuscle();
  for (double a0 : {0.05, 0.3, 0.7}) {
    const double d = 1e-5;
    const double up = TimeToOneTimeConstant(a0 + d, a0, p);
    const double down = TimeToOneTimeConstant(a0 - d, a0, p);
    EXPECT_NEAR(up / (0.015 * (0.5 + 1.5 * a0)), 1.0, 1e-3) << a0;
    EXPECT_NEAR(down / (0.050 / (0.5 + 1.5 * a0)), 1.0, 1e-3) << a0;
  }
}

TEST(ThelenActivation, TimeConstantsFollowParameters) {
  ThelenParameters p = testing::SampleMuscle();
  p.activation_time_constant = 0.01;
  p.deactivation_time_constant = 0.04;
  p.minimum_activation = 0.02;
  EXPECT_NEAR(ActivationTimeConstant(1.0, 0.5, p), 0.01 * 1.25, 1e-17);
  EXPECT_NEAR(ActivationTimeConstant(0.0, 0.5, p), 0.04 / 1.25, 1e-17);
  EXPECT_EQ(ActivationDerivative(0.0, 0.02, p), 0.0);
}

}  // namespace
}  // namespace msk
