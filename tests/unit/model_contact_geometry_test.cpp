// Oracle tests of the peg-hole geometry (pipeline/model/peg_hole_geometry.h):
// the closed-form three-point-contact state of docs/method.md §2 against an
// independent numerical solution of the contact conditions, its sign
// conventions, the critical tilt, the Euler convention and validation.
#include "pipeline/model/peg_hole_geometry.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "pipeline/core/error.h"
#include "pipeline/core/units.h"

namespace msk {
namespace {

// The three contact conditions written directly from the solids, with
// unknowns u = (x, y, z, phi1, phi2, psi): the bottom rim points at angles
// phi1, phi2 lie on the hole's top edge circle (z = 0, rho = R), and the edge
// point at angle psi lies on the peg's side (distance r from the axis) with the
// side tangent to the edge there (d(dist^2)/dpsi = 0). Solved by Newton with
// a finite-difference Jacobian from a crude start; no use of the closed form.
Eigen::Matrix<double, 6, 1> Conditions(const PegHoleGeometry& g, const Eigen::Matrix3d& R_HP,
                                       const Eigen::Matrix<double, 6, 1>& u) {
  const Eigen::Vector3d p = u.head<3>();
  const double r = g.peg_radius, R = g.hole_radius;
  auto rim = [&](double phi) {
    return Eigen::Vector3d(p + r * (std::cos(phi) * R_HP.col(0) + std::sin(phi) * R_HP.col(1)));
  };
  auto dist2 = [&](double psi) {
    const Eigen::Vector3d v = Eigen::Vector3d(R * std::cos(psi), R * std::sin(psi), 0) - p;
    const double s = v.dot(R_HP.col(2));
    return v.squaredNorm() - s * s;
  };
  Eigen::Matrix<double, 6, 1> e;
  const Eigen::Vector3d P1 = rim(u[3]), P2 = rim(u[4]);
  e[0] = P1.z();
  e[1] = P1.head<2>().squaredNorm() - R * R;
  e[2] = P2.z();
  e[3] = P2.head<2>().squaredNorm() - R * R;
  e[4] = dist2(u[5]) - r * r;
  const double h = 1e-6;
  e[5] = (dist2(u[5] + h) - dist2(u[5] - h)) / (2 * h);
  return e;
}

Eigen::Vector3d SolveContactConditions(const PegHoleGeometry& g, double tx, double ty) {
  PegPose pose;
  pose.theta_x = tx;
  pose.theta_y = ty;
  const Eigen::Matrix3d R_HP = RotationFromPose(pose);
  const Eigen::Vector3d a = R_HP.col(2);
  const Eigen::Vector3d h = Eigen::Vector3d(a.x(), a.y(), 0).normalized();
  // Crude start: centre displaced against the lean by the clearance-sized
  // amount R - r cos(tilt), at the top surface; rim points roughly at the
  // sides of the lean; edge point on the lean side.
  const double tilt = std::acos(a.z());
  Eigen::Matrix<double, 6, 1> u;
  u.head<3>() = -(g.hole_radius - g.peg_radius * std::cos(tilt)) * h;
  // rim angle of the lowest point (in the peg frame) = direction of +h
  const double phi_low = std::atan2(h.dot(R_HP.col(1)), h.dot(R_HP.col(0)));
  u[3] = phi_low + 95 * kRadPerDeg;
  u[4] = phi_low - 95 * kRadPerDeg;
  u[5] = std::atan2(h.y(), h.x());
  for (int it = 0; it < 60; ++it) {
    const Eigen::Matrix<double, 6, 1> e = Conditions(g, R_HP, u);
    if (e.norm() < 1e-20) break;
    Eigen::Matrix<double, 6, 6> J;
    for (int j = 0; j < 6; ++j) {
      Eigen::Matrix<double, 6, 1> up = u, um = u;
      const double step = 1e-7;
      up[j] += step;
      um[j] -= step;
      J.col(j) = (Conditions(g, R_HP, up) - Conditions(g, R_HP, um)) / (2 * step);
    }
    Eigen::Matrix<double, 6, 1> du = J.fullPivLu().solve(-e);
    const double big = du.cwiseAbs().maxCoeff();
    if (big > 0.05) du *= 0.05 / big;
    u += du;
  }
  EXPECT_LT(Conditions(g, R_HP, u).norm(), 1e-12);
  // The side contact must be above the peg's bottom face, and the two rim
  // points distinct, or Newton found a spurious root.
  const Eigen::Vector3d q(g.hole_radius * std::cos(u[5]), g.hole_radius * std::sin(u[5]), 0);
  EXPECT_GT((q - u.head<3>()).dot(a), 0);
  EXPECT_GT(std::abs(std::remainder(u[3] - u[4], 2 * 3.14159265358979323846)), 0.1);
  return u.head<3>();
}

TEST(ContactGeometry, ThreePointFormulaMatchesContactConditions) {
  PegHoleGeometry g;
  const double cases[][2] = {{8, 0}, {17.3, 0}, {30, 0}, {0, 12}, {0, -24},
                             {-10, 0}, {10, 10}, {-6, 15}, {5.5, 0}};
  for (const auto& c : cases) {
    SCOPED_TRACE(::testing::Message() << "theta_x " << c[0] << " theta_y " << c[1]);
    const ThreePointState s = AnalyticThreePointContact(g, c[0] * kRadPerDeg, c[1] * kRadPerDeg);
    ASSERT_TRUE(s.exists);
    const Eigen::Vector3d p = SolveContactConditions(g, c[0] * kRadPerDeg, c[1] * kRadPerDeg);
    EXPECT_NEAR(s.position.x(), p.x(), 1e-9);
    EXPECT_NEAR(s.position.y(), p.y(), 1e-9);
    EXPECT_NEAR(s.position.z(), p.z(), 1e-9);
  }
}

TEST(ContactGeometry, OffsetIsAgainstTheLeanForBothAxesAndSigns) {
  PegHoleGeometry g;
  const double t = 17.3 * kRadPerDeg;
  const ThreePointState px = AnalyticThreePointContact(g, t, 0);
  const ThreePointState nx = AnalyticThreePointContact(g, -t, 0);
  const ThreePointState py = AnalyticThreePointContact(g, 0, t);
  const ThreePointState ny = AnalyticThreePointContact(g, 0, -t);
  ASSERT_GT(px.x_c, 0);
  // theta_x > 0 leans the axis towards -y, so the centre settles at +y.
  EXPECT_NEAR(px.position.y(), px.x_c, 1e-15);
  EXPECT_NEAR(px.position.x(), 0, 1e-15);
  EXPECT_NEAR(nx.position.y(), -px.x_c, 1e-15);
  // theta_y > 0 leans the axis towards +x, so the centre settles at -x.
  EXPECT_NEAR(py.position.x(), -px.x_c, 1e-15);
  EXPECT_NEAR(py.position.y(), 0, 1e-15);
  EXPECT_NEAR(ny.position.x(), px.x_c, 1e-15);
  for (const ThreePointState* s : {&px, &nx, &py, &ny}) EXPECT_DOUBLE_EQ(s->z_c, px.z_c);
  // Published numbers of the paper's tilt, r = 37.5 mm, R = 37.65 mm.
  EXPECT_NEAR(px.x_c, 1.8465e-3, 1e-7);
  EXPECT_NEAR(px.z_c, -0.7051e-3, 1e-7);
}

TEST(ContactGeometry, NoThreePointStateBelowCriticalTilt) {
  PegHoleGeometry g;
  EXPECT_NEAR(g.critical_tilt() / kRadPerDeg, 5.1, 0.05);
  EXPECT_FALSE(AnalyticThreePointContact(g, 5.0 * kRadPerDeg, 0).exists);
  EXPECT_FALSE(AnalyticThreePointContact(g, 3 * kRadPerDeg, 3 * kRadPerDeg).exists);  // tilt 4.24 deg
  EXPECT_FALSE(AnalyticThreePointContact(g, 0, 0).exists);
  EXPECT_TRUE(AnalyticThreePointContact(g, 5.2 * kRadPerDeg, 0).exists);
  // Just above theta*, A -> 0 and z_c -> -cos(theta*) sqrt(R^2 - r^2).
  const ThreePointState s = AnalyticThreePointContact(g, g.critical_tilt() + 1e-9, 0);
  ASSERT_TRUE(s.exists);
  const double R = g.hole_radius, r = g.peg_radius;
  EXPECT_NEAR(s.z_c, -std::cos(g.critical_tilt()) * std::sqrt(R * R - r * r), 1e-8);
}

TEST(ContactGeometry, BodyFixedXYZConventionAndRoundTrip) {
  PegPose pose;
  pose.theta_x = 0.3;
  pose.theta_y = -0.2;
  pose.theta_z = 1.1;
  const Eigen::Matrix3d R = RotationFromPose(pose);
  auto rx = [](double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); };
  auto ry = [](double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); };
  auto rz = [](double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); };
  EXPECT_TRUE(R.isApprox(rx(0.3) * ry(-0.2) * rz(1.1), 1e-14));
  // theta_z spins the peg about its own axis: the axis formula ignores it.
  const Eigen::Vector3d a(std::sin(-0.2), -std::sin(0.3) * std::cos(-0.2),
                          std::cos(0.3) * std::cos(-0.2));
  EXPECT_TRUE(R.col(2).isApprox(a, 1e-14));
  const PegPose back = PoseFromRotation(R, Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(back.theta_x, 0.3, 1e-14);
  EXPECT_NEAR(back.theta_y, -0.2, 1e-14);
  EXPECT_NEAR(back.theta_z, 1.1, 1e-14);
  EXPECT_EQ(back.z, 3);
}

TEST(ContactGeometry, ValidationNamesTheField) {
  PegHoleGeometry g;
  g.hole_radius = g.peg_radius;
  try {
    g.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "peg_hole/hole_radius");
  }
  ContactParameters p;
  p.mu_static = 0.05;  // below mu_dynamic
  EXPECT_THROW(p.validate(), InputError);
  p = ContactParameters();
  p.stiffness = std::nan("");
  EXPECT_THROW(p.validate(), InputError);
  EXPECT_NO_THROW(ContactParameters().validate());
  EXPECT_NO_THROW(PegHoleGeometry().validate());
  EXPECT_THROW(AnalyticThreePointContact(PegHoleGeometry(), 1.6, 0), InputError);
}

}  // namespace
}  // namespace msk
