// Oracle tests of the NNMF (docs/method.md Eq. 19–25): planted synergies are
// recovered, the sparseness target is met, the objective never increases,
// restarts are deterministic at any thread count, rank 1 matches the
// Perron–Frobenius/SVD answer, VAF never beats the SVD bound, and bad input
// is refused with the field named.
#include "pipeline/synergy/nnmf.h"

#include "pipeline/core/error.h"
#include "pipeline/synergy/hungarian.h"
#include "pipeline/synergy/planted.h"
#include "pipeline/synergy/random.h"
#include "pipeline/synergy/sparseness.h"
#include "pipeline/synergy/vaf.h"

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace msk {
namespace {

PlantedNnmf Planted(int cols, int rank, std::optional<double> sparseness, double noise,
                    uint64_t seed) {
  PlantedNnmfOptions p;
  p.rows = 16;
  p.cols = cols;
  p.rank = rank;
  p.sparseness_w = sparseness;
  p.noise = noise;
  p.seed = seed;
  return MakePlantedNnmf(p);
}

// VAF of the best rank-r approximation (Eckart–Young): an upper bound for any
// factorisation of rank r, non-negative or not.
double SvdVaf(const Eigen::MatrixXd& A, int r) {
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues();
  return s.head(r).squaredNorm() / s.squaredNorm();
}

void ExpectNonIncreasing(const NnmfResult& r) {
  ASSERT_EQ(static_cast<int>(r.objective_history.size()), r.iterations);
  double previous = r.initial_objective;
  for (int k = 0; k < r.iterations; ++k) {
    EXPECT_LE(r.objective_history[k], previous) << "objective increased at iteration " << k + 1;
    previous = r.objective_history[k];
  }
}

void ExpectConsistent(const Eigen::MatrixXd& A, const NnmfResult& r) {
  EXPECT_GE(r.W.minCoeff(), 0.0);
  EXPECT_GE(r.H.minCoeff(), 0.0);
  for (int k = 0; k < r.W.cols(); ++k) EXPECT_NEAR(r.W.col(k).norm(), 1.0, 1e-12);
  const double direct = ResidualSquaredNorm(A, r.W, r.H);
  EXPECT_NEAR(r.objective, direct, 1e-12 * A.squaredNorm());
  EXPECT_NEAR(r.vaf, Vaf(A, r.W, r.H), 1e-12);
  EXPECT_LT((r.vaf_per_row - VafPerRow(A, r.W, r.H)).cwiseAbs().maxCoeff(), 1e-12);
  // The Gram-form history ends at the directly computed objective.
  ASSERT_FALSE(r.objective_history.empty());
  EXPECT_NEAR(r.objective_history.back(), r.objective, 1e-9 * A.squaredNorm());
  EXPECT_LE(r.vaf, SvdVaf(A, static_cast<int>(r.W.cols())) + 1e-12);
}

TEST(Nnmf, PlantedSparseSynergiesAreRecovered) {
  const double target = 0.5;
  const PlantedNnmf p = Planted(1000, 4, target, 0.05, 101);
  NnmfOptions o;
  o.rank = 4;
  o.sparseness_w = target;
  o.restarts = 4;
  o.seed = 9;
  const NnmfResult r = Nnmf(p.A, o);
  EXPECT_TRUE(r.outcome.converged()) << r.outcome.message;
  const SynergyMatch match = MatchSynergies(p.W, r.W);
  for (int k = 0; k < 4; ++k) EXPECT_GE(match.cosine[k], 0.98) << "synergy " << k;
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(r.sparseness[k], target, 1e-6);
  // The planted factors are feasible, so a good optimum fits at least as well.
  EXPECT_GE(r.vaf, p.true_vaf);
  ExpectNonIncreasing(r);
  ExpectConsistent(p.A, r);
  EXPECT_EQ(r.algorithm, "hoyer-pg+mu");
}

TEST(Nnmf, PlantedSparseSynergiesWithHalsHUpdate) {
  const PlantedNnmf p = Planted(1000, 4, 0.6, 0.05, 202);
  NnmfOptions o;
  o.rank = 4;
  o.sparseness_w = 0.6;
  o.h_update = NnmfHUpdate::kHals;
  o.restarts = 4;
  const NnmfResult r = Nnmf(p.A, o);
  const SynergyMatch match = MatchSynergies(p.W, r.W);
  for (int k = 0; k < 4; ++k) EXPECT_GE(match.cosine[k], 0.98) << "synergy " << k;
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(r.sparseness[k], 0.6, 1e-6);
  EXPECT_GE(r.vaf, p.true_vaf);
  ExpectNonIncreasing(r);
  ExpectConsistent(p.A, r);
}

TEST(Nnmf, PlantedSynergiesUnconstrainedHals) {
  // Sparse planted W and H with zeros make the unconstrained problem identifiable.
  const PlantedNnmf p = Planted(2000, 4, 0.5, 0.05, 303);
  for (bool extrapolate : {true, false}) {
    NnmfOptions o;
    o.rank = 4;
    o.restarts = 3;
    o.extrapolate = extrapolate;
    const NnmfResult r = Nnmf(p.A, o);
    EXPECT_TRUE(r.outcome.converged()) << r.outcome.message;
    const SynergyMatch match = MatchSynergies(p.W, r.W);
    for (int k = 0; k < 4; ++k) EXPECT_GE(match.cosine[k], 0.98) << "synergy " << k;
    EXPECT_GE(r.vaf, p.true_vaf);
    EXPECT_TRUE(std::isnan(r.sparseness[0]) == false);
    ExpectNonIncreasing(r);
    ExpectConsistent(p.A, r);
  }
}

TEST(Nnmf, CoarseStartOnManyColumns) {
  // n = 9000 ≥ 8·1000: the unconstrained HALS starts from the solution on every 8th column.
  const PlantedNnmf p = Planted(9000, 4, 0.5, 0.05, 313);
  NnmfOptions o;
  o.rank = 4;
  o.restarts = 2;
  o.threads = 2;
  const NnmfResult r = Nnmf(p.A, o);
  EXPECT_TRUE(r.outcome.converged()) << r.outcome.message;
  EXPECT_GT(r.coarse_iterations, 0);
  const SynergyMatch match = MatchSynergies(p.W, r.W);
  for (int k = 0; k < 4; ++k) EXPECT_GE(match.cosine[k], 0.98) << "synergy " << k;
  EXPECT_GE(r.vaf, p.true_vaf);
  ExpectNonIncreasing(r);
  ExpectConsistent(p.A, r);
  // Same optimum as without the coarse start (to the convergence tolerance).
  o.coarse_start = false;
  const NnmfResult plain = Nnmf(p.A, o);
  EXPECT_EQ(plain.coarse_iterations, 0);
  EXPECT_NEAR(r.objective, plain.objective, 1e-4 * plain.objective);
  // Deterministic with the coarse start too.
  o.coarse_start = true;
  o.threads = 1;
  EXPECT_EQ(Nnmf(p.A, o).W, r.W);
}

// U(0,1)^{16×4}·U(0,1)^{4×n} + 1 % noise: all factors positive, W's columns nearly
// collinear (issue 15), where plain HALS needs hundreds of passes.
Eigen::MatrixXd Collinear(int cols, uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd W(16, 4), H(4, cols);
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < 16; ++i) W(i, k) = rng.Uniform();
  for (int j = 0; j < cols; ++j)
    for (int k = 0; k < 4; ++k) H(k, j) = rng.Uniform();
  Eigen::MatrixXd A = W * H;
  const double sigma = 0.01 * std::sqrt(A.squaredNorm() / static_cast<double>(A.size()));
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < 16; ++i) A(i, j) = std::max(0.0, A(i, j) + sigma * rng.Normal());
  return A;
}

