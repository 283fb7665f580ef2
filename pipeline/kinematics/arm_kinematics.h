// msk::Arm (pipeline/model/arm.h) as PoseKinematics: q ↦ peg pose in the hole frame
// [x, y, z, θx, θy, θz] (Arm::PegPoseInHole, body-fixed XYZ angles as pose_kinematics.h) and
// its analytic Jacobian (Arm::PegPoseJacobian: Simbody frame Jacobian, Euler rates).
// Joint ranges from the model file. Holds one Simbody State of its own (realised to Position
// on each call), so an instance is not thread-safe: use one per thread. Simbody stays out of
// this header.
#pragma once

#include <memory>

#include "pipeline/kinematics/pose_kinematics.h"

namespace SimTK {
class State;
}

namespace msk {

class Arm;

class ArmPoseKinematics : public PoseKinematics {
 public:
  explicit ArmPoseKinematics(const Arm& arm);  // `arm` must outlive this object
  ~ArmPoseKinematics() override;

  int num_coordinates() const override;
  std::vector<std::string> coordinate_names() const override;
  Eigen::VectorXd lower_limits() const override;
  Eigen::VectorXd upper_limits() const override;
  void Evaluate(const Eigen::VectorXd& q, PoseVector* pose,
                PoseJacobianMatrix* jacobian) const override;

 private:
  const Arm& arm_;
  std::unique_ptr<SimTK::State> state_;  // mutable scratch state
};

}  // namespace msk
