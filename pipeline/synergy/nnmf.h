// Non-negative matrix factorisation with an optional sparseness constraint on W
// (docs/method.md §4, Eq. 19–25).
//
//   minimise  f(W, H) = ‖A − WH‖²_F   subject to  W ≥ 0, H ≥ 0              (Eq. 19)
//             and, when options.sparseness_w is set,
//             Sparseness(W_j) = S_w for every column j                      (Eq. 20–21)
//
//   A: m×n, non-negative, finite (rows = muscles, columns = samples; units of A,
//      e.g. activation ∈ [0, 1]).
//   W: m×l synergies, each column scaled to unit L2 norm on return (dimensionless).
//   H: l×n intensities (units of A), so WH is in units of A.
//
// Algorithms (docs/synergies.md has the details and the reasons):
//   sparse (sparseness_w set)  Hoyer (2004) "NMF with sparseness constraints":
//       H: multiplicative rule H ← H ⊙ (WᵀA) ⊘ (WᵀWH)                         (Eq. 25)
//          (or HALS sweeps with h_update = kHals); rows of H then rescaled to
//          unit L2 norm (W columns inversely, WH unchanged) as in Hoyer's code;
//       W: projected gradient step W ← W − η(WH − A)Hᵀ (Eq. 22), every column
//          projected onto sparseness S_w at its own L2 norm (Eq. 23–24, exact
//          projection ProjectSparse); the step is accepted only if f does not
//          increase, else η is halved and the step retried; after an accepted
//          step η ← 1.2η. η starts at 1/λ_max(HHᵀ) — the inverse Lipschitz
//          constant of ∇_W f, which with unit-norm rows of H does not depend on
//          the scale of A (activations in [0, 1] or EMG in volts alike).
//   unconstrained (no sparseness_w)
//       kHals (default): hierarchical alternating least squares (Cichocki &
//          Phan 2009; Gillis & Glineur 2012 inner repetitions): exact
//          coordinate minimisation of each row of H and each column of W on
//          the small l×l Gram matrices WᵀW and HHᵀ, in one streaming pass over A
//          per iteration; accelerated by a safeguarded extrapolation of W and
//          of the start of H (Ang & Gillis 2019, `extrapolate`) and, for
//          n ≥ 8000, by starting from the solution on every 8th column
//          (`coarse_start`).
//       kMultiplicative: Lee & Seung's multiplicative rules (reference only).
//   Starts: W ~ U(0, 1] per restart (or NNDSVDa for restart 0, init = kNndsvda).
//
// Every accepted update does not increase f; an update that would (which in
// exact arithmetic only the line search can produce, in floating point also
// round-off at convergence) is rejected, so objective_history is
// non-increasing by construction and `rejected_updates` says how often that
// happened.
//
// Convergence: stop after iteration k when
//     f_{k−window} − f_k ≤ tolerance · f_{k−window}        (relative decrease over a window)
// or when f_k ≤ 1e-13·‖A‖²_F (exact fit), or when the W step of the sparse
// algorithm underflows (η < 1e-14 × its initial value: no descent step exists),
// or after max_iterations (status kNoConvergence — a result is still returned).
//
// Restarts: `restarts` independent runs from random starts, restart r seeded
// with MixSeed(seed, r) (random.h); they run in parallel on `threads` TBB
// threads, each restart single-threaded, and the one with the lowest final f
// wins, ties broken by the lowest index. The result is therefore bit-identical
// for a given seed whatever the thread count or scheduling.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/core/outcome.h"

