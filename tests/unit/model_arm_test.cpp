// Oracle tests of msk::Arm (pipeline/model/arm.h): moment arms by virtual work
// against −∂l/∂q by central differences, antagonist signs, energy conservation
// of the skeleton (muscles off, no contact), the coupled-wrist mobilizer's H
// and HDot against finite differences, and the q̈ affine map against Simbody's
// forward dynamics.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/core/units.h"
#include "pipeline/model/arm.h"
#include "pipeline/model/coupled_wrist.h"

namespace msk {
namespace {

const ModelSpec& Spec() {
  static const ModelSpec spec = LoadModelSpec(DefaultModelPath());
  return spec;
}
const Arm& DefaultArm() {
  static const Arm arm(Spec());
  return arm;
}
int MuscleIndex(const Arm& arm, const std::string& name) {
  const auto names = arm.muscle_names();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  ADD_FAILURE() << "no muscle " << name;
  return 0;
}

std::vector<Vector5d> TestPoses() {
  std::vector<Vector5d> poses;
  Vector5d q;
  q << -20 * kRadPerDeg, 80 * kRadPerDeg, 0, 0, 0;
  poses.push_back(q);
  q << -45 * kRadPerDeg, 100 * kRadPerDeg, 30 * kRadPerDeg, 10 * kRadPerDeg, -30 * kRadPerDeg;
  poses.push_back(q);
  q << 0, 60 * kRadPerDeg, -40 * kRadPerDeg, -5 * kRadPerDeg, 40 * kRadPerDeg;
  poses.push_back(q);
  q << -10 * kRadPerDeg, 120 * kRadPerDeg, 60 * kRadPerDeg, 20 * kRadPerDeg, 20 * kRadPerDeg;
  poses.push_back(q);
  return poses;
}

TEST(ArmMomentArms, VirtualWorkEqualsMinusPathLengthGradient) {
  const Arm& arm = DefaultArm();
  SimTK::State s = arm.DefaultState();
  for (const Vector5d& q : TestPoses()) {
    arm.SetQ(s, q);
    const Eigen::MatrixXd R = arm.MomentArms(s);
    const Eigen::MatrixXd Rfd = arm.MomentArmsByFiniteDifference(s, 1e-6);
    for (int i = 0; i < arm.num_muscles(); ++i)
      for (int k = 0; k < 5; ++k)
        EXPECT_NEAR(R(i, k), Rfd(i, k), 1e-6) << arm.muscle_names()[i] << " about " << kArmCoordinateNames[k]
                                                << " at q = " << q.transpose();
  }
}

TEST(ArmMomentArms, LengtheningSpeedIsMinusMomentArmsTimesQDot) {
  // l̇ = Σ_straight u·(v_b − v_a) with tangent points as material points
  // (envelope theorem) must equal −R·q̇, and the FD derivative of l along q̇.
  const Arm& arm = DefaultArm();
  SimTK::State s = arm.DefaultState();
  Vector5d qd;
  qd << 0.7, -1.1, 0.9, 0.4, -1.3;
  for (const Vector5d& q : TestPoses()) {
    arm.SetQ(s, q);
    arm.SetQDot(s, qd);
    const Eigen::VectorXd v = arm.MuscleTendonSpeeds(s);
    const Eigen::VectorXd expected = -arm.MomentArms(s) * qd;
    const double h = 1e-6;
    arm.SetQ(s, q + h * qd);
    const Eigen::VectorXd lp = arm.MuscleTendonLengths(s);
    arm.SetQ(s, q - h * qd);
    const Eigen::VectorXd lm = arm.MuscleTendonLengths(s);
    const Eigen::VectorXd fd = (lp - lm) / (2 * h);
    for (int i = 0; i < arm.num_muscles(); ++i) {
      EXPECT_NEAR(v[i], expected[i], 1e-9) << arm.muscle_names()[i];
      EXPECT_NEAR(v[i], fd[i], 1e-6) << arm.muscle_names()[i];
    }
  }
}

TEST(ArmMomentArms, AntagonistsHaveOppositeSigns) {
  const Arm& arm = DefaultArm();
  SimTK::State s = arm.DefaultState();
  for (const Vector5d& q : TestPoses()) {
    arm.SetQ(s, q);
    const Eigen::MatrixXd R = arm.MomentArms(s);
    const auto r = [&](const char* m, int k) { return R(MuscleIndex(arm, m), k); };
    EXPECT_LT(r("FCR", 4) * r("ECRL", 4), 0) << "wrist flexion at " << q.transpose();
    EXPECT_LT(r("BRA", 1) * r("TRIlong", 1), 0) << "elbow at " << q.transpose();
    EXPECT_LT(r("PT", 2) * r("SUP", 2), 0) << "pro/supination at " << q.transpose();
    // Flexors flex, extensors extend (source sign convention: + = flexion).
    EXPECT_GT(r("BRA", 1), 0);
    EXPECT_LT(r("TRIlat", 1), 0);
    EXPECT_GT(r("FCR", 4), 0);
    EXPECT_LT(r("ECRB", 4), 0);
  }
}

// At the insertion posture (the default state) each muscle acts on the joints it crosses and
// on no other, with at least 5 mm on its principal joint, and works near its optimal fiber
// length: l_m/l_opt in [0.5, 1.5], where Thelen's active force–length curve is above
// exp(−0.25/0.45) = 0.57 (Eq. 3). Which joints each muscle crosses is anatomy (docs/method.md
// §1: shoulder/elbow muscles, forearm muscles, wrist muscles that also cross the elbow).
TEST(ArmMomentArms, EachMuscleActsOnItsJointsNearOptimalLengthAtInsertionPosture) {
  const Arm& arm = DefaultArm();
  const SimTK::State s = arm.DefaultState();
  const Eigen::MatrixXd R = arm.MomentArms(s);
  const Eigen::VectorXd lm = arm.fiber_lengths(s);
  enum { kSh = 1, kEl = 2, kPro = 4, kDev = 8, kFlex = 16 };
  struct Muscle {
    const char* name;
    int crosses;
    int principal;  // coordinate index
  };
  const int kWrist = kEl | kPro | kDev | kFlex;
  const Muscle table[] = {
      {"SUBSC", kSh, 0},          {"TMIN", kSh, 0},        {"BIClong", kSh | kEl | kPro, 1}, {"BRA", kEl, 1},
      {"TRIlong", kSh | kEl, 1},  {"TRIlat", kEl, 1},      {"TRImed", kEl, 1},               {"SUP", kPro, 2},
      {"PT", kEl | kPro, 2},      {"PQ", kPro, 2},         {"ECRL", kWrist, 3},              {"ECRB", kWrist, 4},
      {"ECU", kWrist, 3},         {"FCR", kWrist, 4},      {"FCU", kWrist, 3},               {"PL", kWrist, 4},
  };
  ASSERT_EQ(arm.num_muscles(), 16);
  for (const Muscle& m : table) {
    const int i = MuscleIndex(arm, m.name);
    for (int k = 0; k < 5; ++k) {
      if (m.crosses & (1 << k)) continue;
      EXPECT_LT(std::abs(R(i, k)), 1e-6) << m.name << " does not cross coordinate " << k;
    }
    EXPECT_GE(std::abs(R(i, m.principal)), 5e-3) << m.name << " on coordinate " << m.principal;
    const double ratio = lm[i] / arm.muscle_parameters()[i].optimal_fiber_length;
    EXPECT_GE(ratio, 0.5) << m.name;
    EXPECT_LE(ratio, 1.5) << m.name;
  }
}

// Evaluate is memoised per object and thread: alternating calls on two wrists
// with different parameters (or on a copy) must each get their own values.
TEST(CoupledWrist, MemoIsPerObject) {
  CoupledWristSpec other = Spec().wrist;
  other.radiocarpal_flexion_ratio *= 2;
  const CoupledWrist a(Spec().wrist), b(other), a_copy(a);
  const SimTK::Vec3 pa = a.Evaluate(0.1, 0.3).X_FM.p();
  const SimTK::Vec3 pb = b.Evaluate(0.1, 0.3).X_FM.p();
  EXPECT_NE(pa, pb);
  EXPECT_EQ(a.Evaluate(0.1, 0.3).X_FM.p(), pa);
  EXPECT_EQ(a_copy.Evaluate(0.1, 0.3).X_FM.p(), pa);
  EXPECT_EQ(b.Evaluate(0.1, 0.3).X_FM.p(), pb);
  const auto ha = a.EvaluateHDot(0.1, 0.3, 1.0, 2.0), hb = b.EvaluateHDot(0.1, 0.3, 1.0, 2.0);
  EXPECT_NE(ha.flex, hb.flex);
  EXPECT_EQ(a.EvaluateHDot(0.1, 0.3, 1.0, 2.0).flex, ha.flex);
}

TEST(CoupledWrist, HAndHDotMatchFiniteDifferences) {
  const CoupledWrist wrist(Spec().wrist);
  const double q[2] = {0.12, -0.4}, u[2] = {0.7, -1.3}, h = 1e-6;
  const auto k = wrist.Evaluate(q[0], q[1]);
  // H columns vs differentiating X_FM.
  for (int j = 0; j < 2; ++j) {
    const double dq0 = j == 0 ? h : 0, dq1 = j == 1 ? h : 0;
    const auto kp = wrist.Evaluate(q[0] + dq0, q[1] + dq1), km = wrist.Evaluate(q[0] - dq0, q[1] - dq1);
    const SimTK::Vec3 v_fd = (kp.X_FM.p() - km.X_FM.p()) / (2 * h);
    // ω from dR·Rᵀ (skew part).
    const SimTK::Mat33 dR = (kp.X_FM.R().asMat33() - km.X_FM.R().asMat33()) / (2 * h);
    const SimTK::Mat33 W = dR * ~k.X_FM.R().asMat33();
    const SimTK::Vec3 w_fd(W(2, 1), W(0, 2), W(1, 0));
    const SimTK::SpatialVec H = j == 0 ? k.H_dev : k.H_flex;
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(H[0][c], w_fd[c], 1e-8);
      EXPECT_NEAR(H[1][c], v_fd[c], 1e-8);
    }
  }
  // HDot·u vs d/dt of H(q(t))·u along q̇ = u.
  const auto hd = wrist.EvaluateHDot(q[0], q[1], u[0], u[1]);
  const auto kp = wrist.Evaluate(q[0] + h * u[0], q[1] + h * u[1]);
  const auto km = wrist.Evaluate(q[0] - h * u[0], q[1] - h * u[1]);
  const SimTK::SpatialVec Hu_p = kp.H_dev * u[0] + kp.H_flex * u[1], Hu_m = km.H_dev * u[0] + km.H_flex * u[1];
  const SimTK::SpatialVec fd = (Hu_p - Hu_m) / (2 * h);
  const SimTK::SpatialVec an = hd.dev * u[0] + hd.flex * u[1];
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(an[0][c], fd[0][c], 1e-7);
    EXPECT_NEAR(an[1][c], fd[1][c], 1e-7);
  }
}

