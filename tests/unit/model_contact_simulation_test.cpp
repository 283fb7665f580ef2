// Simulation oracles of the peg-hole contact on Simbody (CPodes):
// the free peg with fixed orientation settles into the analytic three-point
// state (docs/method.md §2) for tilts about x and y of both signs; the settle error
// is the contact compliance and vanishes like k^(-2/3); below theta* the peg
// passes the mouth; penetration under assembly loads; static vs sliding
// friction against the analytic creep speed; the Force::Custom on an
// arbitrary body in arbitrary frames.
#include "pipeline/model/peg_hole_contact.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/core/units.h"
#include "pipeline/model/contact_check.h"

namespace msk {
namespace {

ContactCheckOptions Tilted(double tx_deg, double ty_deg) {
  ContactCheckOptions o;
  o.theta_x = tx_deg * kRadPerDeg;
  o.theta_y = ty_deg * kRadPerDeg;
  return o;
}

// Start at the hole centre: for every tilt that is on the steep (side-on-
// edge) flank of the bowl, which friction cannot hold (see docs/contact.md).
TEST(ContactSimulation, SettlesIntoAnalyticThreePointState) {
  const PegHoleGeometry g;
  const ContactParameters p;
  for (double tilt : {8.0, 17.3, 30.0}) {
    for (int axis = 0; axis < 2; ++axis) {
      for (double sign : {1.0, -1.0}) {
        const double tx = axis == 0 ? sign * tilt : 0, ty = axis == 1 ? sign * tilt : 0;
        SCOPED_TRACE(::testing::Message() << "theta_x " << tx << " theta_y " << ty);
        const ContactCheckResult r = RunContactCheck(g, p, Tilted(tx, ty));
        ASSERT_TRUE(r.analytic.exists);
        EXPECT_TRUE(r.at_rest) << r.outcome.message;
        EXPECT_FALSE(r.dropped_in);
        EXPECT_EQ(r.num_contacts, 3);
        EXPECT_LT(r.error, 2e-5) << "settled (" << r.x << ", " << r.y << ", " << r.z
                                 << ") analytic " << r.analytic.position.transpose();
      }
    }
  }
}

// The paper's initial offset is on the shallow (rim-on-edge) flank: the peg
// slides 36 mm with friction into the same state.
TEST(ContactSimulation, SlidesFromThePapersInitialOffset) {
  ContactCheckOptions o = Tilted(17.3, 0.3);
  o.x = -22.9e-3;
  o.y = 35.8e-3;
  const ContactCheckResult r = RunContactCheck(PegHoleGeometry(), ContactParameters(), o);
  EXPECT_TRUE(r.at_rest) << r.outcome.message;
  EXPECT_LT(r.error, 2e-5);
}

// The settled position differs from the rigid three-point state only by the
// contact compliance: depths scale like (F/k)^(2/3), so 8x the stiffness
// divides the error by 4, and Richardson extrapolation recovers the rigid
// (analytic) position.
TEST(ContactSimulation, SettleErrorIsComplianceAndVanishesWithStiffness) {
  const PegHoleGeometry g;
  ContactParameters p;
  const ContactCheckOptions o = Tilted(8, 0);
  const ContactCheckResult r1 = RunContactCheck(g, p, o);
  p.stiffness *= 8;
  const ContactCheckResult r8 = RunContactCheck(g, p, o);
  ASSERT_TRUE(r1.at_rest && r8.at_rest);
  EXPECT_NEAR(r1.error / r8.error, 4.0, 0.4);
  const Eigen::Vector3d p1(r1.x, r1.y, r1.z), p8(r8.x, r8.y, r8.z);
  const Eigen::Vector3d rigid = (4 * p8 - p1) / 3;
  EXPECT_LT((rigid - r1.analytic.position).norm(), 1.5e-6)
      << rigid.transpose() << " vs " << r1.analytic.position.transpose();
}

TEST(ContactSimulation, PassesTheMouthBelowCriticalTiltOnly) {
  const PegHoleGeometry g;
  const ContactParameters p;
  for (auto t : {std::pair<double, double>{4, 0}, {0, -4}, {3, 3}}) {
    const ContactCheckResult r = RunContactCheck(g, p, Tilted(t.first, t.second));
    EXPECT_FALSE(r.analytic.exists);
    EXPECT_TRUE(r.dropped_in) << t.first << " " << t.second << ": " << r.outcome.message;
  }
  const ContactCheckResult r6 = RunContactCheck(g, p, Tilted(6, 0));
  EXPECT_TRUE(r6.analytic.exists);
  EXPECT_FALSE(r6.dropped_in);
  EXPECT_TRUE(r6.at_rest) << r6.outcome.message;
  EXPECT_LT(r6.error, 4e-5);  // compliance error grows like 1/tan(theta)
}

TEST(ContactSimulation, PenetrationUnderAssemblyLoads) {
  const PegHoleGeometry g;
  const ContactParameters p;
  for (double push : {20.0, 50.0}) {
    ContactCheckOptions o = Tilted(17.3, 0);
    o.push_force = push;
    const ContactCheckResult r = RunContactCheck(g, p, o);
    ASSERT_TRUE(r.at_rest) << r.outcome.message;
    EXPECT_LT(r.settled_penetration, 3e-6) << push;  // clearance is 150 um
    EXPECT_GE(r.max_penetration, r.settled_penetration);
    EXPECT_LT(r.max_penetration, 2e-5) << push;      // 0.1 mm approach gap
    // Level peg standing on the top face.
    ContactCheckOptions f = Tilted(0, 0);
    f.x = 0.09;
    f.push_force = push;
    const ContactCheckResult rf = RunContactCheck(g, p, f);
    ASSERT_TRUE(rf.at_rest) << rf.outcome.message;
    EXPECT_EQ(rf.num_contacts, 3);  // the rim's tripod
    EXPECT_LT(rf.settled_penetration, 1e-6);
    EXPECT_NEAR(rf.z, -std::pow(push / 3 / p.stiffness, 2.0 / 3), 1e-9);
  }
}

// A level peg 1 mm off the axis misses the hole and stands on the top face
// across the mouth, on four supports, without sinking.
TEST(ContactSimulation, LevelPegThatMissesStandsAcrossTheMouth) {
  ContactCheckOptions o = Tilted(0, 0);
  o.x = 1e-3;
  o.push_force = 50;
  const ContactCheckResult r = RunContactCheck(PegHoleGeometry(), ContactParameters(), o);
  EXPECT_TRUE(r.at_rest) << r.outcome.message;
  EXPECT_FALSE(r.dropped_in);
  EXPECT_EQ(r.num_contacts, 4);
  EXPECT_NEAR(r.z, -std::pow(50.0 / 4 / ContactParameters().stiffness, 2.0 / 3), 1e-9);
  EXPECT_NEAR(r.x, 1e-3, 1e-9);
}

// Regularised friction has no true stiction: below mu_s N the peg creeps at
// the speed v* where mu(v*) N equals the push (v* < v_t); above mu_s N it
// accelerates at about (T - mu_d N)/m. The lateral push ramps up over 0.1 s
// from rest in contact.
TEST(ContactSimulation, StaticAndSlidingFrictionOnTheTopFace) {
  const PegHoleGeometry g;
  const ContactParameters p;
  const double N = 20;
  ContactCheckOptions o = Tilted(0, 0);
  o.x = 0.09;
  o.push_force = N;
  o.max_time = 0.3;
  o.record_trajectory = true;
  o.lateral_force_y = 0.8 * p.mu_static * N;
  double lo = 0, hi = p.transition_velocity;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (FrictionCoefficient(p, mid) * N < o.lateral_force_y ? lo : hi) = mid;
  }
  const ContactCheckResult below = RunContactCheck(g, p, o);
  EXPECT_FALSE(below.at_rest);
  EXPECT_EQ(below.num_contacts, 3);
  EXPECT_LT(below.final_speed, p.transition_velocity);
  EXPECT_NEAR(below.final_speed, lo, 0.02 * lo);
  EXPECT_LT(std::abs(below.y), o.max_time * p.transition_velocity);

