// msk-synergies, the two ways in:
//  - pipeline: activations.h5 (+ movements.h5 for the sign of each basic
//    movement's acceleration) → synergies.h5 (docs/method.md §4, Eq. 19-29);
//  - external: any 2-D non-negative dataset FILE.h5:/path → nmf.h5 with W, H,
//    VAF and optionally a VAF-versus-rank sweep.
// This file maps artefacts to library calls (pipeline/synergy) and back; the
// algorithms live in the library.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/core/progress.h"
#include "pipeline/synergy/nnmf.h"

namespace msk::stage {

struct PipelineSynergyRequest {
  std::string experiment;            // experiment file
  std::string model;                 // optional: activations.h5 must come from it
  std::vector<std::string> inputs;   // activations.h5 and movements.h5 (any order)
  std::string out;
  std::optional<std::uint64_t> seed;
  int threads = 1;
  bool force = false;
};

// The effective NNMF options of the pipeline synergies (for --print-config).
nlohmann::json PipelineSynergyConfig(const PipelineSynergyRequest& request);

// Returns a one-line account ("wrote …", "up to date …").
std::string RunPipelineSynergies(const PipelineSynergyRequest& request, Progress& progress);

struct MatrixSynergyRequest {
  std::string source;                // FILE.h5:/path/to/dataset
  std::optional<int> rank;
  std::optional<double> sparseness;
  std::optional<std::pair<int, int>> rank_sweep;  // first..last
  std::string out;
  NnmfOptions nnmf;                  // restarts, seed, threads, iterations, tolerance
};

// Parses "a..b" (1 <= a <= b); InputError naming --rank-sweep.
std::pair<int, int> ParseRankSweep(const std::string& text);

std::string RunMatrixSynergies(const MatrixSynergyRequest& request, Progress& progress);

}  // namespace msk::stage