TEST(ArmDynamics, EnergyConservedWithMusclesOffAndNoContact) {
  // Limit springs off too: the energy test with springs engaged is below.
  ArmOptions opt;
  opt.muscles = false;
  opt.joint_limits = false;
  opt.joint_damping = false;
  opt.contact = false;
  const Arm arm(Spec(), opt);
  SimTK::State s = arm.DefaultState();
  Vector5d qd;
  qd << 1.0, -2.0, 3.0, 1.5, -2.5;
  arm.SetQDot(s, qd);
  const double e0 = arm.MechanicalEnergy(s);
  SimTK::RungeKuttaMersonIntegrator integ(arm.system());
  integ.setAccuracy(1e-8);
  SimTK::TimeStepper ts(arm.system(), integ);
  ts.initialize(s);
  ts.stepTo(0.1);
  const SimTK::State& sf = integ.getState();
  const double e1 = arm.MechanicalEnergy(sf);
  // Kinetic energy is O(1 J); drift must be at integrator accuracy level.
  EXPECT_NEAR(e1, e0, 1e-6 * std::max(1.0, std::abs(e0))) << "E0 = " << e0 << " E1 = " << e1;
  EXPECT_GT((arm.q(sf) - arm.q(s)).norm(), 0.1);  // it really moved
}

