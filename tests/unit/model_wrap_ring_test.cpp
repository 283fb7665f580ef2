// Oracle tests of the retinaculum ring (WrapRing, pipeline/model/muscle_path.h):
// a segment through the hole stays straight; in a plane of symmetry the bend
// is at the rim point in that plane, with the length in closed form; in
// general the rim point is the minimiser of |P − X| + |X − S| found by a dense
// scan (independent of the Newton solve); the length is stationary in the rim
// point, so ∂l/∂P is the unit vector from the rim point to P (what makes point
// forces at the rim equal −T∂l/∂q); lift-off is C¹; a segment that does not
// pass through the ring is flagged.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/core/units.h"
#include "pipeline/model/muscle_path.h"

namespace msk {
namespace {

using SimTK::Vec3;

// A ring frame that is not the identity, so that frames are exercised.
SimTK::Transform RingFrame() {
  return SimTK::Transform(SimTK::Rotation(SimTK::BodyRotationSequence, 0.4, SimTK::XAxis, -0.7, SimTK::YAxis, 1.1,
                                          SimTK::ZAxis),
                          Vec3(0.012, -0.03, 0.021));
}

TEST(WrapRing, ThroughTheHoleTheRingIsSlack) {
  const SimTK::Transform X = RingFrame();
  const double rho = 0.008;
  const Vec3 P = X * Vec3(0.003, -0.002, -0.04), S = X * Vec3(-0.002, 0.004, 0.05);
  const WrapResult r = WrapRing(P, S, X, rho);
  EXPECT_FALSE(r.active);
  EXPECT_FALSE(r.inside);
  EXPECT_DOUBLE_EQ(r.length, (S - P).norm());
}

TEST(WrapRing, InAPlaneOfSymmetryTheBendIsAtTheRimPointInThatPlane) {
  const SimTK::Transform X = RingFrame();
  const double rho = 0.003, x0 = 0.011, h1 = 0.03, h2 = 0.045;
  const Vec3 P = X * Vec3(x0, 0, -h1), S = X * Vec3(x0, 0, h2);
  const WrapResult r = WrapRing(P, S, X, rho);
  ASSERT_TRUE(r.active);
  EXPECT_NEAR((r.t1 - X * Vec3(rho, 0, 0)).norm(), 0, 1e-14);
  EXPECT_EQ(r.t1, r.t2);
  const double d = x0 - rho;
  EXPECT_NEAR(r.length, std::hypot(d, h1) + std::hypot(d, h2), 1e-15);
  EXPECT_NEAR(r.angle, std::atan(d / h1) + std::atan(d / h2), 1e-12);
}

TEST(WrapRing, TheRimPointMinimisesTheLength) {
  const SimTK::Transform X = RingFrame();
  const double rho = 0.008;
  // Oblique segments crossing outside the hole in several directions.
  const Vec3 ends[][2] = {{Vec3(0.02, 0.01, -0.03), Vec3(0.004, 0.025, 0.04)},
                          {Vec3(-0.015, 0.002, 0.02), Vec3(-0.01, -0.03, -0.06)},
                          {Vec3(0.001, -0.03, -0.01), Vec3(0.02, -0.012, 0.012)}};
  for (const auto& e : ends) {
    const Vec3 P = X * e[0], S = X * e[1];
    const WrapResult r = WrapRing(P, S, X, rho);
    ASSERT_TRUE(r.active);
    const auto f = [&](double phi) {
      const Vec3 Xr = X * Vec3(rho * std::cos(phi), rho * std::sin(phi), 0);
      return (Xr - P).norm() + (S - Xr).norm();
    };
    double best = 1e9, best_phi = 0;
    for (int k = 0; k < 200000; ++k) {
      const double phi = -kPi + 2 * kPi * k / 200000.0;
      if (f(phi) < best) best = f(phi), best_phi = phi;
    }
    // Golden-section refinement of the scan's bracket.
    double a = best_phi - 2 * kPi / 200000.0, b = best_phi + 2 * kPi / 200000.0;
    for (int k = 0; k < 100; ++k) {
      const double c = b - 0.618033988749895 * (b - a), d = a + 0.618033988749895 * (b - a);
      (f(c) < f(d) ? b : a) = (f(c) < f(d) ? d : c);
    }
    const double phi = 0.5 * (a + b);
    EXPECT_NEAR(r.length, f(phi), 1e-15);
    EXPECT_NEAR((r.t1 - X * Vec3(rho * std::cos(phi), rho * std::sin(phi), 0)).norm(), 0, 1e-9);
    EXPECT_LT(r.length, f(phi) + 1e-16);
  }
}

TEST(WrapRing, LengthIsStationaryInTheRimPoint) {
  const SimTK::Transform X = RingFrame();
  const double rho = 0.008, h = 1e-7;
  const Vec3 P = X * Vec3(0.02, 0.01, -0.03), S = X * Vec3(0.004, 0.025, 0.04);
  const WrapResult r = WrapRing(P, S, X, rho);
  ASSERT_TRUE(r.active);
  const Vec3 u = (P - r.t1) / (P - r.t1).norm();
  for (int k = 0; k < 3; ++k) {
    Vec3 dP(0);
    dP[k] = h;
    const double fd = (WrapRing(P + dP, S, X, rho).length - WrapRing(P - dP, S, X, rho).length) / (2 * h);
    EXPECT_NEAR(fd, u[k], 1e-7) << "component " << k;
  }
}

TEST(WrapRing, LiftOffIsContinuouslyDifferentiable) {
  // P moves along the ring frame's x so that the crossing point passes the rim.
  const SimTK::Transform X = RingFrame();
  const double rho = 0.005, h1 = 0.03, h2 = 0.04;
  const Vec3 S = X * Vec3(rho, 0.001, h2);
  // Crossing at x = rho exactly when P.x = rho, P.y = -0.001·h1/h2 (then the line passes (rho, 0, 0)).
  const double py = -0.001 * h1 / h2;
  const auto excess = [&](double eps) {
    const Vec3 P = X * Vec3(rho + eps, py, -h1);
    return WrapRing(P, S, X, rho).length - (S - P).norm();
  };
  EXPECT_EQ(excess(-1e-4), 0.0);  // inside the hole: straight
  // Outside: the excess over the straight line grows as ε², not ε.
  const double e1 = excess(1e-4), e2 = excess(2e-4);
  EXPECT_GT(e1, 0.0);
  EXPECT_NEAR(e2 / e1, 4.0, 0.05);
  EXPECT_LT(e1, 1e-6);
}

TEST(WrapRing, ASegmentThatDoesNotPassThroughIsFlagged) {
  const SimTK::Transform X = RingFrame();
  const WrapResult r = WrapRing(X * Vec3(0.02, 0, 0.01), X * Vec3(-0.02, 0, 0.03), X, 0.008);
  EXPECT_TRUE(r.inside);
  EXPECT_FALSE(r.active);
}

}  // namespace
}  // namespace msk
