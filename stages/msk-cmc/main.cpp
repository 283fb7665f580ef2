// msk-cmc: computed muscle control of the prescribed movements → activations.h5.
//   msk-cmc --model arm16.json --experiment paper.json --in out/movements.h5 --out out/activations.h5
//           [--threads N]
#include <iostream>

#include "pipeline/core/error.h"
#include "stages/common/stage_main.h"
#include "stages/common/standard_options.h"
#include "stages/msk-cmc/cmc_stage.h"

int main(int argc, char** argv) {
  msk::stage::StandardOptions o;
  return msk::stage::Main(
      argc, argv, {"msk-cmc", "Computed muscle control (docs/method.md §3): excitations and activations per movement"},
      [&](CLI::App& app) { msk::stage::AddStandardOptions(app, o, msk::stage::kAll); },
      [&] {
        if (o.in.size() != 1) throw msk::InputError("", "--in", "expected exactly one movements.h5");
        const msk::stage::CmcRequest r{o.model, o.experiment, o.in.front(), o.out, o.seed, o.resolved_threads(), o.force};
        if (o.print_config) {
          std::cout << msk::stage::CmcConfig(r).dump(2) << "\n";
          return;
        }
        msk::Progress progress("movements", 3, o.progress_mode());
        const std::string account = msk::stage::RunCmcStage(r, progress);
        progress.Finish();
        if (o.progress_mode() != msk::ProgressMode::kQuiet) std::cerr << "msk-cmc: " << account << "\n";
      });
}
