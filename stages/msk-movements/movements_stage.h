// msk-movements: the experiment's approach and basic movements as peg-pose targets and, by
// whole-trajectory IK on the model, joint trajectories → movements.h5 (docs/design.md §1, §3).
// This file maps files to library calls (pipeline/control/movement_plan.h) and back.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "pipeline/core/progress.h"

namespace msk::stage {

struct MovementsRequest {
  std::string model, experiment, out;
  std::optional<std::uint64_t> seed;
  bool force = false;
};

// The effective options (experiment sections + planner and IK options), for --print-config
// and the artefact's provenance.
nlohmann::json MovementsConfig(const MovementsRequest& request);

// Writes `out`; returns a one-line account ("wrote …" or "… is up to date").
std::string RunMovements(const MovementsRequest& request, Progress& progress);

}  // namespace msk::stage
