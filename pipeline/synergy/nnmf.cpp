#include "pipeline/synergy/nnmf.h"

#include "pipeline/core/error.h"
#include "pipeline/core/require.h"
#include "pipeline/core/thread_arena.h"
#include "pipeline/synergy/matrix_checks.h"
#include "pipeline/synergy/nnmf_solver.h"
#include "pipeline/synergy/random.h"
#include "pipeline/synergy/sparseness.h"
#include "pipeline/synergy/vaf.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <string>

namespace msk {

void NnmfOptions::validate() const {
  RequireInputCount(rank >= 1, "rank", "an integer >= 1", rank);
  if (sparseness_w) RequireInput(*sparseness_w >= 0.0 && *sparseness_w < 1.0, "sparseness_w", "a value in [0, 1)", *sparseness_w);
  RequireInputCount(max_iterations >= 1, "max_iterations", "an integer >= 1", max_iterations);
  RequireInput(tolerance >= 0.0, "tolerance", "a finite value >= 0", tolerance);
  RequireInputCount(window >= 1, "window", "an integer >= 1", window);
  RequireInputCount(restarts >= 1, "restarts", "an integer >= 1", restarts);
  RequireInputCount(threads >= 1, "threads", "an integer >= 1", threads);
  RequireInputCount(hals_h_sweeps >= 1, "hals_h_sweeps", "an integer >= 1", hals_h_sweeps);
  RequireInputCount(hals_w_sweeps >= 1, "hals_w_sweeps", "an integer >= 1", hals_w_sweeps);
}

NnmfResult Nnmf(const Eigen::MatrixXd& A, const NnmfOptions& options) {
  options.validate();
  CheckNonNegativeMatrix(A, "A");
  const Eigen::Index m = A.rows(), n = A.cols();
  if (options.rank > std::min(m, n)) {
    throw InputError("", "rank",
                     "expected rank <= min(rows, cols) = " + std::to_string(std::min(m, n)) +
                         " of the " + std::to_string(m) + "x" + std::to_string(n) +
                         " matrix A, got " + std::to_string(options.rank));
  }
  if (options.sparseness_w && m < 2) {
    throw InputError("", "sparseness_w",
                     "a sparseness constraint needs W columns of >= 2 entries (A has 1 row)");
  }
  const double a2 = A.squaredNorm();
  if (!(a2 > 0.0)) throw InputError("", "A", "every entry is zero: nothing to factorise");

  NnmfResult result;
  result.restarts.resize(options.restarts);
  nnmf_detail::RunOutput best;
  int best_index = -1;
  std::mutex best_mutex;
  // Each restart is independent and single-threaded; the winner is chosen by
  // (objective, index), a total order that does not depend on which restart
  // finishes first, so thread count and scheduling cannot change the result.
  auto run = [&](int r) {
    const uint64_t seed = MixSeed(options.seed, static_cast<uint64_t>(r));
    const bool svd_start = r == 0 && options.init == NnmfInit::kNndsvda;
    nnmf_detail::RunOutput out = nnmf_detail::RunOnce(A, a2, options, seed, svd_start);
    NnmfRestart& line = result.restarts[r];
    line.seed = seed;
    line.objective = out.objective;
    line.iterations = out.iterations;
    line.outcome = out.outcome;
    std::lock_guard<std::mutex> lock(best_mutex);
    const bool better = best_index < 0 || out.objective < best.objective ||
                        (out.objective == best.objective && r < best_index);
    if (better) {
      best = std::move(out);
      best_index = r;
    }
  };
  if (options.threads == 1 || options.restarts == 1) {
    for (int r = 0; r < options.restarts; ++r) run(r);
  } else {
    ThreadArena arena(options.threads);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<int>(0, options.restarts, 1),
                        [&](const tbb::blocked_range<int>& range) {
                          for (int r = range.begin(); r != range.end(); ++r) run(r);
                        });
    });
  }
  MSK_DEMAND(best_index >= 0, "no restart ran");
  if (!std::isfinite(best.objective)) {
    // Only reachable through overflow (entries near the largest double).
    throw NumericalError("NNMF: the objective is not finite (restart " + std::to_string(best_index) +
                         "); is A scaled to representable products?");
  }

  result.W = std::move(best.W);
  result.H = std::move(best.H);
  result.objective = best.objective;
  result.initial_objective = best.initial_objective;
  result.objective_history = std::move(best.history);
  result.iterations = best.iterations;
  result.coarse_iterations = best.coarse_iterations;
  result.gram_iterations = best.gram_iterations;
  result.gram_passes = best.gram_passes;
  result.best_restart = best_index;
  result.rejected_updates = best.rejected_updates;
  result.rejected_extrapolations = best.rejected_extrapolations;
  result.outcome = std::move(best.outcome);
  result.algorithm = nnmf_detail::AlgorithmName(options);
  result.vaf = 1.0 - result.objective / a2;
  result.vaf_per_row = VafPerRowFromResiduals(A, best.row_residuals);
  result.sparseness.resize(options.rank);
  for (int k = 0; k < options.rank; ++k) {
    result.sparseness[k] = (m >= 2 && result.W.col(k).norm() > 0.0)
                               ? Sparseness(result.W.col(k))
                               : std::numeric_limits<double>::quiet_NaN();
  }
  return result;
}

}  // namespace msk
