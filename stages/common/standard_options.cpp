#include "stages/common/standard_options.h"

#include <thread>

#include "pipeline/core/json_config.h"
#include "pipeline/core/require.h"

namespace msk::stage {

ProgressMode StandardOptions::progress_mode() const {
  if (quiet) return ProgressMode::kQuiet;
  if (progress) return ProgressMode::kBar;
  return ProgressMode::kAuto;
}

int StandardOptions::resolved_threads() const {
  if (threads > 0) return threads;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw ? static_cast<int>(hw) : 1;
}

CLI::Validator WritableOutput() {
  return CLI::Validator(
      [](std::string& path) {
        RequireWritableOutput(path);
        return std::string();
      },
      "PATH", "WritableOutput");
}

CLI::Validator ValidModelFile() {
  return CLI::Validator(
      [](std::string& path) {
        LoadValidatedJson(path, "model");
        return std::string();
      },
      "FILE", "ValidModelFile");
}

void AddStandardOptions(CLI::App& app, StandardOptions& o, unsigned which) {
  if (which & kModel)
    app.add_option("--model", o.model, "model file (datasets/models/arm16.json)")
        ->required()
        ->check(CLI::ExistingFile)
        ->check(ValidModelFile());
  if (which & kExperiment)
    app.add_option("--experiment", o.experiment, "experiment file (datasets/experiments/paper.json)")
        ->required()
        ->check(CLI::ExistingFile);
  if (which & kIn) app.add_option("--in", o.in, "input artefact(s)")->required()->check(CLI::ExistingFile);
  if (which & kOut) app.add_option("--out", o.out, "output artefact")->required()->check(WritableOutput());
  if (which & kThreads)
    app.add_option("--threads", o.threads, "worker threads (0 = all cores); results do not depend on it")
        ->check(CLI::Range(0, 1024));
  if (which & kSeed) app.add_option("--seed", o.seed, "override the experiment's seed");
  app.add_flag("--force", o.force, "recompute even if --out is up to date; ignore checkpoints");
  app.add_flag("--print-config", o.print_config, "print the effective configuration as JSON and exit");
  auto* progress = app.add_flag("--progress", o.progress, "progress bar on stderr");
  auto* quiet = app.add_flag("--quiet", o.quiet, "no progress output");
  progress->excludes(quiet);
}

}  // namespace msk::stage
