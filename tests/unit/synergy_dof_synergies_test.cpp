// Synergies of the pipeline (docs/method.md §4, Eq. 27–29): direction ordering by
// the sign of the acceleration, the signed combination, and the two-DoF call
// on synthetic basic movements with planted positive/negative synergies.
#include "pipeline/synergy/dof_synergies.h"

#include "pipeline/core/error.h"
#include "pipeline/synergy/hungarian.h"
#include "pipeline/synergy/random.h"
#include "pipeline/synergy/sparseness.h"
#include "pipeline/synergy/vaf.h"

#include <gtest/gtest.h>

#include <cmath>

namespace msk {
namespace {

// A basic movement: n samples over two back-and-forth cycles; the positive
// synergy is active while the acceleration is positive, the negative one
// while it is negative, both with a small co-contraction floor.
struct Movement {
  Eigen::MatrixXd A;           // 16×n
  Eigen::VectorXd acceleration;
  Eigen::VectorXd w_plus, w_minus;  // unit norm, sparseness 0.5 (feasible for PipelineOptions)
  double true_vaf = 0.0;            // VAF of the planted factors on A
};

Movement MakeMovement(uint64_t seed, int first_plus, int first_minus) {
  Rng rng(seed);
  const int m = 16, n = 1500;
  Movement mv;
  mv.w_plus = Eigen::VectorXd::Zero(m);
  mv.w_minus = Eigen::VectorXd::Zero(m);
  for (int i = 0; i < 4; ++i) {
    mv.w_plus[(first_plus + i) % m] = 0.4 + rng.Uniform();
    mv.w_minus[(first_minus + i) % m] = 0.4 + rng.Uniform();
  }
  mv.w_plus = ProjectToSparseness(mv.w_plus.normalized(), 0.5);
  mv.w_minus = ProjectToSparseness(mv.w_minus.normalized(), 0.5);
  mv.acceleration.resize(n);
  Eigen::MatrixXd H(2, n);
  for (int j = 0; j < n; ++j) {
    const double t = 4.0 * j / (n - 1);                 // s
    const double a = 3.0 * std::sin(M_PI * t);          // rad/s², two cycles
    mv.acceleration[j] = a;
    H(0, j) = 0.05 + 0.25 * std::max(a, 0.0);
    H(1, j) = 0.05 + 0.25 * std::max(-a, 0.0);
  }
  mv.A = Eigen::MatrixXd(m, n);
  const Eigen::MatrixXd W = (Eigen::MatrixXd(m, 2) << mv.w_plus, mv.w_minus).finished();
  const Eigen::MatrixXd clean = W * H;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i) mv.A(i, j) = std::max(0.0, clean(i, j) * (1.0 + 0.05 * rng.Normal()));
  mv.true_vaf = Vaf(mv.A, W, H);
  return mv;
}

NnmfOptions PipelineOptions() {
  NnmfOptions o;
  o.rank = 2;
  o.sparseness_w = 0.5;
  o.restarts = 3;
  o.seed = 5;
  return o;
}

TEST(OrderByAccelerationSign, PutsThePositivelyCorrelatedRowFirst) {
  Eigen::MatrixXd H(2, 6);
  Eigen::VectorXd acc(6);
  acc << 1, 2, -1, -3, 0.5, -0.5;
  H << 0, 0, 1, 1, 0, 1,   // active when the acceleration is negative
       1, 1, 0, 0, 1, 0;   // active when it is positive
  const DirectionOrder d = OrderByAccelerationSign(H, acc);
  EXPECT_EQ(d.order, (std::vector<int>{1, 0}));
  EXPECT_NEAR(d.correlation[0], -1.0, 1e-12);
  EXPECT_NEAR(d.correlation[1], 1.0, 1e-12);
  EXPECT_EQ(d.acceleration_sign, (Eigen::VectorXd(6) << 1, 1, -1, -1, 1, -1).finished());
  // Negated acceleration: the other order.
  EXPECT_EQ(OrderByAccelerationSign(H, -acc).order, (std::vector<int>{0, 1}));
}

TEST(OrderByAccelerationSign, RefusesUninformativeAcceleration) {
  const Eigen::MatrixXd H = Eigen::MatrixXd::Ones(2, 4);
  EXPECT_THROW(OrderByAccelerationSign(H, Eigen::VectorXd::Ones(4)), InputError);
  EXPECT_THROW(OrderByAccelerationSign(H, Eigen::VectorXd::Zero(4)), InputError);
  EXPECT_THROW(OrderByAccelerationSign(H, Eigen::VectorXd::Ones(3)), InputError);
  Eigen::VectorXd nan_acc(4);
  nan_acc << 1, -1, std::nan(""), 1;
  EXPECT_THROW(OrderByAccelerationSign(H, nan_acc), InputError);
}

TEST(CombineSignedSynergies, Equation29ByHand) {
  Eigen::MatrixXd Wx(3, 2), Wy(3, 2);
  Wx << 1, 0,
        1, 2,
        0, 0;  // ‖col 1‖² = 2, ‖col 2‖² = 4
  Wy << 3, 0,
        0, 0,
        0, 1;  // 9 and 1
  const Eigen::MatrixXd WC = CombineSignedSynergies(Wx, Wy);
  Eigen::MatrixXd expected(3, 2);
  expected << 0.5, 1.0 / 3.0,
              0.5 - 0.5, 0,
              0, -1.0;
  EXPECT_LT((WC - expected).cwiseAbs().maxCoeff(), 1e-15);
  // Scaling a synergy by c scales its contribution by 1/c (Eq. 29).
  Eigen::MatrixXd Wx2 = Wx;
  Wx2.col(0) *= 2.0;
  EXPECT_LT((CombineSignedSynergies(Wx2, Wy).col(0) - (Wx.col(0) / 4.0 - Wx.col(1) / 4.0)).norm(),
            1e-15);
}

TEST(CombineSignedSynergies, BadInputs) {
  const Eigen::MatrixXd good = Eigen::MatrixXd::Ones(16, 2);
  EXPECT_THROW(CombineSignedSynergies(Eigen::MatrixXd::Ones(16, 3), good), InputError);
  EXPECT_THROW(CombineSignedSynergies(good, Eigen::MatrixXd::Ones(15, 2)), InputError);
  Eigen::MatrixXd zero_col = good;
  zero_col.col(1).setZero();
  EXPECT_THROW(CombineSignedSynergies(good, zero_col), InputError);
  Eigen::MatrixXd negative = good;
  negative(4, 0) = -1.0;
  EXPECT_THROW(CombineSignedSynergies(negative, good), InputError);
}

TEST(ExtractDofSynergies, PositiveDirectionSynergyComesFirst) {
  const Movement mv = MakeMovement(31, 0, 6);
  const DofSynergies s = ExtractDofSynergies(mv.A, mv.acceleration, PipelineOptions());
  EXPECT_GE(CosineSimilarity(s.nnmf.W.col(0), mv.w_plus), 0.98);
  EXPECT_GE(CosineSimilarity(s.nnmf.W.col(1), mv.w_minus), 0.98);
  EXPECT_GT(s.direction.correlation[s.direction.order[0]], 0.5);
  EXPECT_LT(s.direction.correlation[s.direction.order[1]], -0.5);
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(s.nnmf.sparseness[k], 0.5, 1e-6);
  EXPECT_GE(s.nnmf.vaf, mv.true_vaf);
  // The reordering keeps W H (and so the fit) intact.
  EXPECT_NEAR((mv.A - s.nnmf.W * s.nnmf.H).squaredNorm(), s.nnmf.objective,
              1e-10 * mv.A.squaredNorm());
  // Same data, opposite acceleration: the same two synergies, swapped.
  const DofSynergies flipped = ExtractDofSynergies(mv.A, -mv.acceleration, PipelineOptions());
  EXPECT_EQ(flipped.nnmf.W.col(0), s.nnmf.W.col(1));
  EXPECT_EQ(flipped.nnmf.W.col(1), s.nnmf.W.col(0));
  EXPECT_EQ(flipped.nnmf.H.row(0), s.nnmf.H.row(1));
}

TEST(ExtractArmSynergies, BothDofsAndTheSignedCombination) {
  const Movement x = MakeMovement(41, 0, 8);
  const Movement y = MakeMovement(42, 4, 11);
  const ArmSynergies arm =
      ExtractArmSynergies(x.A, x.acceleration, y.A, y.acceleration, PipelineOptions());
  EXPECT_GE(CosineSimilarity(arm.theta_x.nnmf.W.col(0), x.w_plus), 0.98);
  EXPECT_GE(CosineSimilarity(arm.theta_y.nnmf.W.col(0), y.w_plus), 0.98);
  ASSERT_EQ(arm.W_C.rows(), 16);
  ASSERT_EQ(arm.W_C.cols(), 2);
  EXPECT_EQ(arm.W_C, CombineSignedSynergies(arm.theta_x.nnmf.W, arm.theta_y.nnmf.W));
  // Unit-norm synergies: W^C_θ ≈ w₊ − w₋ of the planted ones.
  EXPECT_GE(CosineSimilarity(arm.W_C.col(0), x.w_plus - x.w_minus), 0.98);
  EXPECT_GE(CosineSimilarity(arm.W_C.col(1), y.w_plus - y.w_minus), 0.98);
  // The planted factors are feasible (sparseness 0.5): the optimum fits at least as well.
  EXPECT_GE(arm.theta_x.nnmf.vaf, x.true_vaf);
  EXPECT_GE(arm.theta_y.nnmf.vaf, y.true_vaf);

  NnmfOptions three = PipelineOptions();
  three.rank = 3;
  try {
    ExtractArmSynergies(x.A, x.acceleration, y.A, y.acceleration, three);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "rank");
  }
  EXPECT_THROW(ExtractArmSynergies(x.A, x.acceleration.head(10), y.A, y.acceleration,
                                   PipelineOptions()),
               InputError);
}

}  // namespace
}  // namespace msk
