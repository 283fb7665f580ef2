#include "pipeline/control/minimum_jerk.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/core/error.h"

namespace msk {
namespace {

TEST(MinimumJerk, EndpointsAreAtRest) {
  const ProfileSample a = MinimumJerk(0.2, 1.2, 2.0, 0.0);
  const ProfileSample b = MinimumJerk(0.2, 1.2, 2.0, 2.0);
  EXPECT_DOUBLE_EQ(a.position, 0.2);
  EXPECT_DOUBLE_EQ(b.position, 1.2);
  EXPECT_DOUBLE_EQ(a.velocity, 0);
  EXPECT_DOUBLE_EQ(b.velocity, 0);
  EXPECT_DOUBLE_EQ(a.acceleration, 0);
  EXPECT_DOUBLE_EQ(b.acceleration, 0);
  // Clamped outside the segment.
  EXPECT_DOUBLE_EQ(MinimumJerk(0.2, 1.2, 2.0, -1).position, 0.2);
  EXPECT_DOUBLE_EQ(MinimumJerk(0.2, 1.2, 2.0, 5).position, 1.2);
}

TEST(MinimumJerk, ClosedFormPointsOfEq13) {
  // Midpoint: s(1/2) = 1/2, s'(1/2) = 15/8, s''(1/2) = 0; s(1/4) = 10/64 - 15/256 + 6/1024.
  const double d = 0.3, T = 1.5;
  const ProfileSample m = MinimumJerk(0, d, T, T / 2);
  EXPECT_NEAR(m.position, d / 2, 1e-15);
  EXPECT_NEAR(m.velocity, 1.875 * d / T, 1e-15);
  EXPECT_NEAR(m.acceleration, 0, 1e-15);
  const ProfileSample q = MinimumJerk(0, d, T, T / 4);
  EXPECT_NEAR(q.position, d * (10.0 / 64 - 15.0 / 256 + 6.0 / 1024), 1e-15);
  // Peak acceleration at σ = (3 − √3)/6 is 10√3/3 · d/T².
  const double sigma = (3 - std::sqrt(3.0)) / 6;
  EXPECT_NEAR(MinimumJerk(0, d, T, sigma * T).acceleration, 10 * std::sqrt(3.0) / 3 * d / (T * T),
              1e-12);
}

TEST(MinimumJerk, DerivativesMatchFiniteDifferences) {
  const double d = -0.7, T = 0.8, h = 1e-6;
  for (double t = 0.05; t < T; t += 0.0731) {
    const ProfileSample p = MinimumJerk(0.1, 0.1 + d, T, t);
    const ProfileSample lo = MinimumJerk(0.1, 0.1 + d, T, t - h);
    const ProfileSample hi = MinimumJerk(0.1, 0.1 + d, T, t + h);
    EXPECT_NEAR(p.velocity, (hi.position - lo.position) / (2 * h), 1e-8) << t;
    EXPECT_NEAR(p.acceleration, (hi.velocity - lo.velocity) / (2 * h), 1e-7) << t;
  }
}

TEST(MinimumJerk, SwingIsC2AndReachesBothSides) {
  const double A = 0.17, T = 2.0;
  const RestToRestPath swing = MakeBasicProfile(BasicProfile::kSwing, A, T);
  EXPECT_DOUBLE_EQ(swing.duration(), T);
  EXPECT_NEAR(swing.Evaluate(T / 4).position, A, 1e-15);
  EXPECT_NEAR(swing.Evaluate(3 * T / 4).position, -A, 1e-15);
  EXPECT_NEAR(swing.Evaluate(T).position, 0, 1e-15);
  // Continuity of position, velocity, acceleration across the way-points.
  for (double tw : {T / 4, 3 * T / 4}) {
    const ProfileSample lo = swing.Evaluate(tw - 1e-9), hi = swing.Evaluate(tw + 1e-9);
    EXPECT_NEAR(lo.position, hi.position, 1e-9);
    EXPECT_NEAR(lo.velocity, hi.velocity, 1e-7);
    EXPECT_NEAR(lo.acceleration, hi.acceleration, 1e-5);
  }
  // Equal peak speed 7.5·A/T in all three segments, acceleration of both signs.
  const double vpeak = 7.5 * A / T;
  EXPECT_NEAR(std::abs(swing.Evaluate(T / 8).velocity), vpeak, 1e-12);
  EXPECT_NEAR(std::abs(swing.Evaluate(T / 2).velocity), vpeak, 1e-12);
  EXPECT_NEAR(std::abs(swing.Evaluate(7 * T / 8).velocity), vpeak, 1e-12);
  double amin = 0, amax = 0;
  for (double t = 0; t <= T; t += 1e-3) {
    amin = std::min(amin, swing.Evaluate(t).acceleration);
    amax = std::max(amax, swing.Evaluate(t).acceleration);
  }
  EXPECT_GT(amax, 0);
  EXPECT_LT(amin, 0);
  EXPECT_NEAR(amax, -amin, 1e-3 * amax);
}

TEST(MinimumJerk, OtherProfilesHaveTheirWaypoints) {
  const RestToRestPath ob = MakeBasicProfile(BasicProfile::kOutAndBack, 0.1, 1.0);
  EXPECT_NEAR(ob.Evaluate(0.5).position, 0.1, 1e-15);
  EXPECT_NEAR(ob.Evaluate(1.0).position, 0.0, 1e-15);
  const RestToRestPath dob = MakeBasicProfile(BasicProfile::kDoubleOutAndBack, 0.1, 1.0);
  EXPECT_NEAR(dob.Evaluate(0.25).position, 0.1, 1e-15);
  EXPECT_NEAR(dob.Evaluate(0.5).position, 0.0, 1e-15);
  EXPECT_NEAR(dob.Evaluate(0.75).position, -0.1, 1e-15);
}

TEST(MinimumJerk, ProfileNamesRoundTripAndBadNameIsInputError) {
  for (BasicProfile p :
       {BasicProfile::kSwing, BasicProfile::kOutAndBack, BasicProfile::kDoubleOutAndBack})
    EXPECT_EQ(ParseBasicProfile(BasicProfileName(p), "f", "/x"), p);
  EXPECT_THROW(ParseBasicProfile("zigzag", "paper.json", "/basic/profile"), InputError);
}

}  // namespace
}  // namespace msk
