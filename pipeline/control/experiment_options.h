// The options of msk-movements and msk-cmc from the experiment configuration
// (pipeline/core/experiment.h, schemas/experiment.schema.json), in one place so that the
// stages stay thin and the tests use exactly what the stages use. Every number not in the
// experiment keeps its documented default (movement_plan.h, inverse_kinematics.h, cmc.h).
#pragma once

#include "pipeline/control/cmc.h"
#include "pipeline/control/movement_plan.h"
#include "pipeline/core/experiment.h"
#include "pipeline/kinematics/inverse_kinematics.h"

namespace msk {

// /controller/rate_hz → sample interval; /initial_state → initial pose (θz unused);
// /movements/approach and /movements/theta_x|theta_y → speed, stop height, amplitudes and
// durations. `peg_radius` [m] comes from the model.
MovementPlanOptions MovementPlanOptionsFrom(const Experiment& experiment, double peg_radius);

// /movements/inverse_kinematics: weights, iterations and the reachability tolerances (the
// orientation tolerance also bounds the held joints).
IkOptions IkOptionsFrom(const Experiment& experiment);

// /cmc: window, gains, excitation bounds, reserve optimal torque.
CmcOptions CmcOptionsFrom(const Experiment& experiment);

}  // namespace msk