  o.lateral_force_y = 1.2 * p.mu_static * N;
  const ContactCheckResult above = RunContactCheck(g, p, o);
  ASSERT_GT(above.trajectory.size(), 200u);
  const ContactCheckSample& s1 = above.trajectory[199];  // t = 0.2 s, force at full value
  const ContactCheckSample& s2 = above.trajectory.back();
  const double a = (o.lateral_force_y - p.mu_dynamic * N) / o.peg_mass;
  EXPECT_GT(above.final_speed, 20 * p.transition_velocity);
  EXPECT_NEAR((s2.speed - s1.speed) / (s2.t - s1.t), a, 0.1 * a);
  EXPECT_GT(above.y, 1e-3);
}

// Orientation servo for a free peg (stands in for the arm's wrist): torque
// -K (rotation error) - D (omega - omega_d) towards Rx(theta_d(t)), theta_d a
// minimum-jerk path (docs/method.md Eq. 13-14) from theta0 to 0 in T seconds.
class TiltServo : public SimTK::Force::Custom::Implementation {
 public:
  TiltServo(const SimTK::MobilizedBody& b, double K, double D, double theta0, double T)
      : b_(b), K_(K), D_(D), theta0_(theta0), T_(T) {}
  double Target(double t, double* rate) const {
    const double s = std::min(1.0, t / T_);
    *rate = t < T_ ? -theta0_ * 30 * s * s * (1 - s) * (1 - s) / T_ : 0;
    return theta0_ * (1 - s * s * s * (10 - 15 * s + 6 * s * s));
  }
  void calcForce(const SimTK::State& st, SimTK::Vector_<SimTK::SpatialVec>& bf,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    double rate = 0;
    const SimTK::Rotation Rd(Target(st.getTime(), &rate), SimTK::XAxis);
    const SimTK::Vec4 aa = (~Rd * b_.getBodyRotation(st)).convertRotationToAngleAxis();
    const SimTK::Vec3 err = Rd * (aa[0] * SimTK::Vec3(aa[1], aa[2], aa[3]));
    const SimTK::Vec3 w = b_.getBodyAngularVelocity(st) - SimTK::Vec3(rate, 0, 0);
    bf[b_.getMobilizedBodyIndex()][0] += -K_ * err - D_ * w;
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  SimTK::MobilizedBody b_;
  double K_, D_, theta0_, T_;
};

// ARIE stages 3-4 with a free peg (6 DoF): from the 17.3 deg three-point state,
// pushed down with 20 N at its top, its tilt servoed to 0 along a 2 s
// minimum-jerk path. It stays in the bowl, passes the mouth once the tilt has
// fallen through theta* (5.1 deg) and slides into the bore.
TEST(ContactSimulation, RotatingPegDropsInWhenTiltPassesCriticalTilt) {
  using namespace SimTK;
  const PegHoleGeometry g;
  const ContactParameters prm;
  MultibodySystem system;
  SimbodyMatterSubsystem matter(system);
  GeneralForceSubsystem forces(system);
  const double m = 1.0, L = g.peg_length, r = g.peg_radius;
  const Vec3 com(0, 0, L / 2);
  Body::Rigid body(
      MassProperties(m, com, m * UnitInertia::cylinderAlongZ(r, L / 2).shiftFromCentroid(-com)));
  MobilizedBody::Free peg(matter.Ground(), Transform(), body, Transform());
  PegHoleContact* contact = AddPegHoleContact(forces, peg, Transform(), Transform(), g, prm);
  Force::ConstantForce(forces, peg, Vec3(0, 0, L), Vec3(0, 0, -20));
  const double theta0 = 17.3 * kRadPerDeg, K = 50, I = m * (3 * r * r + L * L) / 12 + m * L * L / 4;
  Force::Custom(forces, new TiltServo(peg, K, 2 * std::sqrt(K * I), theta0, 2.0));
  system.realizeTopology();
  State state = system.getDefaultState();
  const ThreePointState s0 = AnalyticThreePointContact(g, theta0, 0);
  peg.setQToFitTransform(state, Transform(Rotation(theta0, XAxis),
                                          Vec3(s0.position[0], s0.position[1], s0.position[2] + 1e-5)));
  CPodesIntegrator integ(system, CPodes::BDF, CPodes::Newton);
  integ.setAccuracy(1e-4);
  integ.setOrderLimit(2);
  TimeStepper stepper(system, integ);
  stepper.initialize(state);
  double tilt_at_entry = -1, t_entry = -1;
  for (int k = 1; k <= 200; ++k) {
    stepper.stepTo(0.01 * k);
    const State& st = integ.getState();
    system.realize(st, Stage::Velocity);
    const ContactReport rep = contact->Evaluate(st);
    const double tilt = std::acos(std::cos(rep.pose.theta_x) * std::cos(rep.pose.theta_y));
    // Above theta*, no deeper than the three-point state allows (z_c >= -3.34 mm).
    if (tilt > g.critical_tilt() + 0.5 * kRadPerDeg) {
      EXPECT_GT(rep.pose.z, -3.4e-3) << "t " << st.getTime() << " tilt " << tilt / kRadPerDeg;
    }
    const double rim_top = rep.pose.z + r * std::sin(tilt);
    if (t_entry < 0 && rim_top < -0.5e-3) {
      t_entry = st.getTime();
      tilt_at_entry = tilt;
    }
    if (rep.pose.z < -0.03) break;  // 30 mm deep: inserted
  }
  ASSERT_GT(t_entry, 0) << "never passed the mouth";
  RecordProperty("tilt_at_entry_deg", std::to_string(tilt_at_entry / kRadPerDeg));
  RecordProperty("t_entry_s", std::to_string(t_entry));
  EXPECT_LT(tilt_at_entry, g.critical_tilt());
  EXPECT_GT(tilt_at_entry, g.critical_tilt() - 2.5 * kRadPerDeg);
  const Vec3 p = peg.getBodyOriginLocation(integ.getState());
  EXPECT_LT(p[2], -0.03);
  EXPECT_LT(std::hypot(p[0], p[1]), g.clearance() + 1e-5);  // inside the bore
}

// The force element on a Free body whose frame is not the peg frame, with the
// hole frame rotated and moved in Ground: pose, contacts and the applied
// spatial force agree with the frame-free detection and force law.
TEST(ContactSimulation, ForceElementWorksOnAnyBodyAndFrames) {
  using namespace SimTK;
  const PegHoleGeometry g;
  const ContactParameters prm;
  MultibodySystem system;
  SimbodyMatterSubsystem matter(system);
  GeneralForceSubsystem forces(system);
  Body::Rigid body(MassProperties(1.0, Vec3(0.01, 0.02, 0.03), UnitInertia(0.1, 0.12, 0.14)));
  MobilizedBody::Free hand(matter.Ground(), Transform(), body, Transform());
  const Transform X_BP(Rotation(0.4, UnitVec3(1, 2, 3)), Vec3(0.05, -0.02, 0.11));
  const Transform X_GH(Rotation(-0.3, UnitVec3(0.2, 1, 0.5)), Vec3(0.3, 0.1, -0.2));
  PegHoleContact* contact = AddPegHoleContact(forces, hand, X_BP, X_GH, g, prm);
  system.realizeTopology();
  State state = system.getDefaultState();

  PegPose pose;
  pose.theta_x = 17.3 * kRadPerDeg;
  pose.theta_y = 2 * kRadPerDeg;
  pose.theta_z = 0.7;
  const ThreePointState s = AnalyticThreePointContact(g, pose.theta_x, pose.theta_y);
  pose.x = s.position.x();
  pose.y = s.position.y();
  pose.z = s.position.z() - 1e-6;
  const Eigen::Matrix3d R_HP = RotationFromPose(pose);
  Mat33 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = R_HP(i, j);
  const Transform X_HP(Rotation(m, true), Vec3(pose.x, pose.y, pose.z));
  hand.setQToFitTransform(state, X_GH * X_HP * ~X_BP);
  const Vec3 w_G(0.3, -0.2, 0.1), v_G(0.002, -0.001, 0.003);
  hand.setUToFitVelocity(state, SpatialVec(w_G, v_G));
  system.realize(state, Stage::Velocity);

  const ContactReport rep = contact->Evaluate(state);
  EXPECT_NEAR(rep.pose.x, pose.x, 1e-12);
  EXPECT_NEAR(rep.pose.y, pose.y, 1e-12);
  EXPECT_NEAR(rep.pose.z, pose.z, 1e-12);
  EXPECT_NEAR(rep.pose.theta_x, pose.theta_x, 1e-12);
  EXPECT_NEAR(rep.pose.theta_y, pose.theta_y, 1e-12);
  EXPECT_NEAR(rep.pose.theta_z, pose.theta_z, 1e-12);
  const Eigen::Vector3d p_H(pose.x, pose.y, pose.z);
  std::vector<ContactPoint> ref = FindPegHoleContacts(g, prm, R_HP, p_H);
  ASSERT_EQ(rep.num_contacts, 3);
  ASSERT_EQ(ref.size(), 3u);
  EXPECT_TRUE(rep.touching);
  // Rigid-body velocity of each contact point, in H, computed by hand.
  const Vec3 o_G = hand.getBodyOriginLocation(state);
  Eigen::Vector3d F = Eigen::Vector3d::Zero(), M = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < ref.size(); ++i) {
    const Vec3 pt_G = X_GH * Vec3(ref[i].point.x(), ref[i].point.y(), ref[i].point.z());
    const Vec3 vel_H = ~X_GH.R() * (v_G + cross(w_G, pt_G - o_G));
    ContactForce(prm, Eigen::Vector3d(vel_H[0], vel_H[1], vel_H[2]), &ref[i]);
    EXPECT_NEAR(rep.contacts[i].depth, ref[i].depth, 1e-15);
    EXPECT_LT((rep.contacts[i].force - ref[i].force).norm(), 1e-9 * ref[i].force.norm());
    F += ref[i].force;
    M += (ref[i].point - p_H).cross(ref[i].force);
  }
  EXPECT_LT((rep.force - F).norm(), 1e-9 * F.norm());
  EXPECT_LT((rep.moment - M).norm(), 1e-9 * M.norm() + 1e-12);
  EXPECT_GT(rep.max_penetration, 0);

