#include "pipeline/synergy/rank_sweep.h"

#include "pipeline/core/error.h"

#include <algorithm>

namespace msk {

std::vector<int> RankSweepResult::ranks() const {
  std::vector<int> r;
  for (const RankSweepPoint& p : points) r.push_back(p.rank);
  return r;
}

std::vector<double> RankSweepResult::vaf() const {
  std::vector<double> v;
  for (const RankSweepPoint& p : points) v.push_back(p.vaf);
  return v;
}

RankSweepResult RankSweep(const Eigen::MatrixXd& A, int first_rank, int last_rank,
                          const NnmfOptions& options) {
  const Eigen::Index limit = std::min(A.rows(), A.cols());
  if (first_rank < 1 || last_rank < first_rank || last_rank > limit) {
    throw InputError("", "rank_sweep",
                     "expected 1 <= first <= last <= min(rows, cols) = " + std::to_string(limit) +
                         ", got " + std::to_string(first_rank) + ".." + std::to_string(last_rank));
  }
  RankSweepResult sweep;
  for (int rank = first_rank; rank <= last_rank; ++rank) {
    NnmfOptions o = options;
    o.rank = rank;
    NnmfResult r = Nnmf(A, o);
    RankSweepPoint p;
    p.rank = rank;
    p.vaf = r.vaf;
    p.objective = r.objective;
    p.iterations = r.iterations;
    p.outcome = std::move(r.outcome);
    p.W = std::move(r.W);
    p.sparseness = std::move(r.sparseness);
    sweep.points.push_back(std::move(p));
  }
  return sweep;
}

}  // namespace msk
