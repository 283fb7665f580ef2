// VAF as a function of the number of synergies (the usual way to choose l):
// one Nnmf per rank r = first_rank … last_rank with the same options (the
// rank field replaced), so msk-synergies --rank-sweep is a thin main.
//   A: m×n, non-negative. VAF as in vaf.h (uncentered), dimensionless.
#pragma once

#include "pipeline/synergy/nnmf.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace msk {

struct RankSweepPoint {
  int rank = 0;
  double vaf = 0.0;
  double objective = 0.0;     // ‖A − WH‖²_F
  int iterations = 0;
  Outcome outcome;
  Eigen::MatrixXd W;          // m×rank (H is not kept: it is as large as A)
  Eigen::VectorXd sparseness; // rank
};

struct RankSweepResult {
  std::vector<RankSweepPoint> points;  // in increasing rank
  std::vector<int> ranks() const;
  std::vector<double> vaf() const;
};

// 1 ≤ first_rank ≤ last_rank ≤ min(m, n), else InputError (field "rank_sweep").
// Other errors as Nnmf.
RankSweepResult RankSweep(const Eigen::MatrixXd& A, int first_rank, int last_rank,
                          const NnmfOptions& options);

}  // namespace msk
