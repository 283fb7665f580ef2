// The flags every pipeline stage shares (docs/design.md §5):
//   --model F --experiment F --in F… --out F [--threads N] [--seed N]
//   [--force] [--print-config] [--progress|--quiet]
// A stage declares which of them it takes; the parsed values land in
// StandardOptions. Semantics (docs/cli.md):
//   --seed N        overrides the experiment's seed (recorded in the artefact)
//   --force         recompute even when --out is up to date (same inputs,
//                   config and seed), and ignore a checkpoint of an earlier run
//   --print-config  print the effective configuration as JSON and exit 0
//   --threads N     worker threads (default: all cores); results do not
//                   depend on it
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/core/progress.h"

namespace msk::stage {

struct StandardOptions {
  std::string model, experiment, out;
  std::vector<std::string> in;
  int threads = 0;  // 0 = hardware concurrency
  std::optional<std::uint64_t> seed;
  bool force = false;
  bool print_config = false;
  bool progress = false, quiet = false;

  ProgressMode progress_mode() const;
  int resolved_threads() const;
};

enum StandardFlag : unsigned {
  kModel = 1u << 0,
  kExperiment = 1u << 1,
  kIn = 1u << 2,
  kOut = 1u << 3,
  kThreads = 1u << 4,
  kSeed = 1u << 5,
  kAll = 0xffffu,
};

// Checks of --out and --model that call the library's (their InputError reaches Main: exit 2,
// "<tool>: error: <file>: <field>: ..."), so every stage refuses these before any work:
//   WritableOutput  the directory --out goes into exists and accepts files (RequireWritableOutput)
//   ValidModelFile  --model is a model file by schemas/model.schema.json: an unknown key is
//                   refused also by the stages that only compare its sha256 with the artefacts'
CLI::Validator WritableOutput();
CLI::Validator ValidModelFile();

// Adds the flags in `which`; --force, --print-config, --progress/--quiet are
// always added. Files given to --model/--experiment/--in must exist;
// --model is checked with ValidModelFile and --out with WritableOutput.
void AddStandardOptions(CLI::App& app, StandardOptions& options, unsigned which);

}  // namespace msk::stage
