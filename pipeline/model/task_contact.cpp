#include "pipeline/model/task_contact.h"

#include <cmath>

#include "pipeline/core/error.h"

namespace msk {

ModelSpec WithExperimentTask(ModelSpec spec, const Experiment& e) {
  const double model_clearance = spec.hole.radius - spec.peg.radius;
  if (!(std::abs(model_clearance - e.clearance) <= 1e-9))
    throw InputError(e.file, "/task/clearance_mm",
                     "is " + FormatNumber(e.clearance * 1e3) + " mm, but the model " + spec.file +
                         " has hole radius − peg radius = " + FormatNumber(model_clearance * 1e3) +
                         " mm (the geometry lives in the model file; another clearance needs another model)");
  spec.contact.static_friction = e.mu_static;
  spec.contact.dynamic_friction = e.mu_dynamic;
  spec.contact.viscous_friction = e.mu_viscous;
  return spec;
}

}  // namespace msk