TEST(Nnmf, GramStartOnCollinearDataReachesTheSameOptimumInFewerPasses) {
  const Eigen::MatrixXd A = Collinear(3000, 4242);
  NnmfOptions o;
  o.rank = 4;
  o.restarts = 2;
  const NnmfResult r = Nnmf(A, o);
  EXPECT_TRUE(r.outcome.converged()) << r.outcome.message;
  EXPECT_GT(r.gram_iterations, 0);
  ExpectNonIncreasing(r);
  ExpectConsistent(A, r);
  o.gram_start = false;
  const NnmfResult plain = Nnmf(A, o);
  EXPECT_EQ(plain.gram_iterations, 0);
  EXPECT_TRUE(plain.outcome.converged()) << plain.outcome.message;
  // Same optimum to the convergence tolerance (1e-6 relative decrease over the window;
  // the two runs stop at different points of a flat valley), reached in fewer passes.
  EXPECT_NEAR(r.objective, plain.objective, 1e-4 * plain.objective);
  EXPECT_LT(r.iterations + r.gram_passes, plain.iterations);
}

TEST(Nnmf, EightRestartsWithGramAndCoarseStartAreBitIdenticalAtOneAndTwoThreads) {
  // The CLI default (8 restarts, all cores) on data where the Gram start and the coarse
  // start both run: the chosen restart and every number must not depend on the threads.
  const Eigen::MatrixXd A = Collinear(9000, 4343);
  NnmfOptions o;
  o.rank = 4;
  o.restarts = 8;
  o.tolerance = 1e-4;
  o.threads = 1;
  const NnmfResult a = Nnmf(A, o);
  EXPECT_GT(a.gram_iterations, 0);
  EXPECT_GT(a.coarse_iterations, 0);
  o.threads = 2;
  const NnmfResult b = Nnmf(A, o);
  EXPECT_EQ(a.best_restart, b.best_restart);
  EXPECT_EQ(a.W, b.W);
  EXPECT_EQ(a.H, b.H);
  EXPECT_EQ(a.objective_history, b.objective_history);
  ASSERT_EQ(a.restarts.size(), b.restarts.size());
  for (size_t i = 0; i < a.restarts.size(); ++i) {
    EXPECT_EQ(a.restarts[i].objective, b.restarts[i].objective) << "restart " << i;
    EXPECT_EQ(a.restarts[i].iterations, b.restarts[i].iterations) << "restart " << i;
  }
}

