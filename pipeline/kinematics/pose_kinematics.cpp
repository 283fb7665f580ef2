#include "pipeline/kinematics/pose_kinematics.h"

namespace msk {

const std::array<std::string, 6>& PoseComponentNames() {
  static const std::array<std::string, 6> names = {"x", "y", "z", "theta_x", "theta_y", "theta_z"};
  return names;
}

}  // namespace msk
