// msk-movements: approach + basic movements (task space → joint space by whole-trajectory IK).
//   msk-movements --model arm16.json --experiment paper.json --out out/movements.h5
#include <iostream>

#include "stages/common/stage_main.h"
#include "stages/common/standard_options.h"
#include "stages/msk-movements/movements_stage.h"

int main(int argc, char** argv) {
  msk::stage::StandardOptions o;
  return msk::stage::Main(
      argc, argv,
      {"msk-movements", "Prescribed movements (approach, theta_x, theta_y) and their joint trajectories by IK"},
      [&](CLI::App& app) {
        // --threads is accepted for the pipeline's uniform command line; the IK of the three
        // movements runs on one thread (0.15 s).
        msk::stage::AddStandardOptions(app, o, msk::stage::kModel | msk::stage::kExperiment | msk::stage::kOut |
                                                   msk::stage::kSeed | msk::stage::kThreads);
      },
      [&] {
        const msk::stage::MovementsRequest r{o.model, o.experiment, o.out, o.seed, o.force};
        if (o.print_config) {
          std::cout << msk::stage::MovementsConfig(r).dump(2) << "\n";
          return;
        }
        msk::Progress progress("msk-movements", 3, o.progress_mode());
        const std::string account = msk::stage::RunMovements(r, progress);
        progress.Finish();
        if (o.progress_mode() != msk::ProgressMode::kQuiet) std::cerr << account << "\n";
      });
}