TEST(Nnmf, ObjectiveNeverIncreasesForEveryAlgorithm) {
  const PlantedNnmf p = Planted(600, 3, 0.4, 0.1, 404);
  struct Variant {
    std::optional<double> sparseness;
    NnmfHUpdate h;
    NnmfUnconstrainedSolver solver;
    NnmfInit init;
  };
  const Variant variants[] = {
      {0.4, NnmfHUpdate::kMultiplicative, NnmfUnconstrainedSolver::kHals, NnmfInit::kRandom},
      {0.8, NnmfHUpdate::kHals, NnmfUnconstrainedSolver::kHals, NnmfInit::kRandom},
      {std::nullopt, NnmfHUpdate::kMultiplicative, NnmfUnconstrainedSolver::kHals, NnmfInit::kRandom},
      {std::nullopt, NnmfHUpdate::kMultiplicative, NnmfUnconstrainedSolver::kMultiplicative,
       NnmfInit::kRandom},
      {std::nullopt, NnmfHUpdate::kMultiplicative, NnmfUnconstrainedSolver::kHals, NnmfInit::kNndsvda},
      {0.4, NnmfHUpdate::kMultiplicative, NnmfUnconstrainedSolver::kHals, NnmfInit::kNndsvda},
  };
  for (const Variant& v : variants) {
    NnmfOptions o;
    o.rank = 3;
    o.sparseness_w = v.sparseness;
    o.h_update = v.h;
    o.unconstrained_solver = v.solver;
    o.init = v.init;
    o.restarts = 2;
    o.tolerance = 1e-9;  // run long enough to reach round-off territory
    o.max_iterations = 1500;
    const NnmfResult r = Nnmf(p.A, o);
    SCOPED_TRACE(r.algorithm);
    ExpectNonIncreasing(r);
    ExpectConsistent(p.A, r);
    EXPECT_LT(r.objective_history.back(), r.initial_objective);
  }
}

