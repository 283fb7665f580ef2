// Oracles for Thelen 2003's force–velocity relation (docs/method.md Eq. 5): the
// inverse against docs/method.md's text written independently here, known points,
// round trips over (a, f_L, v̂) in all four branches, continuity at the joints,
// the lengthening asymptote, and analytic derivatives against central differences.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "pipeline/model/thelen_muscle.h"
#include "tests/common/thelen_sample.h"

namespace msk {
namespace {

// docs/method.md §1 literally: v̂ = (0.25 + 0.75a)(F − a f_L)/b with the two b's, and
// the linear extrapolation (value and slope at the joint, slope by the
// quotient rule written out here) for F <= 0 and F >= 0.95·a·f_L·F_len.
double MethodVelocity(double a, double fl, double F) {
  const double Af = 0.25, Flen = 1.4, afl = a * fl, c = 0.25 + 0.75 * a;
  auto b_of = [&](double f) {
    return f <= afl ? afl + f / Af : (2 + 2 / Af) * (afl * Flen - f) / (Flen - 1);
  };
  auto db_of = [&](double f) { return f <= afl ? 1 / Af : -(2 + 2 / Af) / (Flen - 1); };
  auto v_of = [&](double f) { return c * (f - afl) / b_of(f); };
  const double F1 = 0.95 * afl * Flen;
  if (F > 0 && F < F1) return v_of(F);
  const double F0 = F <= 0 ? 0.0 : F1;
  const double b = b_of(F0);
  const double slope = c / b - c * (F0 - afl) / (b * b) * db_of(F0);
  return v_of(F0) + slope * (F - F0);
}

const std::vector<double> kActivations = {0.01, 0.05, 0.2, 0.5, 0.8, 1.0};
const std::vector<double> kForceLength = {0.05, 0.3, 0.7, 1.0};

TEST(ThelenForceVelocity, KnownPoints) {
  const ThelenParameters p = testing::SampleMuscle();
  for (double a : kActivations) {
    const double c = 0.25 + 0.75 * a;
    EXPECT_EQ(ForceVelocity(a, 0.0, p), 1.0) << a;           // f_V(0) = 1
    EXPECT_NEAR(ForceVelocity(a, -c, p), 0.0, 1e-15) << a;   // no force at −c·v_max
    for (double fl : kForceLength) {
      EXPECT_EQ(ForceVelocityInverse(a, fl, a * fl, p), 0.0);            // isometric
      EXPECT_NEAR(ForceVelocityInverse(a, fl, 0.0, p), -c, 1e-15);       // unloaded
      // The lengthening extrapolation starts at F = 0.95·a f_L F_len.
      const double v1 = ForceVelocityInverse(a, fl, 0.95 * 1.4 * a * fl, p);
      EXPECT_NEAR(ForceVelocity(a, v1, p), 0.95 * 1.4, 1e-13);
    }
  }
}

TEST(ThelenForceVelocity, InverseMatchesMethodTextOnAllBranches) {
  const ThelenParameters p = testing::SampleMuscle();
  for (double a : kActivations) {
    for (double fl : kForceLength) {
      const double afl = a * fl;
      for (double q = -0.6; q <= 1.8; q += 0.0137) {
        const double F = q * afl;
        const double expect = MethodVelocity(a, fl, F);
        EXPECT_NEAR(ForceVelocityInverse(a, fl, F, p), expect, 1e-13 * (1 + std::abs(expect)))
            << "a=" << a << " fl=" << fl << " q=" << q;
      }
    }
  }
}

TEST(ThelenForceVelocity, RoundTripVelocityToForceToVelocity) {
  const ThelenParameters p = testing::SampleMuscle();
  int extrapolated_short = 0, extrapolated_long = 0;
  for (double a : kActivations) {
    const double c = 0.25 + 0.75 * a;
    for (double fl : kForceLength) {
      for (double v = -2.0; v <= 2.0; v += 0.0173) {
        const double fv = ForceVelocity(a, v, p);
        const double F = a * fl * fv;
        extrapolated_short += v < -c;
        extrapolated_long += fv >= 0.95 * 1.4;
        EXPECT_NEAR(ForceVelocityInverse(a, fl, F, p), v, 1e-12 * (1 + std::abs(v)))
            << "a=" << a << " fl=" << fl << " v=" << v;
      }
    }
  }
  // The grid really visits both extrapolated branches.
  EXPECT_GT(extrapolated_short, 100);
  EXPECT_GT(extrapolated_long, 100);
}

TEST(ThelenForceVelocity, RoundTripForceToVelocityToForce) {
  const ThelenParameters p = testing::SampleMuscle();
  for (double a : kActivations) {
    for (double fl : kForceLength) {
      const double afl = a * fl;
      for (double q = -0.5; q <= 2.0; q += 0.0219) {
        const double v = ForceVelocityInverse(a, fl, q * afl, p);
        EXPECT_NEAR(afl * ForceVelocity(a, v, p), q * afl, 1e-12 * afl * (1 + std::abs(q)))
            << "a=" << a << " fl=" << fl << " q=" << q;
      }
    }
  }
}

TEST(ThelenForceVelocity, ContinuousAtEveryJointAndC1AtExtrapolationJoints) {
  const ThelenParameters p = testing::SampleMuscle();
  const double d = 1e-12;  // a jump would be O(c); the slope contributes < 1e-11
  for (double a : kActivations) {
    const double fl = 0.7, afl = a * fl;
    for (double q : {0.0, 1.0, 0.95 * 1.4}) {
      const double F = q * afl;
      const double left = ForceVelocityInverse(a, fl, F - d * afl, p);
      const double right = ForceVelocityInverse(a, fl, F + d * afl, p);
      EXPECT_NEAR(left, right, 1e-10) << "a=" << a << " q=" << q;
    }
    // Slopes agree at the extrapolation joints (q = 0 and q = 0.95 F_len) ...
    for (double q : {0.0, 0.95 * 1.4}) {
      const double sl = ForceVelocityInverseDerivative(a, fl, (q - 1e-9) * afl, p);
      const double sr = ForceVelocityInverseDerivative(a, fl, (q + 1e-9) * afl, p);
      EXPECT_NEAR(sl / sr, 1.0, 1e-7) << "a=" << a << " q=" << q;
    }
    // ... while Thelen's curve has a kink at v = 0: dv̂/dq is c·A_f/(1 + A_f) when
    // shortening and c/(2 + 2/A_f), half of it, when lengthening.
    const double c = 0.25 + 0.75 * a;
    EXPECT_NEAR(ForceVelocityInverseDerivative(a, fl, afl, p) * afl, c * 0.25 / 1.25, 1e-14);
    EXPECT_NEAR(ForceVelocityInverseDerivative(a, fl, afl * (1 + 1e-12), p) * afl, c / 10.0, 1e-12);
  }
}

TEST(ThelenForceVelocity, LengtheningApproachesFlenAsymptote) {
  ThelenParameters p = testing::SampleMuscle();
  // Default threshold: the Thelen branch stays below F_len, reaches 0.95 F_len at
  // the joint and is then continued linearly (may exceed F_len, as in OpenSim).
  const double a = 0.6;
  double last = 1.0;
  for (double v = 0.001; v < 0.3; v += 0.001) {
    const double fv = ForceVelocity(a, v, p);
    EXPECT_GT(fv, last);  // strictly increasing
    last = fv;
  }
  EXPECT_GT(ForceVelocity(a, 5.0, p), 1.4);  // linear continuation
  // Moving the threshold towards 1 exposes the asymptote f_V → F_len.
  p.fv_linear_extrap_threshold = 1.0 - 1e-9;
  double gap_prev = 1.0;
  for (double v : {1.0, 10.0, 100.0, 1000.0}) {
    const double gap = 1.4 - ForceVelocity(a, v, p);
    EXPECT_GT(gap, 0.0) << v;
    EXPECT_LT(gap, gap_prev) << v;
    gap_prev = gap;
  }
  EXPECT_LT(gap_prev, 2e-5);  // c(F_len − 1)/(c + 1000k) = 1.12e-5 at a = 0.6
  // ... and the gap is c(F_len − 1)/(c + v̂ k), k = (2 + 2/A_f)/(F_len − 1).
  const double c = 0.25 + 0.75 * a, k = 10.0 / 0.4;
  EXPECT_NEAR(1.4 - ForceVelocity(a, 100.0, p), c * 0.4 / (c + 100.0 * k), 1e-14);
}

TEST(ThelenForceVelocity, AnalyticDerivativesMatchCentralDifferences) {
  const ThelenParameters p = testing::SampleMuscle();
  for (double a : kActivations) {
    const double c = 0.25 + 0.75 * a;
    for (double v = -1.9; v < 1.9; v += 0.0231) {
      // Skip the kink at 0 and the joints at −c and v1 (FD straddles them).
      if (std::abs(v) < 1e-3 || std::abs(v + c) < 1e-3) continue;
      const double h = 1e-7;
      const double fd = (ForceVelocity(a, v + h, p) - ForceVelocity(a, v - h, p)) / (2 * h);
      const double an = ForceVelocityDerivative(a, v, p);
      EXPECT_NEAR(an, fd, 1e-6 * (1 + std::abs(fd))) << "a=" << a << " v=" << v;
    }
    for (double fl : kForceLength) {
      const double afl = a * fl;
      for (double q = -0.4; q < 1.7; q += 0.0213) {
        if (std::abs(q) < 1e-3 || std::abs(q - 1) < 1e-3 || std::abs(q - 1.33) < 1e-3) continue;
        const double h = 1e-7 * afl, F = q * afl;
        const double fd = (ForceVelocityInverse(a, fl, F + h, p) -
                           ForceVelocityInverse(a, fl, F - h, p)) / (2 * h);
        const double an = ForceVelocityInverseDerivative(a, fl, F, p);
        EXPECT_NEAR(an, fd, 1e-6 * (1 + std::abs(fd))) << "a=" << a << " fl=" << fl << " q=" << q;
        EXPECT_GT(an, 0.0);
      }
    }
  }
}

TEST(ThelenForceVelocity, ForceVelocityIndependentOfForceLength) {
  // v̂(F) depends on F only through F/(a f_L), so f_V(v̂; a) has no f_L.
  const ThelenParameters p = testing::SampleMuscle();
  for (double a : kActivations) {
    for (double q : {-0.3, 0.2, 0.9, 1.2, 1.5}) {
      const double v1 = ForceVelocityInverse(a, 0.05, q * a * 0.05, p);
      const double v2 = ForceVelocityInverse(a, 1.0, q * a * 1.0, p);
      EXPECT_NEAR(v1, v2, 1e-14 * (1 + std::abs(v1)));
    }
  }
}

}  // namespace
}  // namespace msk
