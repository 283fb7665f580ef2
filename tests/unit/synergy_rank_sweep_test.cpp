// VAF-versus-rank sweep on a planted rank-3 problem: the elbow is at the
// planted rank, no rank beats the SVD (Eckart–Young) bound.
#include "pipeline/synergy/rank_sweep.h"

#include "pipeline/core/error.h"
#include "pipeline/synergy/planted.h"

#include <Eigen/SVD>
#include <gtest/gtest.h>

namespace msk {
namespace {

TEST(RankSweep, ElbowAtThePlantedRankAndBelowTheSvdBound) {
  PlantedNnmfOptions p;
  p.cols = 500;
  p.rank = 3;
  p.noise = 0.02;
  p.seed = 17;
  const PlantedNnmf planted = MakePlantedNnmf(p);
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(planted.A).singularValues();
  NnmfOptions o;
  o.restarts = 2;
  o.h_update = NnmfHUpdate::kHals;  // the sparse sweep with HALS on H (fast); MU is tested in nnmf_test
  for (std::optional<double> sparseness : {std::optional<double>(), std::optional<double>(0.5)}) {
    o.sparseness_w = sparseness;
    const RankSweepResult sweep = RankSweep(planted.A, 1, 5, o);
    ASSERT_EQ(sweep.ranks(), (std::vector<int>{1, 2, 3, 4, 5}));
    const std::vector<double> vaf = sweep.vaf();
    for (int r = 1; r <= 5; ++r) {
      EXPECT_LE(vaf[r - 1], s.head(r).squaredNorm() / s.squaredNorm() + 1e-12) << "rank " << r;
      EXPECT_EQ(sweep.points[r - 1].W.cols(), r);
      EXPECT_EQ(sweep.points[r - 1].W.rows(), 16);
    }
    if (!sparseness) {
      EXPECT_GE(vaf[2], planted.true_vaf);
      for (int r = 4; r <= 5; ++r) EXPECT_GE(vaf[r - 1], vaf[2] - 1e-9);
    } else {
      // The planted W has sparseness 0.5 too: rank 3 at that sparseness fits as well as the truth.
      EXPECT_GE(vaf[2], planted.true_vaf);
    }
    EXPECT_LT(vaf[0], planted.true_vaf - 0.01);
    EXPECT_LT(vaf[1], planted.true_vaf - 0.01);
  }
}

TEST(RankSweep, BadRangesAreRefused) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Constant(4, 30, 1.0);
  for (auto range : {std::pair<int, int>{0, 2}, {3, 2}, {1, 5}}) {
    try {
      RankSweep(A, range.first, range.second, NnmfOptions{});
      FAIL() << "expected InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "rank_sweep");
    }
  }
}

}  // namespace
}  // namespace msk