TEST(Nnmf, SameSeedIsBitIdenticalAtOneAndTwoThreads) {
  const PlantedNnmf p = Planted(800, 3, 0.5, 0.05, 505);
  for (std::optional<double> sparseness : {std::optional<double>(0.5), std::optional<double>()}) {
    NnmfOptions o;
    o.rank = 3;
    o.sparseness_w = sparseness;
    o.restarts = 5;
    o.seed = 1234;
    o.threads = 1;
    const NnmfResult a = Nnmf(p.A, o);
    const NnmfResult b = Nnmf(p.A, o);
    o.threads = 2;
    const NnmfResult c = Nnmf(p.A, o);
    for (const NnmfResult* other : {&b, &c}) {
      EXPECT_EQ(a.W, other->W);
      EXPECT_EQ(a.H, other->H);
      EXPECT_EQ(a.objective_history, other->objective_history);
      EXPECT_EQ(a.best_restart, other->best_restart);
      ASSERT_EQ(a.restarts.size(), other->restarts.size());
      for (size_t i = 0; i < a.restarts.size(); ++i) {
        EXPECT_EQ(a.restarts[i].objective, other->restarts[i].objective);
        EXPECT_EQ(a.restarts[i].seed, other->restarts[i].seed);
      }
    }
    // A different run seed gives different restarts.
    o.seed = 1235;
    EXPECT_NE(Nnmf(p.A, o).restarts[0].seed, a.restarts[0].seed);
  }
}

TEST(Nnmf, BestRestartIsTheLowestObjectiveLowestIndex) {
  const PlantedNnmf p = Planted(400, 4, 0.7, 0.2, 606);
  NnmfOptions o;
  o.rank = 4;
  o.sparseness_w = 0.7;
  o.restarts = 6;
  o.threads = 2;
  const NnmfResult r = Nnmf(p.A, o);
  ASSERT_EQ(r.restarts.size(), 6u);
  int expected = 0;
  for (int i = 1; i < 6; ++i) {
    if (r.restarts[i].objective < r.restarts[expected].objective) expected = i;
  }
  EXPECT_EQ(r.best_restart, expected);
  EXPECT_EQ(r.objective, r.restarts[expected].objective);
  EXPECT_EQ(r.iterations, r.restarts[expected].iterations);
}

TEST(Nnmf, ScaleOfTheDataOnlyScalesH) {
  // The step size of Hoyer's W update (η₀ = 1/λ_max(HHᵀ) with unit-norm rows
  // of H) and every threshold are relative, so data in volts or in [0, 1]
  // give the same synergies. Powers of two scale exactly in floating point
  // (up to entries of H that decay into the subnormal range), so the results
  // agree to round-off.
  const PlantedNnmf p = Planted(500, 3, 0.5, 0.05, 111);
  for (std::optional<double> sparseness : {std::optional<double>(0.5), std::optional<double>()}) {
    NnmfOptions o;
    o.rank = 3;
    o.sparseness_w = sparseness;
    o.restarts = 2;
    const NnmfResult r = Nnmf(p.A, o);
    for (double c : {1024.0, 1.0 / 1024.0}) {
      const NnmfResult scaled = Nnmf(c * p.A, o);
      const Eigen::MatrixXd expected_H = c * r.H;
      SCOPED_TRACE(c);
      EXPECT_LT((scaled.W - r.W).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LT((scaled.H - expected_H).cwiseAbs().maxCoeff(), 1e-12 * expected_H.maxCoeff());
      EXPECT_EQ(scaled.iterations, r.iterations);
      EXPECT_NEAR(scaled.vaf, r.vaf, 1e-12);
    }
  }
}

TEST(Nnmf, RankOneIsThePerronVector) {
  // For A > 0 the best rank-1 approximation σ₁u₁v₁ᵀ has u₁, v₁ > 0
  // (Perron–Frobenius), so it is also the best non-negative one.
  Rng rng(7);
  Eigen::MatrixXd A(16, 300);
  for (int j = 0; j < A.cols(); ++j)
    for (int i = 0; i < A.rows(); ++i) A(i, j) = 0.05 + rng.Uniform();
  NnmfOptions o;
  o.rank = 1;
  o.restarts = 2;
  o.tolerance = 1e-12;
  const NnmfResult r = Nnmf(A, o);
  EXPECT_NEAR(r.vaf, SvdVaf(A, 1), 1e-9);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU);
  EXPECT_NEAR(std::abs(CosineSimilarity(r.W.col(0), svd.matrixU().col(0))), 1.0, 1e-8);
}

TEST(Nnmf, NoiseFreeDataIsFitExactly) {
  const PlantedNnmf p = Planted(500, 2, 0.5, 0.0, 707);
  NnmfOptions o;
  o.rank = 2;
  o.restarts = 2;
  o.tolerance = 0.0;  // only the exact-fit test (or the cap) can stop it
  o.max_iterations = 3000;
  const NnmfResult r = Nnmf(p.A, o);
  EXPECT_TRUE(r.outcome.converged()) << r.outcome.message;
  EXPECT_GT(r.vaf, 1.0 - 1e-12);
  EXPECT_NE(r.outcome.message.find("exact fit"), std::string::npos) << r.outcome.message;
}