  // calcForce applies the same force and moment (about the body origin, in G).
  Vector_<SpatialVec> body_forces(matter.getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
  Vector_<Vec3> particles;
  Vector mobility;
  contact->calcForce(state, body_forces, particles, mobility);
  const SpatialVec& sv = body_forces[hand.getMobilizedBodyIndex()];
  const Vec3 F_G = X_GH.R() * Vec3(F.x(), F.y(), F.z());
  const Vec3 p_G = X_GH * Vec3(p_H.x(), p_H.y(), p_H.z());
  const Vec3 M_G = X_GH.R() * Vec3(M.x(), M.y(), M.z()) + cross(p_G - o_G, F_G);
  EXPECT_LT((sv[1] - F_G).norm(), 1e-9 * F.norm());
  EXPECT_LT((sv[0] - M_G).norm(), 1e-9 * F.norm());

  // Lifted 1 mm along the hole's z: nothing.
  const Transform X_HP_up(X_HP.R(), X_HP.p() + Vec3(0, 0, 1e-3));
  hand.setQToFitTransform(state, X_GH * X_HP_up * ~X_BP);
  system.realize(state, Stage::Velocity);
  const ContactReport apart = contact->Evaluate(state);
  EXPECT_FALSE(apart.touching);
  EXPECT_EQ(apart.force.norm(), 0);
  EXPECT_EQ(contact->calcPotentialEnergy(state), 0);
}

}  // namespace
}  // namespace msk
