#include "pipeline/kinematics/serial_chain.h"

#include "pipeline/core/error.h"
#include "pipeline/kinematics/euler_xyz.h"

namespace msk {

SerialChainKinematics::SerialChainKinematics(std::vector<RevoluteJoint> joints,
                                             const Eigen::Isometry3d& home)
    : joints_(std::move(joints)), home_(home) {
  for (size_t i = 0; i < joints_.size(); ++i) {
    RevoluteJoint& j = joints_[i];
    const std::string field = "joints[" + std::to_string(i) + "]";
    if (!(j.axis.norm() > 1e-12)) throw InputError("", field + ".axis", "expected a non-zero axis");
    if (!(j.lower < j.upper))
      throw InputError("", field, "expected lower < upper joint limit");
    j.axis.normalize();
  }
}

std::vector<std::string> SerialChainKinematics::coordinate_names() const {
  std::vector<std::string> names;
  for (const RevoluteJoint& j : joints_) names.push_back(j.name);
  return names;
}

Eigen::VectorXd SerialChainKinematics::lower_limits() const {
  Eigen::VectorXd v(num_coordinates());
  for (int i = 0; i < num_coordinates(); ++i) v[i] = joints_[i].lower;
  return v;
}

Eigen::VectorXd SerialChainKinematics::upper_limits() const {
  Eigen::VectorXd v(num_coordinates());
  for (int i = 0; i < num_coordinates(); ++i) v[i] = joints_[i].upper;
  return v;
}

Eigen::Isometry3d SerialChainKinematics::Transform(const Eigen::VectorXd& q) const {
  MSK_DEMAND(q.size() == num_coordinates(), "q has the wrong size");
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < num_coordinates(); ++i) {
    // exp(ξq): rotation about the axis through `point` = translate(p)·rotate·translate(−p).
    Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
    e.linear() = Eigen::AngleAxisd(q[i], joints_[i].axis).toRotationMatrix();
    e.translation() = joints_[i].point - e.linear() * joints_[i].point;
    t = t * e;
  }
  return t * home_;
}

void SerialChainKinematics::Evaluate(const Eigen::VectorXd& q, PoseVector* pose,
                                     PoseJacobianMatrix* jacobian) const {
  MSK_DEMAND(q.size() == num_coordinates(), "q has the wrong size");
  const int n = num_coordinates();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  Eigen::Matrix3Xd axes(3, n), points(3, n);
  for (int i = 0; i < n; ++i) {
    axes.col(i) = t.linear() * joints_[i].axis;  // current axis (moved by joints 0..i-1)
    points.col(i) = t * joints_[i].point;
    Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
    e.linear() = Eigen::AngleAxisd(q[i], joints_[i].axis).toRotationMatrix();
    e.translation() = joints_[i].point - e.linear() * joints_[i].point;
    t = t * e;
  }
  const Eigen::Isometry3d peg = t * home_;
  const Eigen::Vector3d theta = EulerXyzFromRotation(peg.linear());
  PoseVector p;
  p << peg.translation(), theta;
  if (pose) *pose = p;
  if (jacobian) {
    jacobian->resize(6, n);
    const Eigen::Matrix3d e_inv = EulerXyzRateMatrix(theta).inverse();
    for (int i = 0; i < n; ++i) {
      jacobian->block<3, 1>(0, i) = axes.col(i).cross(peg.translation() - points.col(i));
      jacobian->block<3, 1>(3, i) = e_inv * axes.col(i);
    }
  }
}

}  // namespace msk
