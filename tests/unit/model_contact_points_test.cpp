// Oracle tests of the analytic contact detection and force law
// (pipeline/model/peg_hole_contact_points.h): the three-point pose gives
// exactly its three contacts with first-order depths; the elastic force is the
// gradient of the contact energy (finite differences), which checks every
// normal, edge-edge included; random drops agree with an independent sampled
// overlap test; the Hunt-Crossley and friction laws.
#include "pipeline/core/units.h"
#include "pipeline/model/peg_hole_contact_points.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

namespace msk {
namespace {

Eigen::Matrix3d Rot(double tx, double ty, double tz = 0) {
  PegPose p;
  p.theta_x = tx;
  p.theta_y = ty;
  p.theta_z = tz;
  return RotationFromPose(p);
}

int Count(const std::vector<ContactPoint>& cs, ContactFeature f) {
  int n = 0;
  for (const auto& c : cs) n += c.feature == f;
  return n;
}

double MaxDepth(const std::vector<ContactPoint>& cs) {
  double d = 0;
  for (const auto& c : cs) d = std::max(d, c.depth);
  return d;
}

TEST(ContactPoints, ThreePointPoseHasExactlyItsThreeContacts) {
  const PegHoleGeometry g;
  const ContactParameters prm;
  const double cases[][2] = {{8, 0}, {17.3, 0}, {30, 0}, {0, -8}, {0, 24}, {-12, 9}};
  for (const auto& c : cases) {
    SCOPED_TRACE(::testing::Message() << "theta_x " << c[0] << " theta_y " << c[1]);
    const Eigen::Matrix3d R = Rot(c[0] * kRadPerDeg, c[1] * kRadPerDeg);
    const ThreePointState s = AnalyticThreePointContact(g, c[0] * kRadPerDeg, c[1] * kRadPerDeg);
    ASSERT_TRUE(s.exists);
    const double h = 1e-8;
    const Eigen::Vector3d down(0, 0, -h);
    EXPECT_TRUE(FindPegHoleContacts(g, prm, R, s.position - down).empty());
    const auto cs = FindPegHoleContacts(g, prm, R, s.position + down);
    ASSERT_EQ(cs.size(), 3u);
    EXPECT_EQ(Count(cs, ContactFeature::kEdgeSide), 1);
    EXPECT_EQ(Count(cs, ContactFeature::kEdgeEdge), 2);
    for (const auto& k : cs) {
      // Lowering the peg by h deepens a contact of normal n by h n_z (first order).
      EXPECT_NEAR(k.depth, h * k.normal.z(), 1e-4 * h);
      EXPECT_NEAR(k.normal.norm(), 1, 1e-12);
      if (k.feature == ContactFeature::kEdgeSide) {
        // The side contact is on the hole's edge on the lean side, normal
        // perpendicular to the peg axis.
        EXPECT_NEAR((k.point - g.hole_radius * s.lean_direction).norm(), 0, 1e-9);
        EXPECT_NEAR(k.normal.dot(R.col(2)), 0, 1e-9);
      } else {
        EXPECT_NEAR(std::hypot(k.point.x(), k.point.y()), g.hole_radius, 1e-7);
        EXPECT_LT(k.point.dot(s.lean_direction), 0);  // rim rests on the far side
      }
    }
  }
}

TEST(ContactPoints, NothingWhenApartOrCentredInTheBore) {
  const PegHoleGeometry g;
  const ContactParameters prm;
  EXPECT_TRUE(FindPegHoleContacts(g, prm, Rot(0.2, 0.1), Eigen::Vector3d(0, 0, 0.05)).empty());
  // Level and centred anywhere in the bore: 0.15 mm clearance all round.
  for (double z : {0.001, -0.001, -0.03, -0.0799})
    EXPECT_TRUE(FindPegHoleContacts(g, prm, Rot(0, 0), Eigen::Vector3d(0, 0, z)).empty()) << z;
  // Level, on the top face, 1 um above it.
  EXPECT_TRUE(FindPegHoleContacts(g, prm, Rot(0, 0), Eigen::Vector3d(0.1, 0, 1e-6)).empty());
}

// A level peg standing across the mouth (it missed the hole): its bottom face
// rests on the lune between the rim and the top edge, carried at the lune's
// two tips (rim crossing the edge, normal +z), the rim's far point on the top
// face and the edge point under the face, all as deep as the peg is pressed.
TEST(ContactPoints, LevelPegAcrossTheMouthStandsOnTheLune) {
  const PegHoleGeometry g;
  const ContactParameters prm;
  for (double x : {0.001, 0.02}) {
    SCOPED_TRACE(x);
    const auto cs = FindPegHoleContacts(g, prm, Rot(0, 0, 0.3), Eigen::Vector3d(x, 0, -1e-6));
    ASSERT_EQ(cs.size(), 4u);
    EXPECT_EQ(Count(cs, ContactFeature::kEdgeEdge), 2);
    EXPECT_EQ(Count(cs, ContactFeature::kRimTopFace), 1);
    EXPECT_EQ(Count(cs, ContactFeature::kEdgeBottomFace), 1);
    double xmin = 1, xmax = -1, ymin = 1, ymax = -1;
    for (const auto& c : cs) {
      EXPECT_NEAR(c.depth, 1e-6, 1e-12);
      EXPECT_NEAR(c.normal.z(), 1, 1e-9);
      xmin = std::min(xmin, c.point.x());
      xmax = std::max(xmax, c.point.x());
      ymin = std::min(ymin, c.point.y());
      ymax = std::max(ymax, c.point.y());
    }
    // 20 mm off: the supports surround the peg's centre. 1 mm off the lune is
    // a thin crescent beside the centre, so a peg free to rotate tips in.
    if (x > 0.01) {
      EXPECT_LT(xmin, x);
    } else {
      EXPECT_GT(xmin, x);
    }
    EXPECT_GT(xmax, x);
    EXPECT_LT(ymin, -0.03);
    EXPECT_GT(ymax, 0.03);
  }
}

// Sum of k delta^1.5 n over the contacts (the elastic part of the force).
Eigen::Vector3d ElasticForce(const ContactParameters& prm, const std::vector<ContactPoint>& cs) {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (const auto& c : cs) f += prm.stiffness * std::pow(c.depth, 1.5) * c.normal;
  return f;
}
double Energy(const PegHoleGeometry& g, const ContactParameters& prm, const Eigen::Matrix3d& R,
              const Eigen::Vector3d& p) {
  double e = 0;
  for (const auto& c : FindPegHoleContacts(g, prm, R, p)) e += ContactElasticEnergy(prm, c.depth);
  return e;
}

TEST(ContactPoints, ElasticForceIsMinusEnergyGradient) {
  const PegHoleGeometry g;
  const ContactParameters prm;
  struct Case {
    const char* name;
    Eigen::Matrix3d R;
    Eigen::Vector3d p;
    ContactFeature expect;
  };
  std::vector<Case> cases;
  {  // three-point state, 2 um low: edge-edge and edge-side
    const auto s = AnalyticThreePointContact(g, 17.3 * kRadPerDeg, 0);
    cases.push_back({"three-point", Rot(17.3 * kRadPerDeg, 0), s.position + Eigen::Vector3d(0, 1e-6, -2e-6),
                     ContactFeature::kEdgeEdge});
  }
  // Level peg standing on the top face, 1 um deep: lowest point + companions.
  cases.push_back({"level-on-face", Rot(0, 0), Eigen::Vector3d(0.09, 0.01, -1e-6),
                   ContactFeature::kRimTopFace});
  // Tilted peg on the top face outside the mouth.
  {
    const Eigen::Matrix3d R = Rot(4 * kRadPerDeg, 7 * kRadPerDeg);
    const Eigen::Vector3d a = R.col(2);
    cases.push_back({"tilted-on-face", R,
                     Eigen::Vector3d(0.09, 0.0, g.peg_radius * std::hypot(a.x(), a.y()) - 1.5e-6),
                     ContactFeature::kRimTopFace});
  }
  // Peg in the bore, tilted 1 deg about x (leaning to -y): bottom rim 1 um
  // into the wall at +y, side 1 um onto the top edge at -y (two-point contact).
  {
    const double t = 1 * kRadPerDeg, r = g.peg_radius, Rh = g.hole_radius;
    const double yc = Rh - r * std::cos(t) + 1e-6;               // rim's +y point at R + 1 um
    const double ya = (r - 1e-6) / std::cos(t) - Rh;             // axis crossing z = 0
    const double z = -(yc - ya) / std::tan(t);
    cases.push_back({"in-bore", Rot(t, 0), Eigen::Vector3d(0, yc, z), ContactFeature::kRimWall});
  }
  // Level peg straddling the mouth, 1 um deep: its bottom face rests on the
  // top edge (and its rim on the top face). With any tilt the rim's lowest
  // point always reaches the top face first, so this is the face-on-edge case.
  cases.push_back({"face-on-edge", Rot(0, 0), Eigen::Vector3d(0.02, 0, -1e-6),
                   ContactFeature::kEdgeBottomFace});
  // Peg at the hole bottom, tilted slightly, resting on its lowest rim point.
  cases.push_back({"on-bottom", Rot(0.05 * kRadPerDeg, 0),
                   Eigen::Vector3d(0, 0, -g.hole_depth + g.peg_radius * std::sin(0.05 * kRadPerDeg) - 1e-6),
                   ContactFeature::kRimBottom});
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const auto cs = FindPegHoleContacts(g, prm, c.R, c.p);
    ASSERT_GE(Count(cs, c.expect), 1);
    const Eigen::Vector3d f = ElasticForce(prm, cs);
    Eigen::Vector3d grad;
    const double h = 2e-10;
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d dp = Eigen::Vector3d::Zero();
      dp[i] = h;
      grad[i] = (Energy(g, prm, c.R, c.p + dp) - Energy(g, prm, c.R, c.p - dp)) / (2 * h);
    }
    EXPECT_LT((f + grad).norm(), 2e-3 * f.norm()) << "f " << f.transpose() << " -grad "
                                                  << -grad.transpose();
  }
}