TEST(Nnmf, LargeRanksUseTheGeneralKernel) {
  // Ranks above 8 run the dynamic-size kernel; rank 1 too.
  const PlantedNnmf p = Planted(400, 10, std::nullopt, 0.02, 808);
  for (int rank : {1, 10}) {
    NnmfOptions o;
    o.rank = rank;
    o.restarts = 1;
    const NnmfResult r = Nnmf(p.A, o);
    SCOPED_TRACE(rank);
    ExpectNonIncreasing(r);
    ExpectConsistent(p.A, r);
  }
}

TEST(Nnmf, IterationCapGivesNoConvergence) {
  const PlantedNnmf p = Planted(300, 3, 0.5, 0.05, 909);
  NnmfOptions o;
  o.rank = 3;
  o.sparseness_w = 0.5;
  o.max_iterations = 3;
  o.restarts = 1;
  const NnmfResult r = Nnmf(p.A, o);
  EXPECT_EQ(r.outcome.termination, Termination::kNoConvergence);
  EXPECT_FALSE(r.outcome.converged());
  EXPECT_EQ(r.iterations, 3);
  EXPECT_NE(r.outcome.message.find("max_iterations"), std::string::npos);
}

// Runs Nnmf expecting InputError whose message contains `field`.
void ExpectInputError(const Eigen::MatrixXd& A, const NnmfOptions& o, const std::string& field) {
  try {
    Nnmf(A, o);
    ADD_FAILURE() << "expected InputError naming " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(Nnmf, BadInputIsRefusedWithTheFieldNamed) {
  const Eigen::MatrixXd good = Eigen::MatrixXd::Constant(16, 40, 0.5);
  NnmfOptions o;
  o.rank = 2;
  Eigen::MatrixXd A = good;
  A(3, 17) = -0.2;
  ExpectInputError(A, o, "A(3,17)");
  A = good;
  A(5, 2) = std::numeric_limits<double>::quiet_NaN();
  ExpectInputError(A, o, "A(5,2)");
  A = good;
  A(0, 39) = std::numeric_limits<double>::infinity();
  ExpectInputError(A, o, "A(0,39)");
  ExpectInputError(Eigen::MatrixXd(0, 0), o, "A");
  ExpectInputError(Eigen::MatrixXd(16, 0), o, "A");
  ExpectInputError(Eigen::MatrixXd::Zero(16, 40), o, "A");

  NnmfOptions bad = o;
  bad.rank = 17;  // > rows
  ExpectInputError(good, bad, "rank");
  bad.rank = 41;
  ExpectInputError(Eigen::MatrixXd::Constant(50, 40, 1.0), bad, "rank");  // > cols
  bad.rank = 0;
  ExpectInputError(good, bad, "rank");
  for (double s : {-0.1, 1.0, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    bad = o;
    bad.sparseness_w = s;
    ExpectInputError(good, bad, "sparseness_w");
  }
  bad = o;
  bad.sparseness_w = 0.5;
  ExpectInputError(Eigen::MatrixXd::Constant(1, 40, 1.0), [&] {
    NnmfOptions r1 = bad;
    r1.rank = 1;
    return r1;
  }(), "sparseness_w");
  bad = o;
  bad.restarts = 0;
  ExpectInputError(good, bad, "restarts");
  bad = o;
  bad.threads = 0;
  ExpectInputError(good, bad, "threads");
  bad = o;
  bad.max_iterations = 0;
  ExpectInputError(good, bad, "max_iterations");
  bad = o;
  bad.tolerance = -1.0;
  ExpectInputError(good, bad, "tolerance");
  bad = o;
  bad.window = 0;
  ExpectInputError(good, bad, "window");
}

TEST(Nnmf, OverflowIsANumericalError) {
  NnmfOptions o;
  o.rank = 2;
  o.restarts = 1;
  o.max_iterations = 50;
  EXPECT_THROW(Nnmf(Eigen::MatrixXd::Constant(16, 40, 1e300), o), NumericalError);
}

}  // namespace
}  // namespace msk
