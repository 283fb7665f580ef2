// Oracle tests of Eq. 21 and of the sparseness-enforcing projection (Eq. 23–24):
// analytic values, fixed points, norms hit, and optimality against feasible
// competitors (permutations and projections of nearby points), plus agreement
// of the closed form (Thom & Palm) with Hoyer's iterative algorithm.
#include "pipeline/synergy/sparseness.h"

#include "pipeline/core/error.h"
#include "pipeline/synergy/random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace msk {
namespace {

Eigen::VectorXd RandomVector(Rng& rng, int n, double lo, double hi) {
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = lo + (hi - lo) * rng.Uniform();
  return x;
}

// Feasibility of s for D(l1, l2), to 1e-10 relative.
void ExpectFeasible(const Eigen::VectorXd& s, double l1, double l2) {
  EXPECT_GE(s.minCoeff(), 0.0);
  EXPECT_NEAR(s.lpNorm<1>(), l1, 1e-10 * std::max(1.0, l1));
  EXPECT_NEAR(s.norm(), l2, 1e-10 * std::max(1.0, l2));
}

TEST(Sparseness, AnalyticValues) {
  Eigen::VectorXd one_hot = Eigen::VectorXd::Zero(16);
  one_hot[3] = 2.5;
  EXPECT_NEAR(Sparseness(one_hot), 1.0, 1e-15);
  EXPECT_NEAR(Sparseness(Eigen::VectorXd::Constant(16, 0.3)), 0.0, 1e-15);
  // n = 4, x = (1, 1, 0, 0): L1 = 2, L2 = √2 → (2 − √2)/(2 − 1).
  Eigen::VectorXd half(4);
  half << 1, 1, 0, 0;
  EXPECT_NEAR(Sparseness(half), 2.0 - std::sqrt(2.0), 1e-15);
  // Scale invariant and sign blind (Eq. 21 uses norms only).
  EXPECT_NEAR(Sparseness(-7.0 * half), Sparseness(half), 1e-15);
}

TEST(Sparseness, UndefinedInputsThrow) {
  EXPECT_THROW(Sparseness(Eigen::VectorXd::Ones(1)), InputError);
  EXPECT_THROW(Sparseness(Eigen::VectorXd::Zero(5)), InputError);
  EXPECT_THROW(L1ForSparseness(1, 0.5, 1.0), InputError);
  EXPECT_THROW(L1ForSparseness(16, 1.5, 1.0), InputError);
  EXPECT_THROW(L1ForSparseness(16, 0.5, -1.0), InputError);
}

TEST(ProjectSparse, InfeasibleTargetsThrowNamingTheField) {
  const Eigen::VectorXd x = Eigen::VectorXd::Ones(4);
  try {
    ProjectSparse(x, 0.5, 1.0);  // l1 < l2
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "l1");
  }
  EXPECT_THROW(ProjectSparse(x, 3.0, 1.0), InputError);  // l1 > √4·l2
  EXPECT_THROW(ProjectSparse(x, 1.0, -1.0), InputError);
  Eigen::VectorXd bad = x;
  bad[2] = std::nan("");
  EXPECT_THROW(ProjectSparse(bad, 1.5, 1.0), InputError);
}

TEST(ProjectSparse, FeasiblePointIsItsOwnProjection) {
  Rng rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 30;
    Eigen::VectorXd x = RandomVector(rng, n, 0.0, 1.0);
    for (int i = 0; i < n; ++i) {
      if (rng.Uniform() < 0.3) x[i] = 0.0;
    }
    if (x.norm() == 0.0) x[0] = 1.0;
    const Eigen::VectorXd p = ProjectSparse(x, x.lpNorm<1>(), x.norm());
    EXPECT_LT((p - x).norm(), 1e-12 * x.norm()) << "n = " << n;
  }
}

TEST(ProjectSparse, ExtremeTargets) {
  Eigen::VectorXd x(5);
  x << 0.2, -1.0, 3.0, 0.5, 3.0;
  // Sparseness 1: a single non-zero, at the (first) largest entry.
  const Eigen::VectorXd one = ProjectToSparseness(x, 1.0);
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(5);
  expected[2] = x.norm();
  EXPECT_LT((one - expected).norm(), 1e-12);
  // Sparseness 0: all entries equal.
  const Eigen::VectorXd flat = ProjectToSparseness(x, 0.0);
  EXPECT_LT((flat - Eigen::VectorXd::Constant(5, x.norm() / std::sqrt(5.0))).norm(), 1e-12);
  // Zero L2 norm: the zero vector.
  EXPECT_EQ(ProjectSparse(x, 0.0, 0.0).norm(), 0.0);
}

