#include "pipeline/kinematics/inverse_kinematics.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>

#include <cmath>

#include "pipeline/core/error.h"
#include "pipeline/core/units.h"
#include "pipeline/kinematics/reference_chain.h"

namespace msk {
namespace {

// Smooth joint trajectory around q0; the targets are its exact FK.
Eigen::MatrixXd SmoothJointPath(const Eigen::VectorXd& q0, int n, double h) {
  Eigen::MatrixXd q(n, 5);
  for (int k = 0; k < n; ++k) {
    const double t = k * h;
    for (int i = 0; i < 5; ++i)
      q(k, i) = q0[i] + 0.15 * std::sin(1.3 * t + 0.7 * i) * (i % 2 ? 1.0 : 0.6);
  }
  return q;
}

IkTargets TargetsFromFk(const PoseKinematics& kin, const Eigen::MatrixXd& q, double h) {
  IkTargets t;
  t.dt = h;
  t.pose.resize(q.rows(), 6);
  for (Eigen::Index k = 0; k < q.rows(); ++k) t.pose.row(k) = kin.Pose(q.row(k).transpose()).transpose();
  t.pose_weight << 1, 1, 1, 1, 1, 0;  // θz free: 5 targets for 5 DoF, as the approach
  return t;
}

TEST(InverseKinematics, ReferenceChainIsWellConditionedForTheApproachTargets) {
  const SerialChainKinematics chain = ReferenceArmChain();
  const PoseJacobianMatrix j = chain.PoseJacobian(Eigen::VectorXd::Zero(5));
  Eigen::MatrixXd rows = j.topRows(5);
  rows.topRows(3) /= 0.1;  // metres over a 10 cm lever vs radians
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(rows).singularValues();
  EXPECT_GT(sv[4] / sv[0], 0.05) << sv.transpose();
}

TEST(InverseKinematics, TrajectoryRoundTripToMicrometreAndMicroradian) {
  const SerialChainKinematics chain = ReferenceArmChain();
  const double h = 0.005;
  const int n = 401;  // 2 s
  const Eigen::MatrixXd q_true = SmoothJointPath(Eigen::VectorXd::Zero(5), n, h);
  const IkTargets targets = TargetsFromFk(chain, q_true, h);
  const IkResult r = SolveTrajectoryIk(chain, targets, Eigen::VectorXd::Constant(5, 0.05));
  EXPECT_TRUE(r.summary.outcome.converged()) << r.summary.outcome.message;
  double worst_pos = 0, worst_ang = 0;
  for (int k = 0; k < n; ++k) {
    const PoseVector p = chain.Pose(r.q.row(k).transpose());
    worst_pos = std::max(worst_pos, (p.head<3>() - targets.pose.row(k).head<3>().transpose()).norm());
    worst_ang = std::max(worst_ang, (p.segment<2>(3) - targets.pose.row(k).segment<2>(3).transpose())
                                        .cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_pos, 1e-6);
  EXPECT_LT(worst_ang, 1e-6);
  EXPECT_LT(r.summary.worst_position_residual, 1e-6);
  EXPECT_NEAR(r.summary.worst_position_residual, worst_pos, 1e-12);
  // 5 targets pin 5 DoF: the IK recovers the joint path itself, and the weak smoothness
  // residual does not bias it.
  EXPECT_LT((r.q - q_true).cwiseAbs().maxCoeff(), 1e-8);
  // Derivatives are the finite differences of the solved samples (O(h²) of the truth).
  for (int k = 2; k < n - 2; ++k)
    for (int i = 0; i < 5; ++i) {
      const double w = 1.3, amp = 0.15 * (i % 2 ? 1.0 : 0.6), t = k * h;
      EXPECT_NEAR(r.qdot(k, i), amp * w * std::cos(w * t + 0.7 * i), 2e-5);
      EXPECT_NEAR(r.qddot(k, i), -amp * w * w * std::sin(w * t + 0.7 * i), 2e-4);
    }
}

TEST(InverseKinematics, HeldJointsStayAndOrientationIsTracked) {
  // The basic movements: orientation (θx, θy, θz) tracked, shoulder and elbow held, position free.
  const SerialChainKinematics chain = ReferenceArmChain();
  const double h = 0.01;
  const int n = 101;
  const PoseVector p0 = chain.Pose(Eigen::VectorXd::Zero(5));
  IkTargets t;
  t.dt = h;
  t.pose.resize(n, 6);
  for (int k = 0; k < n; ++k) {
    t.pose.row(k) = p0.transpose();
    t.pose(k, kPoseThetaX) += 10 * kRadPerDeg * std::sin(M_PI * k / (n - 1));
  }
  t.pose_weight << 0, 0, 0, 1, 1, 1;
  t.joint_target = Eigen::MatrixXd::Zero(n, 5);
  t.joint_weight = (Eigen::VectorXd(5) << 1, 1, 0, 0, 0).finished();
  const IkResult r = SolveTrajectoryIk(chain, t, Eigen::VectorXd::Zero(5));
  EXPECT_LT(r.summary.worst_orientation_residual, 1e-6);
  EXPECT_LT(r.summary.worst_joint_residual, 1e-6);
  EXPECT_LT(r.q.col(0).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(r.q.col(1).cwiseAbs().maxCoeff(), 1e-6);
  for (int k = 0; k < n; ++k)
    EXPECT_NEAR(r.pose(k, kPoseThetaX), t.pose(k, kPoseThetaX), 1e-6);
}

TEST(InverseKinematics, UnreachablePoseNamesTheSample) {
  const SerialChainKinematics chain = ReferenceArmChain();
  const double h = 0.01;
  const int n = 20;
  const Eigen::MatrixXd q = SmoothJointPath(Eigen::VectorXd::Zero(5), n, h);
  IkTargets t = TargetsFromFk(chain, q, h);
  t.pose(7, kPoseZ) += 2.0;  // 2 m above the arm's reach
  try {
    SolveTrajectoryIk(chain, t, Eigen::VectorXd::Zero(5));
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("sample 7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not reached"), std::string::npos) << e.what();
  }
}

TEST(InverseKinematics, JointLimitsAreRespected) {
  // A pose that needs the flexion joint at 0.9 rad is unreachable when the range stops at 0.5.
  std::vector<RevoluteJoint> j(2);
  j[0] = {"a", Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero(), -1.0, 1.0};
  j[1] = {"b", Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0.1, 0, 0), -0.5, 0.5};
  Eigen::Isometry3d home = Eigen::Isometry3d::Identity();
  home.translation() = Eigen::Vector3d(0.2, 0, 0);
  const SerialChainKinematics planar(j, home);
  PoseVector w;
  w << 1, 1, 0, 0, 0, 0;
  const PoseVector inside = planar.Pose((Eigen::VectorXd(2) << 0.3, 0.4).finished());
  const Eigen::VectorXd q = SolvePoseIk(planar, inside, w, (Eigen::VectorXd(2) << 0.2, 0.2).finished());
  EXPECT_NEAR(q[0], 0.3, 1e-7);
  EXPECT_NEAR(q[1], 0.4, 1e-7);
  const PoseVector outside = planar.Pose((Eigen::VectorXd(2) << 0.0, 0.9).finished());
  // The mirror solution (b = −0.9) is outside the range too, so nothing fits.
  EXPECT_THROW(SolvePoseIk(planar, outside, w, Eigen::VectorXd::Zero(2)), NumericalError);
}

TEST(InverseKinematics, NanTargetIsInputError) {
  const SerialChainKinematics chain = ReferenceArmChain();
  IkTargets t = TargetsFromFk(chain, SmoothJointPath(Eigen::VectorXd::Zero(5), 10, 0.01), 0.01);
  const double kept = t.pose(3, kPoseThetaY);
  t.pose(3, kPoseThetaY) = std::nan("");
  try {
    SolveTrajectoryIk(chain, t, Eigen::VectorXd::Zero(5));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "pose_target[3][theta_y]");
  }
  // A NaN in a free component is ignored: it is not a target.
  t.pose(3, kPoseThetaY) = kept;
  t.pose(3, kPoseThetaZ) = std::nan("");
  EXPECT_NO_THROW(SolveTrajectoryIk(chain, t, Eigen::VectorXd::Zero(5)));
}

TEST(InverseKinematics, OptionsValidateNamesField) {
  IkOptions o;
  o.position_weight = -1;
  try {
    o.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "position_weight");
  }
}

}  // namespace
}  // namespace msk
