// msk-synergies: muscle synergies by sparse NNMF (docs/method.md §4).
//   pipeline:  msk-synergies --experiment E --in activations.h5 movements.h5 --out synergies.h5
//   external:  msk-synergies --in-matrix FILE.h5:/path --rank L [--sparseness S]
//                            [--rank-sweep 1..K] --out nmf.h5
#include <iostream>

#include "pipeline/core/error.h"
#include "pipeline/core/progress.h"
#include "stages/common/stage_main.h"
#include "stages/common/standard_options.h"
#include "stages/msk-synergies/synergy_stage.h"

int main(int argc, char** argv) {
  msk::stage::StandardOptions o;
  std::string in_matrix, rank_sweep;
  std::optional<int> rank, restarts, max_iterations;
  std::optional<double> sparseness, tolerance;
  return msk::stage::Main(
      argc, argv,
      {"msk-synergies", "Muscle synergies by sparse non-negative matrix factorisation (Hoyer; docs/method.md §4)"},
      [&](CLI::App& app) {
        app.add_option("--model", o.model, "model (optional: activations.h5 must have been made from it)")
            ->check(CLI::ExistingFile)
            ->check(msk::stage::ValidModelFile());
        app.add_option("--experiment", o.experiment, "experiment (pipeline mode)")->check(CLI::ExistingFile);
        app.add_option("--in", o.in, "activations.h5 and movements.h5 (pipeline mode)")->check(CLI::ExistingFile);
        app.add_option("--out", o.out, "output artefact")->required()->check(msk::stage::WritableOutput());
        app.add_option("--threads", o.threads, "threads for the restarts (0 = all cores)")->check(CLI::Range(0, 1024));
        app.add_option("--seed", o.seed, "override the experiment's seed");
        app.add_flag("--force", o.force, "recompute even if --out is up to date");
        app.add_flag("--print-config", o.print_config, "print the effective configuration and exit");
        app.add_flag("--progress", o.progress, "progress bar");
        app.add_flag("--quiet", o.quiet, "no progress output");
        app.add_option("--in-matrix", in_matrix, "external mode: FILE.h5:/path of a 2-D non-negative dataset");
        app.add_option("--rank", rank, "external mode: number of synergies")->check(CLI::PositiveNumber);
        app.add_option("--sparseness", sparseness, "external mode: sparseness S_w of each W column, in [0, 1)");
        app.add_option("--rank-sweep", rank_sweep, "external mode: FIRST..LAST, write VAF per rank");
        app.add_option("--restarts", restarts, "external mode: random restarts (default 8)")->check(CLI::PositiveNumber);
        app.add_option("--max-iterations", max_iterations, "external mode: iteration cap")->check(CLI::PositiveNumber);
        app.add_option("--tolerance", tolerance, "external mode: relative objective change that ends the iterations");
      },
      [&] {
        msk::Progress progress("msk-synergies", 2, o.progress_mode());
        if (!in_matrix.empty()) {
          if (!o.in.empty() || !o.experiment.empty())
            throw msk::InputError("", "--in-matrix", "use either --in-matrix or --experiment/--in, not both");
          msk::stage::MatrixSynergyRequest r;
          r.source = in_matrix;
          r.rank = rank;
          r.sparseness = sparseness;
          if (!rank_sweep.empty()) r.rank_sweep = msk::stage::ParseRankSweep(rank_sweep);
          r.out = o.out;
          r.nnmf.seed = o.seed ? *o.seed : 1;
          r.nnmf.threads = o.resolved_threads();
          if (restarts) r.nnmf.restarts = *restarts;
          if (max_iterations) r.nnmf.max_iterations = *max_iterations;
          if (tolerance) r.nnmf.tolerance = *tolerance;
          if (o.print_config) {
            std::cout << nlohmann::json({{"source", r.source}, {"rank", rank ? *rank : 0}}).dump(2) << "\n";
            return;
          }
          std::cerr << msk::stage::RunMatrixSynergies(r, progress) << "\n";
          return;
        }
        if (rank || sparseness || !rank_sweep.empty() || restarts || max_iterations || tolerance)
          throw msk::InputError("", "--rank", "--rank/--sparseness/--rank-sweep/--restarts/... belong to --in-matrix; "
                                               "the pipeline takes them from the experiment's /synergies");
        if (o.experiment.empty()) throw msk::InputError("", "--experiment", "required (or use --in-matrix)");
        msk::stage::PipelineSynergyRequest r{o.experiment, o.model, o.in, o.out, o.seed, o.resolved_threads(), o.force};
        if (o.print_config) {
          std::cout << msk::stage::PipelineSynergyConfig(r).dump(2) << "\n";
          return;
        }
        std::cerr << msk::stage::RunPipelineSynergies(r, progress) << "\n";
      });
}
