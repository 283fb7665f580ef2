// An analytic serial chain of revolute joints as a PoseKinematics (product of exponentials):
//   T_HP(q) = exp(ξ₁q₁)·…·exp(ξₙqₙ)·T_HP(0),
// ξᵢ = revolute twist about unit axis ωᵢ through point pᵢ, both given in the hole frame at
// q = 0. Pose and Jacobian in closed form (tool-point velocity Σ ω'ᵢ × (p_P − p'ᵢ)·q̇ᵢ,
// ω = Σ ω'ᵢ·q̇ᵢ, Euler rates θ̇ = E(θ)⁻¹·ω, euler_xyz.h), so it is an exact oracle for the
// inverse kinematics and the movement planner, and a reference to check other kinematics
// against. Units: m, rad.
#pragma once

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "pipeline/kinematics/pose_kinematics.h"

namespace msk {

struct RevoluteJoint {
  std::string name;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   // unit axis at q = 0, hole frame
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // a point on the axis at q = 0 [m]
  double lower = -3.0;                                // joint range [rad]
  double upper = 3.0;
};

class SerialChainKinematics : public PoseKinematics {
 public:
  // `home` = peg frame in the hole frame at q = 0. Axes are normalised; a zero axis or an
  // empty range → InputError.
  SerialChainKinematics(std::vector<RevoluteJoint> joints, const Eigen::Isometry3d& home);

  int num_coordinates() const override { return static_cast<int>(joints_.size()); }
  std::vector<std::string> coordinate_names() const override;
  Eigen::VectorXd lower_limits() const override;
  Eigen::VectorXd upper_limits() const override;
  void Evaluate(const Eigen::VectorXd& q, PoseVector* pose,
                PoseJacobianMatrix* jacobian) const override;

  // Peg frame in the hole frame at q.
  Eigen::Isometry3d Transform(const Eigen::VectorXd& q) const;

 private:
  std::vector<RevoluteJoint> joints_;
  Eigen::Isometry3d home_;
};

}  // namespace msk
