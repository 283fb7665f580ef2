// msk-sweep: the trials' controller over a grid of start states and feedback kinds, and over
// random sets of dysfunctional muscles (docs/sweep.md; docs/design.md §1, §3) → out/sweep.h5.
// Reads the model, the experiment (its /sweep section), synergies.h5 (W_C) and, for the
// learned controller, trials/<feedback>.h5 of each feedback kind it needs (h_ff of the final
// trial). Every point is a checkpoint unit, computed in parallel (--threads; the result does
// not depend on it), so a killed run resumes where it stopped. --shard i/N computes the
// points p with p mod N = i; `msk-sweep merge` joins the shard files into the file an
// unsharded run writes (same datasets). This file maps files to library calls
// (pipeline/sim/sweep_grid.h, sweep_point.h) and back.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/core/progress.h"

namespace msk::stage {

struct SweepRequest {
  std::string model, experiment, out;
  std::vector<std::string> inputs;  // synergies.h5 and trials/<feedback>.h5, any order
  std::optional<std::uint64_t> seed;
  int threads = 1;
  bool force = false;
  std::string shard = "0/1";
};

// The effective configuration (recorded in the artefact; --print-config).
nlohmann::json SweepConfigJson(const SweepRequest& request);

// Writes `out`; returns a one-line account (or "up to date").
std::string RunSweepStage(const SweepRequest& request, ProgressMode mode);

struct MergeRequest {
  std::vector<std::string> shards;
  std::string out;
};

// Joins shard files (every shard of one sweep exactly once) into `out`.
std::string RunSweepMerge(const MergeRequest& request, ProgressMode mode);

}  // namespace msk::stage
