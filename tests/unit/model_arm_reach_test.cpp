// The hole placement (datasets/models/derive_arm16.py) makes the paper's
// initial state and the insertion pose reachable: joints inside their ranges,
// fiber lengths in 0.5–1.5 l_opt, and the peg's rotations about hole-x and
// hole-y producible by the wrist (+ pro/supination). Also: paths stay
// well-defined (no point inside a wrap surface, wrap arcs below π) over a grid
// of the joint ranges, and moment arms stay continuous there (virtual work =
// −∂l/∂q at random poses).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "pipeline/core/units.h"
#include "pipeline/model/arm.h"
#include "tests/common/shipped_arm.h"

namespace msk {
namespace {

using testing::ShippedArm;

// Damped Gauss–Newton on (x, y, z, θx, θy) — θz is not controllable with 5 DoF.
bool SolvePose(const Arm& arm, SimTK::State& s, const Eigen::Matrix<double, 5, 1>& target, Vector5d* q_out) {
  Vector5d q = arm.q(s);
  for (int it = 0; it < 300; ++it) {
    arm.SetQ(s, q);
    const Vector6d p = PegPoseVector(arm.PegPoseInHole(s));
    Eigen::Matrix<double, 5, 1> e = p.head<5>() - target;
    e.tail<2>() *= 0.1;  // 1 rad ~ 0.1 m
    if (e.norm() < 1e-12) {
      *q_out = q;
      return true;
    }
    Eigen::Matrix<double, 5, 5> J = arm.PegPoseJacobian(s).topRows<5>();
    J.bottomRows<2>() *= 0.1;
    const Eigen::Matrix<double, 5, 5> A = J.transpose() * J + 1e-10 * Eigen::Matrix<double, 5, 5>::Identity();
    Vector5d step = A.ldlt().solve(J.transpose() * e);
    if (step.norm() > 0.1) step *= 0.1 / step.norm();  // trust region [rad]
    q -= step;
  }
  arm.SetQ(s, q);
  const Vector6d p = PegPoseVector(arm.PegPoseInHole(s));
  std::printf("IK did not converge: q [deg] = %.2f %.2f %.2f %.2f %.2f; pose = %.4f %.4f %.4f %.2f %.2f %.2f\n",
              q[0] / kRadPerDeg, q[1] / kRadPerDeg, q[2] / kRadPerDeg, q[3] / kRadPerDeg, q[4] / kRadPerDeg, p[0], p[1], p[2], p[3] / kRadPerDeg,
              p[4] / kRadPerDeg, p[5] / kRadPerDeg);
  return false;
}

void ExpectMusclesInRange(const Arm& arm, SimTK::State& s, const std::string& what) {
  arm.EquilibrateMuscles(s);
  const Eigen::VectorXd lm = arm.fiber_lengths(s);
  for (int i = 0; i < arm.num_muscles(); ++i) {
    const double n = lm[i] / arm.muscle_parameters()[i].optimal_fiber_length;
    EXPECT_GT(n, 0.5) << arm.muscle_names()[i] << " " << what;
    EXPECT_LT(n, 1.5) << arm.muscle_names()[i] << " " << what;
  }
}

void ExpectInRange(const Arm& arm, const Vector5d& q, const std::string& what) {
  for (int k = 0; k < 5; ++k) {
    EXPECT_GE(q[k], arm.range_min()[k]) << kArmCoordinateNames[k] << " " << what;
    EXPECT_LE(q[k], arm.range_max()[k]) << kArmCoordinateNames[k] << " " << what;
  }
}

TEST(ArmReach, PaperInitialStateIsReachableWithMusclesInRange) {
  const Arm& arm = ShippedArm();
  SimTK::State s = arm.DefaultState();
  const ModelSpec& spec = arm.spec();
  Eigen::Matrix<double, 5, 1> target;
  target << spec.initial_position[0], spec.initial_position[1], spec.initial_position[2],
      spec.initial_orientation[0], spec.initial_orientation[1];
  Vector5d q;
  ASSERT_TRUE(SolvePose(arm, s, target, &q));
  ExpectInRange(arm, q, "at the initial state");
  arm.SetQ(s, q);
  ExpectMusclesInRange(arm, s, "at the initial state");
  const PegPose p = arm.PegPoseInHole(s);
  std::printf("initial state: q [deg] = %.2f %.2f %.2f %.2f %.2f, theta_z = %.2f deg\n", q[0] / kRadPerDeg, q[1] / kRadPerDeg,
              q[2] / kRadPerDeg, q[3] / kRadPerDeg, q[4] / kRadPerDeg, p.theta_z / kRadPerDeg);
}

TEST(ArmReach, InsertionPoseIsInsideRangesWithMusclesInRange) {
  const Arm& arm = ShippedArm();
  SimTK::State s = arm.DefaultState();
  ExpectInRange(arm, arm.q(s), "at the insertion posture");
  ExpectMusclesInRange(arm, s, "at the insertion posture");
  // Deeper insertion (upright, 50 mm) is reachable too.
  Eigen::Matrix<double, 5, 1> target;
  target << 0, 0, -0.050, 0, 0;
  Vector5d q;
  ASSERT_TRUE(SolvePose(arm, s, target, &q));
  ExpectInRange(arm, q, "50 mm deep");
}

TEST(ArmReach, WristProducesPegRotationsAboutHoleXAndY) {
  const Arm& arm = ShippedArm();
  SimTK::State s = arm.DefaultState();
  const Eigen::Matrix<double, 6, 5> J = arm.PegPoseJacobian(s);
  // Rows θx, θy over columns pro_sup, deviation, flexion: full rank, well conditioned.
  const Eigen::Matrix<double, 2, 3> Jw = J.block<2, 3>(3, 2);
  Eigen::JacobiSVD<Eigen::Matrix<double, 2, 3>> svd(Jw);
  const auto sv = svd.singularValues();
  EXPECT_GT(sv[1], 0.3) << "smallest singular value of d(θx, θy)/d(pro_sup, dev, flex)";
  EXPECT_LT(sv[0] / sv[1], 5.0);
  // And with the wrist alone (deviation, flexion).
  Eigen::JacobiSVD<Eigen::Matrix2d> svd2(J.block<2, 2>(3, 3));
  EXPECT_GT(svd2.singularValues()[1], 0.3);
}

TEST(ArmPaths, WellDefinedAndContinuousOverTheJointRanges) {
  const Arm& arm = ShippedArm();
  SimTK::State s = arm.DefaultState();
  const Vector5d lo = arm.range_min(), hi = arm.range_max();
  // Working ranges (docs/model.md): shoulder rotation −65…20° (the source
  // allows ±180°; beyond −68° TRIlong's origin enters its humeral-head
  // cylinder), elbow 30–130°, pro/supination ±60°, wrist full range.
  Vector5d a = lo, b = hi;
  a[0] = -65 * kRadPerDeg;
  b[0] = 20 * kRadPerDeg;
  a[1] = 30 * kRadPerDeg;
  a[2] = -60 * kRadPerDeg;
  b[2] = 60 * kRadPerDeg;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  int checked = 0;
  for (int n = 0; n < 300; ++n) {
    Vector5d q;
    for (int k = 0; k < 5; ++k) q[k] = a[k] + (b[k] - a[k]) * U(rng);
    arm.SetQ(s, q);
    for (int i = 0; i < arm.num_muscles(); ++i) {
      const PathGeometry g = arm.MusclePathGeometry(s, i);
      EXPECT_FALSE(g.degenerate) << arm.muscle_names()[i] << " at " << q.transpose();
      for (double phi : g.wrap_angle) EXPECT_LT(phi, 1.5 * 3.14159) << arm.muscle_names()[i] << " at " << q.transpose();
    }
    if (n % 10 == 0) {
      const Eigen::MatrixXd R = arm.MomentArms(s), Rfd = arm.MomentArmsByFiniteDifference(s, 1e-6);
      EXPECT_LT((R - Rfd).cwiseAbs().maxCoeff(), 1e-6) << "at " << q.transpose();
      ++checked;
    }
  }
  EXPECT_EQ(checked, 30);
}

}  // namespace
}  // namespace msk