TEST(ArmDynamics, EnergyConservedWithJointLimitSpringsEngaged) {
  ArmOptions opt;
  opt.muscles = false;
  opt.joint_damping = false;
  opt.contact = false;
  const Arm arm(Spec(), opt);
  SimTK::State s = arm.DefaultState();
  Vector5d q, qd;
  // Beyond the shoulder_rot (−10°) and deviation (20°) limits, moving further out.
  q << 10 * kRadPerDeg, 60 * kRadPerDeg, 0, 22 * kRadPerDeg, 0;
  qd << 2.0, 0.0, 0.5, 1.0, 0.0;
  arm.SetQ(s, q);
  arm.SetQDot(s, qd);
  const double e0 = arm.MechanicalEnergy(s);
  SimTK::RungeKuttaMersonIntegrator integ(arm.system());
  integ.setAccuracy(1e-8);
  SimTK::TimeStepper ts(arm.system(), integ);
  ts.initialize(s);
  ts.stepTo(0.2);
  EXPECT_NEAR(arm.MechanicalEnergy(integ.getState()), e0, 1e-6 * std::max(1.0, std::abs(e0)));
}

TEST(ArmDynamics, AccelerationMapMatchesForwardDynamics) {
  const Arm& arm = DefaultArm();
  SimTK::State s = arm.DefaultState();
  Vector5d q, qd, tau;
  q << -30 * kRadPerDeg, 90 * kRadPerDeg, 10 * kRadPerDeg, 5 * kRadPerDeg, -10 * kRadPerDeg;
  qd << 0.3, -0.5, 0.8, 0.2, -0.4;
  tau << 0.5, -1.0, 0.2, 0.1, -0.3;
  arm.SetQ(s, q);
  arm.SetQDot(s, qd);
  Eigen::VectorXd a = Eigen::VectorXd::Constant(arm.num_muscles(), 0.3);
  arm.SetActivations(s, a);
  arm.EquilibrateMuscles(s);
  arm.SetReserveTorques(s, tau);
  const AccelerationMap map = arm.ComputeAccelerationMap(s);
  Eigen::VectorXd x(arm.num_muscles() + 5);
  x << arm.TendonForces(s), tau;
  const Vector5d predicted = map.qddot0 + map.B * x;
  const Vector5d actual = arm.Accelerations(s);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(predicted[k], actual[k], 1e-8 * (1 + std::abs(actual[k])));
}