namespace msk {

// How a factorisation ends (outcome.h): Converged when the relative objective decrease over
// the window ≤ tolerance, on an exact fit, or (sparse W step) when no descent step exists
// down to η = 1e-14·η₀ (a stationary point; the message says which); NoConvergence when
// max_iterations is reached.

// Update of H in the sparse algorithm (its W update is always the projected gradient step).
enum class NnmfHUpdate {
  kMultiplicative,  // Eq. 25 (Hoyer, Lee & Seung)
  kHals,            // exact coordinate descent on the rows of H (HALS)
};

enum class NnmfUnconstrainedSolver {
  kHals,            // HALS on W and H (default; fast)
  kMultiplicative,  // Lee & Seung multiplicative rules on W and H
};

enum class NnmfInit {
  kRandom,   // every restart from W, H drawn U(0, 1] (seeded per restart)
  kNndsvda,  // restart 0 from the NNDSVDa start (SVD-based, deterministic), others random
};

struct NnmfOptions {
  int rank = 2;                          // l, 1 ≤ l ≤ min(m, n)
  std::optional<double> sparseness_w;    // S_w ∈ [0, 1) (Eq. 20); unset → unconstrained NMF
  int max_iterations = 5000;             // outer iterations (one H and one W update each)
  double tolerance = 1e-6;               // relative decrease of f over `window` iterations
  int window = 5;                        // iterations
  int restarts = 8;                      // random restarts (best kept)
  uint64_t seed = 1;                     // run seed; restart r uses MixSeed(seed, r)
  int threads = 1;                       // TBB threads for the restarts (result does not depend on it)
  NnmfInit init = NnmfInit::kRandom;
  // Sparse algorithm: update of H. Eq. 25 by default (the paper's method).
  NnmfHUpdate h_update = NnmfHUpdate::kMultiplicative;
  // Unconstrained algorithm.
  NnmfUnconstrainedSolver unconstrained_solver = NnmfUnconstrainedSolver::kHals;
  // HALS inner repetitions per outer iteration: sweeps over the l coordinates
  // of each column of H while it is in cache, and sweeps over the columns of W
  // (an m×l problem, nearly free). More sweeps → fewer passes over A.
  int hals_h_sweeps = 2;
  int hals_w_sweeps = 8;
  // Unconstrained HALS with n ≥ 8000 columns: start from the solution of the
  // same problem on every 8th column (recursively), see docs/synergies.md.
  bool coarse_start = true;
  // Unconstrained HALS: refine the start on the 16×16 Gram matrix A·Aᵀ while at
  // most 5 % of the columns have an active constraint (docs/synergies.md §3.2).
  bool gram_start = true;
  // Unconstrained HALS: extrapolate W and the start of H between passes
  // (Ang & Gillis 2019); safeguarded, so f still never increases. Ignored by
  // the multiplicative rule (clipped extrapolation creates zeros it cannot leave).
  bool extrapolate = true;
  // Keep the objective of every iteration of the best restart.
  bool record_history = true;

  // InputError naming the field ("rank", "sparseness_w", ...) for a bad value.
  void validate() const;
};

struct NnmfRestart {          // one line per restart, in restart order
  uint64_t seed = 0;
  double objective = 0.0;     // final ‖A − WH‖²_F
  int iterations = 0;
  Outcome outcome;
};

struct NnmfResult {
  Eigen::MatrixXd W;                      // m×l, unit-norm columns
  Eigen::MatrixXd H;                      // l×n
  double objective = 0.0;                 // ‖A − WH‖²_F of the returned W, H (computed directly)
  double initial_objective = 0.0;         // f at the random start of the best restart
  std::vector<double> objective_history;  // f after iterations 1..iterations (best restart)
  int iterations = 0;                     // of the best restart (on all of A)
  int coarse_iterations = 0;              // iterations of its coarse start (coarse_start)
  int gram_iterations = 0;                // inner iterations of its Gram start(s) (gram_start)
  double gram_passes = 0.0;               // their cost in passes over A
  int best_restart = 0;
  std::vector<NnmfRestart> restarts;      // every restart
  int rejected_updates = 0;               // updates rejected because f would have increased
  int rejected_extrapolations = 0;        // extrapolated passes rejected (unconstrained solver)
  double vaf = 0.0;                       // 1 − objective/‖A‖²_F
  Eigen::VectorXd vaf_per_row;            // m, NaN for an all-zero row of A
  Eigen::VectorXd sparseness;             // l, Sparseness(W_j) (Eq. 21)
  std::string algorithm;                  // e.g. "hoyer-pg+mu", "hals"
  Outcome outcome;                        // of the best restart
};

// Factorises A. InputError for a bad A (empty, negative entry or NaN, named
// "A(i,j)" 0-based, all-zero), rank > min(m, n), or invalid options;
// NumericalError if the objective overflows. Not converging within
// max_iterations is not an error: see status.
NnmfResult Nnmf(const Eigen::MatrixXd& A, const NnmfOptions& options);

}  // namespace msk
