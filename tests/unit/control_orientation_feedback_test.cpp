// The low-precision feedback (rounding to the 0.5° grid) and the error rate of Eq. 31–32.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/control/orientation_feedback.h"
#include "pipeline/core/error.h"
#include "pipeline/core/units.h"

namespace msk {
namespace {

TEST(OrientationFeedback, QuantiseRoundsToTheNearestMultiple) {
  const double q = 0.5 * kRadPerDeg;
  EXPECT_DOUBLE_EQ(Quantise(0.74 * kRadPerDeg, q), q);
  EXPECT_DOUBLE_EQ(Quantise(0.76 * kRadPerDeg, q), 2 * q);
  EXPECT_DOUBLE_EQ(Quantise(-0.26 * kRadPerDeg, q), -q);
  EXPECT_DOUBLE_EQ(Quantise(0.24 * kRadPerDeg, q), 0.0);
  EXPECT_DOUBLE_EQ(Quantise(17.3 * kRadPerDeg, q), 35 * q);  // 17.3/0.5 = 34.6 → 17.5°
}

TEST(OrientationFeedback, QuantisationErrorIsAtMostHalfAStep) {
  const double q = 0.5 * kRadPerDeg;
  for (int i = -2000; i <= 2000; ++i) {
    const double x = i * 0.0137 * kRadPerDeg;
    const double s = Quantise(x, q);
    EXPECT_LE(std::abs(s - x), 0.5 * q + 1e-15) << x;
    EXPECT_NEAR(std::remainder(s, q), 0.0, 1e-15) << x;
  }
}

TEST(OrientationFeedback, HighPrecisionIsTheTrueOrientation) {
  const OrientationFeedback high(FeedbackKind::kHighPrecision, 0.5 * kRadPerDeg);
  const OrientationFeedback low(FeedbackKind::kLowPrecision, 0.5 * kRadPerDeg);
  const Eigen::Vector2d theta(0.3012, -0.0047);
  EXPECT_EQ(high.Seen(theta), theta);
  const Eigen::Vector2d seen = low.Seen(theta);
  EXPECT_NEAR(seen[0], Quantise(0.3012, 0.5 * kRadPerDeg), 0);
  EXPECT_NEAR(seen[1], -0.5 * kRadPerDeg, 1e-15);  // −0.27° → −0.5°
  EXPECT_THROW(OrientationFeedback(FeedbackKind::kLowPrecision, 0.0), InputError);
  EXPECT_EQ(ParseFeedbackKind("low-precision"), FeedbackKind::kLowPrecision);
  EXPECT_THROW(ParseFeedbackKind("medium"), InputError);
}

TEST(OrientationFeedback, ErrorRateIsTheBackwardDifference) {
  ErrorRate rate(0.01);
  EXPECT_EQ(rate.Update(Eigen::Vector2d(1.0, 2.0)), Eigen::Vector2d::Zero());
  const Eigen::Vector2d r = rate.Update(Eigen::Vector2d(1.5, 1.0));
  EXPECT_NEAR(r[0], 50.0, 1e-12);
  EXPECT_NEAR(r[1], -100.0, 1e-12);
  rate.Reset();
  EXPECT_EQ(rate.Update(Eigen::Vector2d(7.0, 7.0)), Eigen::Vector2d::Zero());
}

}  // namespace
}  // namespace msk
