// msk-report: the comparison report (docs/design.md §4).
//   msk-report --experiment paper.json [--model arm16.json]
//              --in out/movements.h5 out/activations.h5 out/synergies.h5 out/trials/*.h5 --out out/report
// Missing artefacts or conditions are shown as missing on the page; bad ones exit 2.
#include <iostream>

#include "pipeline/core/error.h"
#include "stages/common/stage_main.h"
#include "stages/common/standard_options.h"
#include "stages/msk-report/report_stage.h"

int main(int argc, char** argv) {
  msk::stage::StandardOptions o;
  return msk::stage::Main(
      argc, argv, {"msk-report", "The report: index.html, gnuplot figures and summary.json from the pipeline's artefacts"},
      [&](CLI::App& app) {
        app.add_option("--experiment", o.experiment, "experiment file (datasets/experiments/paper.json)")
            ->required()
            ->check(CLI::ExistingFile);
        app.add_option("--model", o.model, "model (optional: artefacts must have been made from it)")
            ->check(CLI::ExistingFile)
            ->check(msk::stage::ValidModelFile());
        app.add_option("--in", o.in, "artefacts: movements.h5, activations.h5, synergies.h5, trials/<condition>.h5 (any of them)")
            ->check(CLI::ExistingFile);
        app.add_option("--out", o.out, "report directory (replaced atomically)")->required()->check(msk::stage::WritableOutput());
        app.add_option("--threads", o.threads, "gnuplot processes at once (0 = all cores)")->check(CLI::Range(0, 1024));
        app.add_flag("--force", o.force, "rebuild even if --out is up to date");
        app.add_flag("--print-config", o.print_config, "print the effective configuration as JSON and exit");
        auto* progress = app.add_flag("--progress", o.progress, "progress bar on stderr");
        app.add_flag("--quiet", o.quiet, "no progress output")->excludes(progress);
      },
      [&] {
        const msk::stage::report::ReportRequest r{o.experiment, o.model, o.in, o.out, o.resolved_threads(), o.force};
        if (o.print_config) {
          std::cout << msk::stage::report::ReportConfig(r).dump(2) << "\n";
          return;
        }
        msk::Progress progress("msk-report", 3, o.progress_mode());
        const auto result = msk::stage::report::RunReport(r, progress);
        progress.Finish();
        if (o.progress_mode() != msk::ProgressMode::kQuiet) std::cerr << "msk-report: " << result.account << "\n";
      });
}