// The workhorse property test: norms to 1e-10, non-negative, agreement with
// Hoyer's algorithm, and no feasible competitor closer to x.
TEST(ProjectSparse, NormsNonNegativityAndOptimalityOnRandomInputs) {
  Rng rng(2024);
  int compared = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int sizes[] = {2, 3, 5, 16, 40, 100};
    const int n = sizes[trial % 6];
    // Inputs of both signs (gradient steps leave negative entries).
    const Eigen::VectorXd x = RandomVector(rng, n, -0.5, 1.0);
    const double s = 0.05 + 0.9 * rng.Uniform();
    const double l2 = 0.1 + 2.0 * rng.Uniform();
    const double l1 = L1ForSparseness(n, s, l2);
    const Eigen::VectorXd p = ProjectSparse(x, l1, l2);
    ExpectFeasible(p, l1, l2);
    EXPECT_NEAR(Sparseness(p), s, 1e-10);

    const Eigen::VectorXd q = ProjectSparseHoyer(x, l1, l2);
    EXPECT_LT((p - q).norm(), 1e-10 * l2) << "closed form and Hoyer disagree, n = " << n;

    const double d = (p - x).norm();
    // Competitor 1: permutations of p (feasible: norms are permutation invariant).
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    for (int k = 0; k < 5; ++k) {
      for (int i = n - 1; i > 0; --i) {
        std::swap(perm[i], perm[static_cast<int>(rng.Uniform() * (i + 1))]);
      }
      Eigen::VectorXd c(n);
      for (int i = 0; i < n; ++i) c[i] = p[perm[i]];
      EXPECT_LE(d, (c - x).norm() + 1e-12);
      ++compared;
    }
    // Competitor 2: feasible points near p (projections of perturbed inputs),
    // which probe local optimality on the constraint set.
    for (int k = 0; k < 5; ++k) {
      const Eigen::VectorXd c = ProjectSparse(x + 0.05 * RandomVector(rng, n, -1.0, 1.0), l1, l2);
      ExpectFeasible(c, l1, l2);
      EXPECT_LE(d, (c - x).norm() + 1e-12);
      ++compared;
    }
    // Competitor 3: a random feasible point built independently by Hoyer's algorithm.
    const Eigen::VectorXd c = ProjectSparseHoyer(RandomVector(rng, n, 0.0, 1.0), l1, l2);
    ExpectFeasible(c, l1, l2);
    EXPECT_LE(d, (c - x).norm() + 1e-12);
    ++compared;
  }
  EXPECT_EQ(compared, 400 * 11);
}

TEST(ProjectSparse, ScaleEquivariantAndShiftInvariant) {
  Rng rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd x = RandomVector(rng, 16, -1.0, 1.0);
    const double l1 = L1ForSparseness(16, 0.6, 1.0);
    const Eigen::VectorXd p = ProjectSparse(x, l1, 1.0);
    // c > 0: P(c x, c l1, c l2) = c P(x, l1, l2).
    EXPECT_LT((ProjectSparse(3.0 * x, 3.0 * l1, 3.0) - 3.0 * p).norm(), 1e-12);
    // Adding a constant to x does not change the closest point: on D the
    // distance differs by a constant (Σ s fixed).
    EXPECT_LT((ProjectSparse(x.array() + 0.7, l1, 1.0) - p).norm(), 1e-10);
  }
}

TEST(ProjectSparse, TiedMaximaGiveAFeasibleDeterministicPoint) {
  // All-equal and all-zero inputs: every feasible point is equally close;
  // the answer must still be feasible and the same on every call.
  for (const Eigen::VectorXd& x : {Eigen::VectorXd(Eigen::VectorXd::Zero(16)),
                                   Eigen::VectorXd(Eigen::VectorXd::Constant(16, 0.4))}) {
    const double l1 = L1ForSparseness(16, 0.7, 1.0);
    const Eigen::VectorXd p = ProjectSparse(x, l1, 1.0);
    ExpectFeasible(p, l1, 1.0);
    EXPECT_EQ(p, ProjectSparse(x, l1, 1.0));
  }
}

}  // namespace
}  // namespace msk