TEST(ArmKinematics, PegPoseJacobianMatchesFiniteDifferences) {
  const Arm& arm = DefaultArm();
  SimTK::State s = arm.DefaultState();
  Vector5d q;
  q << -30 * kRadPerDeg, 90 * kRadPerDeg, 10 * kRadPerDeg, 5 * kRadPerDeg, -10 * kRadPerDeg;
  arm.SetQ(s, q);
  const Eigen::Matrix<double, 6, 5> J = arm.PegPoseJacobian(s);
  const double h = 1e-6;
  for (int k = 0; k < 5; ++k) {
    Vector5d qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    arm.SetQ(s, qp);
    const Vector6d pp = PegPoseVector(arm.PegPoseInHole(s));
    arm.SetQ(s, qm);
    const Vector6d pm = PegPoseVector(arm.PegPoseInHole(s));
    const Vector6d fd = (pp - pm) / (2 * h);
    for (int r = 0; r < 6; ++r) EXPECT_NEAR(J(r, k), fd[r], 1e-7) << "row " << r << " col " << k;
  }
}

TEST(ArmKinematics, InsertionPostureHoldsPegUprightInTheHole) {
  const Arm& arm = DefaultArm();
  const SimTK::State s = arm.DefaultState();
  const PegPose p = arm.PegPoseInHole(s);
  EXPECT_NEAR(p.x, 0, 1e-9);
  EXPECT_NEAR(p.y, 0, 1e-9);
  EXPECT_NEAR(p.z, -0.030, 1e-9);
  EXPECT_NEAR(p.theta_x, 0, 1e-9);
  EXPECT_NEAR(p.theta_y, 0, 1e-9);
  EXPECT_NEAR(p.theta_z, 0, 1e-9);
}

}  // namespace
}  // namespace msk
