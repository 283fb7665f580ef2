// msk-cmc: computed muscle control of every movement of movements.h5 on the model →
// activations.h5 (docs/design.md §1, §3; docs/method.md §3). Movements run in parallel (runners/
// parallel_units.h, one ArmPlant per task, deterministic whatever --threads), each is a
// checkpoint unit, and a killed run resumes from the checkpoint. This file maps files to
// library calls (pipeline/control/cmc.h) and back.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/core/progress.h"

namespace msk::stage {

struct CmcRequest {
  std::string model, experiment, movements, out;
  std::optional<std::uint64_t> seed;
  int threads = 1;
  bool force = false;
};

// The effective options (experiment section + CMC and plant options).
nlohmann::json CmcConfig(const CmcRequest& request);

// Writes `out`; returns one line per movement with its tracking figures (or "up to date").
std::string RunCmcStage(const CmcRequest& request, Progress& progress);

}  // namespace msk::stage
