// msk-trials: the ILC assembly trials of one condition (docs/trials.md; docs/design.md §3–4) →
// out/trials/<condition>.h5. Reads the model, the experiment, synergies.h5 (W_C) and
// activations.h5 (the approach excitations of stage 1), checks that they belong together
// (same model, the synergies made from these activations, the same experiment sections),
// measures the synergy → orientation sensitivity at the start of stage 2, then runs the ILC
// trials one after the other (trial k learns from trial k−1), each a checkpoint unit, so a
// killed run resumes where it stopped and ends with the same file. This file maps files to
// library calls (pipeline/sim/assembly_trial.h) and back.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/core/progress.h"

namespace msk::stage {

struct TrialsRequest {
  std::string model, experiment, condition, out;
  std::vector<std::string> inputs;  // synergies.h5 and activations.h5, any order
  std::optional<std::uint64_t> seed;
  int threads = 1;
  bool force = false;
};

// The effective configuration (experiment sections + controller options of the condition).
nlohmann::json TrialsConfig(const TrialsRequest& request);

// Writes `out`; returns a one-line account (or "up to date").
std::string RunTrialsStage(const TrialsRequest& request, Progress& progress);

}  // namespace msk::stage
