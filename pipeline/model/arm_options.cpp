#include "pipeline/model/arm_options.h"

namespace msk {

nlohmann::json ArmOptionsJson(const ArmOptions& o) {
  return {{"gravity", o.gravity},
          {"muscles", o.muscles},
          {"joint_limits", o.joint_limits},
          {"joint_damping", o.joint_damping},
          {"contact", o.contact}};
}

}  // namespace msk
