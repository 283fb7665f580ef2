// msk-sweep: success map over start states + robustness over random dysfunction sets → sweep.h5.
//   msk-sweep --model arm16.json --experiment paper.json --in out/synergies.h5
//             out/trials/high-precision.h5 out/trials/low-precision.h5 --out out/sweep.h5
//             [--shard i/N] [--threads N]
//   msk-sweep merge --in out/sweep.shard-*.h5 --out out/sweep.h5
#include <cstring>
#include <iostream>

#include "stages/common/stage_main.h"
#include "stages/common/standard_options.h"
#include "stages/msk-sweep/sweep_stage.h"

namespace {

int Merge(int argc, char** argv) {
  msk::stage::StandardOptions o;
  return msk::stage::Main(
      argc, argv, {"msk-sweep merge", "Join the shard files of one sweep into the file an unsharded run writes"},
      [&](CLI::App& app) { msk::stage::AddStandardOptions(app, o, msk::stage::kIn | msk::stage::kOut); },
      [&] {
        const std::string account = msk::stage::RunSweepMerge({o.in, o.out}, o.progress_mode());
        if (o.progress_mode() != msk::ProgressMode::kQuiet) std::cerr << "msk-sweep merge: " << account << "\n";
      });
}

}  // namespace

int main(int argc, char** argv) {
  // `merge` is a command of its own (none of the run's required flags apply to it).
  if (argc > 1 && std::strcmp(argv[1], "merge") == 0) return Merge(argc - 1, argv + 1);
  msk::stage::StandardOptions o;
  std::string shard = "0/1";
  return msk::stage::Main(
      argc, argv, {"msk-sweep", "Success map over start states and robustness over random dysfunction sets (or: msk-sweep merge)"},
      [&](CLI::App& app) {
        msk::stage::AddStandardOptions(app, o, msk::stage::kAll);
        app.add_option("--shard", shard, "compute only the points p with p mod N = i (i/N, 0 <= i < N)");
      },
      [&] {
        const msk::stage::SweepRequest r{o.model, o.experiment, o.out, o.in, o.seed, o.resolved_threads(), o.force, shard};
        if (o.print_config) {
          std::cout << msk::stage::SweepConfigJson(r).dump(2) << "\n";
          return;
        }
        const std::string account = msk::stage::RunSweepStage(r, o.progress_mode());
        if (o.progress_mode() != msk::ProgressMode::kQuiet) std::cerr << "msk-sweep: " << account << "\n";
      });
}