// Independent overlap test by sampling: rim points inside the hole block and
// top-edge points inside the peg. Exact where it says "overlap"; it can miss
// overlaps thinner than its sample spacing.
bool SampledOverlap(const PegHoleGeometry& g, const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  const int n = 20000;
  const double r = g.peg_radius, Rh = g.hole_radius;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * i / n;
    const Eigen::Vector3d P = p + r * (std::cos(t) * R.col(0) + std::sin(t) * R.col(1));
    const double rho = std::hypot(P.x(), P.y());
    if (P.z() < 0 && rho > Rh && rho < g.top_face_radius) return true;
    if (P.z() < -g.hole_depth) return true;
    const Eigen::Vector3d v = Eigen::Vector3d(Rh * std::cos(t), Rh * std::sin(t), 0) - p;
    const double s = v.dot(R.col(2));
    if (s > 0 && s < g.peg_length && (v - s * R.col(2)).norm() < r) return true;
  }
  return false;
}

TEST(ContactPoints, RandomDropsAgreeWithSampledOverlap) {
  const PegHoleGeometry g;
  const ContactParameters prm;
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> U(0, 1);
  int tested = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double tilt = 30 * kRadPerDeg * U(rng), dir = 2 * kPi * U(rng);
    const Eigen::Matrix3d R =
        Rot(tilt * std::cos(dir), tilt * std::sin(dir), 2 * kPi * U(rng));
    const double rad = 0.006 * std::sqrt(U(rng)), ang = 2 * kPi * U(rng);
    const double x = rad * std::cos(ang), y = rad * std::sin(ang);
    const double z_hi = g.peg_radius * std::sin(tilt) + 1e-6, z_lo = -0.02;
    auto detect = [&](double z) {
      return !FindPegHoleContacts(g, prm, R, Eigen::Vector3d(x, y, z)).empty();
    };
    auto sampled = [&](double z) { return SampledOverlap(g, R, Eigen::Vector3d(x, y, z)); };
    if (!sampled(z_lo)) continue;  // drops into the bore
    ASSERT_FALSE(detect(z_hi));
    // Walk down to the first touching height, then bisect (contacts deeper
    // than the capture range are not tracked, so no bisection over them).
    double hi = z_hi, lo = z_hi;
    while (lo > z_lo && !detect(lo)) {
      hi = lo;
      lo -= 2e-5;
    }
    ASSERT_GT(lo, z_lo);
    for (int k = 0; k < 45; ++k) {
      const double mid = 0.5 * (hi + lo);
      (detect(mid) ? lo : hi) = mid;
    }
    const double z_det = hi;
    SCOPED_TRACE(::testing::Message() << "trial " << trial << " tilt " << tilt / kRadPerDeg << " x " << x
                                    << " y " << y << " z_det " << z_det);
    // Never miss an overlap the samples see (scan above the first detected
    // contact); never report one where the samples see none 30 um deeper.
    for (double z = z_det + 1e-8; z < z_hi; z += (z < z_det + 1e-4 ? 1e-5 : 2.5e-4))
      ASSERT_FALSE(sampled(z)) << "missed overlap at z = " << z;
    EXPECT_TRUE(sampled(z_det - 3e-5));
    // Every depth grows at most 1:1 with the drop below first contact, so a
    // contact that appears from nowhere with a large depth is caught.
    for (double drop : {1e-7, 1e-6, 1e-5, 5e-5}) {
      const auto cs = FindPegHoleContacts(g, prm, R, Eigen::Vector3d(x, y, z_det - drop));
      ASSERT_FALSE(cs.empty()) << drop;
      EXPECT_LT(MaxDepth(cs), 1.01 * drop + 1e-9) << drop;
      EXPECT_GT(MaxDepth(cs), 0.02 * drop) << drop;
    }
    ++tested;
  }
  EXPECT_GT(tested, 40);
}

