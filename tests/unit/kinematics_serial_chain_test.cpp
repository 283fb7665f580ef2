#include "pipeline/kinematics/serial_chain.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/core/error.h"
#include "pipeline/kinematics/euler_xyz.h"

namespace msk {
namespace {

SerialChainKinematics ArmLikeChain() {  // generic axes, not ReferenceArmChain()
  std::vector<RevoluteJoint> j(5);
  j[0] = {"shoulder_rot", Eigen::Vector3d(0.1, 0.2, 1.0), Eigen::Vector3d(0.05, -0.30, 0.35), -1.5, 1.5};
  j[1] = {"elbow_flexion", Eigen::Vector3d(1, 0.1, 0), Eigen::Vector3d(0.05, -0.30, 0.08), 0.0, 2.5};
  j[2] = {"pro_sup", Eigen::Vector3d(0, 1, -0.2), Eigen::Vector3d(0.05, -0.10, 0.10), -1.5, 1.5};
  j[3] = {"deviation", Eigen::Vector3d(0, 0.1, 1), Eigen::Vector3d(0.04, 0.0, 0.12), -0.6, 0.6};
  j[4] = {"flexion", Eigen::Vector3d(1, 0, 0.1), Eigen::Vector3d(0.04, 0.0, 0.12), -1.2, 1.2};
  Eigen::Isometry3d home = Eigen::Isometry3d::Identity();
  home.linear() = RotationFromEulerXyz(Eigen::Vector3d(0.2, 0.05, 0.1));
  home.translation() = Eigen::Vector3d(0.0, 0.05, 0.0);
  return SerialChainKinematics(j, home);
}

TEST(EulerXyz, RoundTripAndRateMatrix) {
  const Eigen::Vector3d theta(0.3, -0.4, 1.1);
  const Eigen::Matrix3d r = RotationFromEulerXyz(theta);
  EXPECT_LT((EulerXyzFromRotation(r) - theta).norm(), 1e-14);
  // Closed form entries of R (header comment).
  EXPECT_NEAR(r(0, 2), std::sin(theta[1]), 1e-15);
  EXPECT_NEAR(r(1, 2), -std::sin(theta[0]) * std::cos(theta[1]), 1e-15);
  // ω from finite differences of R: [ω]x = Ṙ Rᵀ.
  const Eigen::Vector3d rate(0.7, -0.2, 0.5);
  const double h = 1e-6;
  const Eigen::Matrix3d rdot =
      (RotationFromEulerXyz(theta + h * rate) - RotationFromEulerXyz(theta - h * rate)) / (2 * h);
  const Eigen::Matrix3d w = rdot * r.transpose();
  const Eigen::Vector3d omega(w(2, 1), w(0, 2), w(1, 0));
  EXPECT_LT((omega - EulerXyzRateMatrix(theta) * rate).norm(), 1e-9);
}

TEST(SerialChain, JacobianMatchesCentralDifferences) {
  const SerialChainKinematics chain = ArmLikeChain();
  for (const Eigen::VectorXd& q :
       {Eigen::VectorXd((Eigen::VectorXd(5) << 0.1, 1.2, -0.3, 0.2, 0.4).finished()),
        Eigen::VectorXd((Eigen::VectorXd(5) << -0.5, 0.6, 0.8, -0.3, -0.7).finished())}) {
    const PoseJacobianMatrix j = chain.PoseJacobian(q);
    const double h = 1e-6;
    for (int i = 0; i < 5; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const PoseVector fd = (chain.Pose(qp) - chain.Pose(qm)) / (2 * h);
      EXPECT_LT((fd - j.col(i)).norm(), 1e-8) << "column " << i;
    }
  }
}

TEST(SerialChain, HomePoseAndSingleJointRotation) {
  const SerialChainKinematics chain = ArmLikeChain();
  const PoseVector p0 = chain.Pose(Eigen::VectorXd::Zero(5));
  EXPECT_NEAR(p0[kPoseY], 0.05, 1e-15);
  EXPECT_NEAR(p0[kPoseThetaX], 0.2, 1e-14);
  // Rotating only the last joint moves the tool on a circle about that joint's axis.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(5);
  q[4] = 0.5;
  const Eigen::Isometry3d t = chain.Transform(q);
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 0, 0.1).normalized();
  const Eigen::Vector3d c(0.04, 0.0, 0.12);
  const Eigen::Vector3d expected = c + Eigen::AngleAxisd(0.5, axis) * (Eigen::Vector3d(0, 0.05, 0) - c);
  EXPECT_LT((t.translation() - expected).norm(), 1e-15);
}

TEST(SerialChain, BadJointIsInputError) {
  std::vector<RevoluteJoint> j(1);
  j[0].axis = Eigen::Vector3d::Zero();
  EXPECT_THROW(SerialChainKinematics(j, Eigen::Isometry3d::Identity()), InputError);
  j[0].axis = Eigen::Vector3d::UnitX();
  j[0].lower = 1;
  j[0].upper = 0;
  EXPECT_THROW(SerialChainKinematics(j, Eigen::Isometry3d::Identity()), InputError);
}

}  // namespace
}  // namespace msk
