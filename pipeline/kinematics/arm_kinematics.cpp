#include "pipeline/model/simbody_guard.h"

#include "pipeline/kinematics/arm_kinematics.h"

#include "pipeline/core/error.h"
#include "pipeline/model/arm.h"

namespace msk {

ArmPoseKinematics::ArmPoseKinematics(const Arm& arm)
    : arm_(arm), state_(std::make_unique<SimTK::State>(arm.DefaultState())) {}

ArmPoseKinematics::~ArmPoseKinematics() = default;

int ArmPoseKinematics::num_coordinates() const { return Arm::num_dofs(); }

std::vector<std::string> ArmPoseKinematics::coordinate_names() const { return arm_.coordinate_names(); }

Eigen::VectorXd ArmPoseKinematics::lower_limits() const { return arm_.range_min(); }

Eigen::VectorXd ArmPoseKinematics::upper_limits() const { return arm_.range_max(); }

void ArmPoseKinematics::Evaluate(const Eigen::VectorXd& q, PoseVector* pose,
                                 PoseJacobianMatrix* jacobian) const {
  MSK_DEMAND(q.size() == Arm::num_dofs(), "arm kinematics needs 5 joint angles");
  arm_.SetQ(*state_, q);
  if (pose) *pose = PegPoseVector(arm_.PegPoseInHole(*state_));
  if (jacobian) *jacobian = arm_.PegPoseJacobian(*state_);
}

}  // namespace msk