TEST(ContactPoints, HuntCrossleyAndRegularisedFriction) {
  ContactParameters prm;
  EXPECT_DOUBLE_EQ(FrictionCoefficient(prm, 0), 0);
  EXPECT_NEAR(FrictionCoefficient(prm, prm.transition_velocity), prm.mu_static, 1e-15);
  EXPECT_NEAR(FrictionCoefficient(prm, 1e3 * prm.transition_velocity), prm.mu_dynamic, 1e-6);
  // Rises monotonically to mu_s below v_t, falls towards mu_d above.
  double last = 0;
  for (int i = 1; i <= 100; ++i) {
    const double m = FrictionCoefficient(prm, prm.transition_velocity * i / 100);
    EXPECT_GT(m, last);
    last = m;
  }
  EXPECT_LT(FrictionCoefficient(prm, 3 * prm.transition_velocity), prm.mu_static);

  ContactPoint c;
  c.depth = 2e-6;
  c.normal = Eigen::Vector3d(0, 0, 1);
  ContactForce(prm, Eigen::Vector3d::Zero(), &c);
  EXPECT_NEAR(c.normal_force, prm.stiffness * std::pow(2e-6, 1.5), 1e-9);
  EXPECT_TRUE(c.force.isApprox(Eigen::Vector3d(0, 0, c.normal_force)));
  // Approaching at 0.1 m/s: factor 1 + 1.5 c 0.1; separating fast: no pull.
  ContactForce(prm, Eigen::Vector3d(0, 0, -0.1), &c);
  EXPECT_NEAR(c.normal_force, prm.stiffness * std::pow(2e-6, 1.5) * (1 + 0.15 * prm.dissipation),
              1e-9);
  ContactForce(prm, Eigen::Vector3d(0, 0, 10.0), &c);
  EXPECT_EQ(c.normal_force, 0);
  // Sliding along +x at 10 v_t: friction along -x, |f_t| = mu(v) f_n.
  ContactForce(prm, Eigen::Vector3d(10 * prm.transition_velocity, 0, 0), &c);
  EXPECT_NEAR(c.force.x(), -FrictionCoefficient(prm, 10 * prm.transition_velocity) * c.normal_force,
              1e-12);
  EXPECT_NEAR(c.force.y(), 0, 1e-15);
  EXPECT_DOUBLE_EQ(ContactElasticEnergy(prm, 2e-6), prm.stiffness * std::pow(2e-6, 2.5) / 2.5);
}

}  // namespace
}  // namespace msk
