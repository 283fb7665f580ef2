// Hungarian assignment against brute force over all injective maps, and
// synergy matching on permuted/perturbed synergy sets.
#include "pipeline/synergy/hungarian.h"

#include "pipeline/core/error.h"
#include "pipeline/synergy/random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <vector>

namespace msk {
namespace {

double Cost(const Eigen::MatrixXd& C, const std::vector<int>& a) {
  double total = 0.0;
  for (int i = 0; i < static_cast<int>(a.size()); ++i) total += C(i, a[i]);
  return total;
}

// Minimum over all injective maps rows → columns (r ≤ c ≤ 7).
double BruteForce(const Eigen::MatrixXd& C) {
  const int r = static_cast<int>(C.rows()), c = static_cast<int>(C.cols());
  std::vector<int> cols(c);
  std::iota(cols.begin(), cols.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    best = std::min(best, Cost(C, std::vector<int>(cols.begin(), cols.begin() + r)));
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

TEST(Hungarian, MatchesBruteForceOnRandomMatrices) {
  Rng rng(77);
  for (int trial = 0; trial < 300; ++trial) {
    const int c = 1 + trial % 7;
    const int r = 1 + static_cast<int>(rng.Uniform() * c);
    Eigen::MatrixXd C(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) C(i, j) = std::floor(10.0 * rng.Uniform()) - 3.0;  // many ties
    const std::vector<int> a = HungarianMinCost(C);
    ASSERT_EQ(static_cast<int>(a.size()), r);
    std::vector<int> sorted = a;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << "not injective";
    EXPECT_GE(*std::min_element(a.begin(), a.end()), 0);
    EXPECT_LT(*std::max_element(a.begin(), a.end()), c);
    EXPECT_NEAR(Cost(C, a), BruteForce(C), 1e-12);
    EXPECT_EQ(a, HungarianMinCost(C)) << "not deterministic";
  }
}

TEST(Hungarian, RejectsBadCostMatrices) {
  EXPECT_THROW(HungarianMinCost(Eigen::MatrixXd::Ones(3, 2)), InputError);
  EXPECT_THROW(HungarianMinCost(Eigen::MatrixXd(0, 0)), InputError);
  Eigen::MatrixXd C = Eigen::MatrixXd::Ones(2, 2);
  C(1, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(HungarianMinCost(C), InputError);
}

TEST(MatchSynergies, RecoversAPermutation) {
  Rng rng(3);
  Eigen::MatrixXd W_ref(16, 4);
  for (int i = 0; i < 16; ++i)
    for (int k = 0; k < 4; ++k) W_ref(i, k) = rng.Uniform();
  const std::vector<int> perm = {2, 0, 3, 1};
  Eigen::MatrixXd W(16, 4);
  for (int k = 0; k < 4; ++k) W.col(perm[k]) = 3.0 * W_ref.col(k);  // scale does not matter
  const SynergyMatch match = MatchSynergies(W_ref, W);
  EXPECT_EQ(match.column_of, perm);
  EXPECT_NEAR(match.min_cosine, 1.0, 1e-12);
  EXPECT_NEAR(match.mean_cosine, 1.0, 1e-12);
  // More candidate columns than references: the extra one is left out.
  Eigen::MatrixXd wider(16, 5);
  wider << W, Eigen::VectorXd::Ones(16);
  EXPECT_EQ(MatchSynergies(W_ref, wider).column_of, perm);
}

TEST(MatchSynergies, BadInputs) {
  EXPECT_THROW(MatchSynergies(Eigen::MatrixXd::Ones(4, 2), Eigen::MatrixXd::Ones(3, 2)), InputError);
  EXPECT_THROW(MatchSynergies(Eigen::MatrixXd::Ones(4, 3), Eigen::MatrixXd::Ones(4, 2)), InputError);
  Eigen::MatrixXd W = Eigen::MatrixXd::Ones(4, 2);
  W.col(1).setZero();
  EXPECT_THROW(MatchSynergies(Eigen::MatrixXd::Ones(4, 2), W), InputError);
}

}  // namespace
}  // namespace msk
