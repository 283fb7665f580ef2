// Which force elements an msk::Arm carries (arm.h), and their record in an artefact's
// provenance. Every combination of the flags is a valid model (each switches one force
// element on or off), so ArmOptions has no validate().
#pragma once

#include <nlohmann/json.hpp>

namespace msk {

struct ArmOptions {
  bool gravity = true;        // Force::Gravity from the model file
  bool muscles = true;        // tendon forces applied along the paths
  bool joint_limits = true;   // CoordinateLimitForce springs
  bool joint_damping = true;  // CoordinateLimitForce damping (whole range, docs/model.md)
  bool contact = true;        // peg–hole contact force (PegHoleContact)
};

// {"gravity": b, "muscles": b, "joint_limits": b, "joint_damping": b, "contact": b}: what the
// stages write into `config` so the provenance says which model was actually simulated.
nlohmann::json ArmOptionsJson(const ArmOptions& o);

}  // namespace msk
