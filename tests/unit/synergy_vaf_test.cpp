// VAF (uncentered) against values computed by hand.
#include "pipeline/synergy/vaf.h"

#include "pipeline/core/error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace msk {
namespace {

TEST(Vaf, PerfectAndZeroReconstructions) {
  Eigen::MatrixXd W(3, 1), H(1, 4);
  W << 1, 2, 0.5;
  H << 0.1, 0.4, 0.0, 1.0;
  const Eigen::MatrixXd A = W * H;
  EXPECT_NEAR(Vaf(A, W, H), 1.0, 1e-15);
  EXPECT_NEAR(Vaf(A, Eigen::MatrixXd::Zero(3, 1), H), 0.0, 1e-15);
  // Twice the data: residual = A, VAF = 0; three times: residual 2A, VAF = −3.
  EXPECT_NEAR(Vaf(A, 2.0 * W, H), 0.0, 1e-15);
  EXPECT_NEAR(Vaf(A, 3.0 * W, H), -3.0, 1e-14);
}

TEST(Vaf, HandComputedGlobalAndPerRow) {
  // A = [[1, 2], [3, 4]], W H = [[1, 1], [3, 3]] (W = [1; 3], H = [1, 1]).
  Eigen::MatrixXd A(2, 2), W(2, 1), H(1, 2);
  A << 1, 2, 3, 4;
  W << 1, 3;
  H << 1, 1;
  // Residual [[0, 1], [0, 1]]: ‖·‖² = 2, ‖A‖² = 30.
  EXPECT_NEAR(Vaf(A, W, H), 1.0 - 2.0 / 30.0, 1e-15);
  EXPECT_NEAR(ResidualSquaredNorm(A, W, H), 2.0, 1e-15);
  const Eigen::VectorXd per_row = VafPerRow(A, W, H);
  EXPECT_NEAR(per_row[0], 1.0 - 1.0 / 5.0, 1e-15);
  EXPECT_NEAR(per_row[1], 1.0 - 1.0 / 25.0, 1e-15);
  EXPECT_NEAR(RowResidualSquaredNorms(A, W, H).sum(), 2.0, 1e-15);
}

TEST(Vaf, ZeroRowIsNaNAndGlobalVafIgnoresIt) {
  Eigen::MatrixXd A(2, 3), W(2, 1), H(1, 3);
  A << 1, 2, 3, 0, 0, 0;
  W << 1, 0;
  H << 1, 2, 3;
  const Eigen::VectorXd per_row = VafPerRow(A, W, H);
  EXPECT_NEAR(per_row[0], 1.0, 1e-15);
  EXPECT_TRUE(std::isnan(per_row[1]));
  EXPECT_NEAR(Vaf(A, W, H), 1.0, 1e-15);
}

TEST(Vaf, ManyColumnsMatchTheDenseFormula) {
  // Exercises the blocked accumulation (more than one block of columns).
  const Eigen::MatrixXd W = Eigen::MatrixXd::Random(5, 3).cwiseAbs();
  const Eigen::MatrixXd H = Eigen::MatrixXd::Random(3, 2500).cwiseAbs();
  const Eigen::MatrixXd A = (W * H + 0.1 * Eigen::MatrixXd::Random(5, 2500)).cwiseAbs();
  const Eigen::MatrixXd R = A - W * H;
  EXPECT_NEAR(ResidualSquaredNorm(A, W, H), R.squaredNorm(), 1e-10 * R.squaredNorm());
  EXPECT_NEAR(Vaf(A, W, H), 1.0 - R.squaredNorm() / A.squaredNorm(), 1e-12);
  const Eigen::VectorXd expected = (1.0 - R.rowwise().squaredNorm().array() /
                                              A.rowwise().squaredNorm().array()).matrix();
  EXPECT_LT((VafPerRow(A, W, H) - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Vaf, BadInputs) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Ones(3, 4);
  EXPECT_THROW(Vaf(A, Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Ones(1, 4)), InputError);
  EXPECT_THROW(Vaf(A, Eigen::MatrixXd::Ones(3, 1), Eigen::MatrixXd::Ones(2, 4)), InputError);
  EXPECT_THROW(Vaf(A, Eigen::MatrixXd::Ones(3, 1), Eigen::MatrixXd::Ones(1, 5)), InputError);
  EXPECT_THROW(Vaf(Eigen::MatrixXd::Zero(3, 4), Eigen::MatrixXd::Ones(3, 1),
                   Eigen::MatrixXd::Ones(1, 4)),
               InputError);
}

}  // namespace
}  // namespace msk
