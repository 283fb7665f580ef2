#include "pipeline/control/static_optimization.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "pipeline/core/error.h"

namespace msk {
namespace {

constexpr int kMuscles = 16;
constexpr int kDofs = 5;

Eigen::MatrixXd Random(int rows, int cols, std::mt19937* rng, double lo, double hi) {
  std::uniform_real_distribution<double> d(lo, hi);
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = d(*rng);
  return m;
}

// A problem whose eliminated form has the chosen C and d (x = d − C·a): the plant data are
// built backwards from them, with an SPD "inverse mass matrix" B_r.
StaticOptimizationProblem ProblemWithEliminatedForm(const Eigen::MatrixXd& C, const Eigen::VectorXd& d,
                                                    double horizon, std::mt19937* rng) {
  StaticOptimizationProblem p;
  const Eigen::MatrixXd a = Random(kDofs, kDofs, rng, -1, 1);
  p.qddot_per_reserve = a * a.transpose() + kDofs * Eigen::MatrixXd::Identity(kDofs, kDofs);
  p.reserve_optimal_torque = Random(kDofs, 1, rng, 0.5, 2.0);
  p.force_slope = Random(kMuscles, 1, rng, 100, 1000);
  p.force_offset = Random(kMuscles, 1, rng, 0, 20);
  const Eigen::MatrixXd reserve = p.qddot_per_reserve * p.reserve_optimal_torque.asDiagonal();
  p.qddot_per_force = reserve * C * p.force_slope.cwiseInverse().asDiagonal();
  p.qddot_passive = Random(kDofs, 1, rng, -5, 5);
  p.qddot_target = p.qddot_passive + p.qddot_per_force * p.force_offset + reserve * d;
  p.activation = Eigen::VectorXd::Constant(kMuscles, 0.1);
  p.horizon = horizon;
  p.activation_dynamics.assign(kMuscles, ActivationDynamics{});
  return p;
}

TEST(StaticOptimization, PlantedInteriorOptimum) {
  // Steady state (a = u): ½‖u‖² + ½‖d − Cu‖² is minimised at u* = Cᵀw when d = Cu* + w.
  std::mt19937 rng(7);
  const Eigen::MatrixXd C = Random(kDofs, kMuscles, &rng, 0.0, 1.0);
  const Eigen::VectorXd w = Random(kDofs, 1, &rng, 0.02, 0.12);
  const Eigen::VectorXd u_star = C.transpose() * w;
  ASSERT_GT(u_star.minCoeff(), 0.02);
  ASSERT_LT(u_star.maxCoeff(), 1.0);
  const StaticOptimizationProblem p =
      ProblemWithEliminatedForm(C, C * u_star + w, std::numeric_limits<double>::infinity(), &rng);
  const StaticOptimizationResult r = SolveStaticOptimization(p, Eigen::VectorXd::Constant(kMuscles, 0.5));
  EXPECT_TRUE(r.outcome.converged()) << r.outcome.message;
  EXPECT_LT((r.excitation - u_star).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((r.reserve_control - w).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(r.kkt_residual, 1e-10);
  EXPECT_LT(r.constraint_residual, 1e-9);
  EXPECT_NEAR(r.cost, u_star.squaredNorm() + w.squaredNorm(), 1e-9);
  EXPECT_LT((r.reserve_torque - p.reserve_optimal_torque.cwiseProduct(w)).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(StaticOptimization, PlantedOptimumWithActiveBounds) {
  // u* = Π(Cᵀw) satisfies the KKT conditions of the strictly convex box QP when x(u*) = w.
  std::mt19937 rng(11);
  const Eigen::MatrixXd C = Random(kDofs, kMuscles, &rng, -1.0, 1.0);
  Eigen::VectorXd w = Random(kDofs, 1, &rng, -1.0, 1.0);
  w *= 1.5 / (C.transpose() * w).maxCoeff();  // some excitations want more than u_max = 1
  const Eigen::VectorXd v = C.transpose() * w;
  const Eigen::VectorXd u_star = v.cwiseMax(0.02).cwiseMin(1.0);
  int lower = 0, upper = 0;
  for (int i = 0; i < kMuscles; ++i) {
    lower += u_star[i] == 0.02;
    upper += u_star[i] == 1.0;
  }
  ASSERT_GT(lower, 0);
  ASSERT_GT(upper, 0);
  ASSERT_LT(lower + upper, kMuscles);
  const StaticOptimizationProblem p =
      ProblemWithEliminatedForm(C, C * u_star + w, std::numeric_limits<double>::infinity(), &rng);
  for (const Eigen::VectorXd& start :
       {Eigen::VectorXd(Eigen::VectorXd::Constant(kMuscles, 0.02)),
        Eigen::VectorXd(Eigen::VectorXd::Constant(kMuscles, 1.0)),
        Eigen::VectorXd(Random(kMuscles, 1, &rng, 0.0, 1.0))}) {
    const StaticOptimizationResult r = SolveStaticOptimization(p, start);
    EXPECT_LT((r.excitation - u_star).cwiseAbs().maxCoeff(), 1e-8) << r.outcome.message << " sub " << r.subproblems << " it " << r.iterations;
    EXPECT_LT(r.kkt_residual, 1e-8);
    EXPECT_LT(r.constraint_residual, 1e-9);
  }
}

TEST(StaticOptimization, WindowedProblemFindsThePlantedStationaryPoint) {
  // With activation dynamics over T = 10 ms, a(u) is nonlinear. Plant a stationary point:
  // pick x* = w and solve uᵢ = ∂aᵢ/∂u(uᵢ)·(Cᵀw)ᵢ per muscle (bisection), which makes
  // ∇(½cost) = u − diag(∂a/∂u)·Cᵀx vanish when d = C·a(u*) + w.
  std::mt19937 rng(3);
  const Eigen::MatrixXd C = Random(kDofs, kMuscles, &rng, 0.0, 1.0);
  const Eigen::VectorXd w = Random(kDofs, 1, &rng, 0.05, 0.4);
  const Eigen::VectorXd a0 = Random(kMuscles, 1, &rng, 0.02, 0.6);
  const Eigen::VectorXd c = C.transpose() * w;
  const ActivationDynamics dyn;
  Eigen::VectorXd u_star(kMuscles), a_star(kMuscles);
  for (int i = 0; i < kMuscles; ++i) {
    double lo = 0.02, hi = 1.0;
    auto h = [&](double u) { return u - ActivationAfterWindow(u, a0[i], 0.01, dyn).slope * c[i]; };
    ASSERT_LT(h(lo), 0);
    ASSERT_GT(h(hi), 0);
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (h(mid) < 0 ? lo : hi) = mid;
    }
    u_star[i] = 0.5 * (lo + hi);
    a_star[i] = ActivationAfterWindow(u_star[i], a0[i], 0.01, dyn).activation;
  }
  ASSERT_GT(u_star.minCoeff(), 0.02);
  StaticOptimizationProblem p = ProblemWithEliminatedForm(C, C * a_star + w, 0.010, &rng);
  p.activation = a0;
  StaticOptimizationOptions literal;
  literal.muscle_cost = MuscleCost::kExcitation;
  ASSERT_LT(StaticOptimizationKktResidual(p, u_star, literal), 1e-12);
  Eigen::VectorXd start = u_star;
  for (int i = 0; i < kMuscles; ++i) start[i] += 0.01 * ((i % 3) - 1);
  const StaticOptimizationResult r = SolveStaticOptimization(p, start, literal);
  EXPECT_TRUE(r.outcome.converged()) << r.outcome.message;
  EXPECT_LT((r.excitation - u_star).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((r.reserve_control - w).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT(r.constraint_residual, 1e-9);
  // From far away (all at the lower bound, or all at 1) the solver still ends on a KKT point
  // satisfying the equality; the problem is not convex (the activation map has a kink at
  // u = a(t)), so that point need not be u*, but it cannot be worse than a perturbed one.
  for (double s0 : {0.02, 1.0}) {
    const StaticOptimizationResult f =
        SolveStaticOptimization(p, Eigen::VectorXd::Constant(kMuscles, s0), literal);
    EXPECT_TRUE(f.outcome.converged()) << f.outcome.message;
    EXPECT_LT(f.kkt_residual, 1e-8);
    EXPECT_LT(f.constraint_residual, 1e-9);
    EXPECT_GE(f.excitation.minCoeff(), 0.02);
    EXPECT_LE(f.excitation.maxCoeff(), 1.0);
  }
  Eigen::VectorXd worse = r.excitation;
  worse[0] += 0.05;
  EXPECT_GT(StaticOptimizationKktResidual(p, worse, literal), 1e-3);
}

TEST(StaticOptimization, ActivationCostIsAnExactQpInThePredictedActivations) {
  // kActivation: ½‖a⁺‖² + ½‖d − C a⁺‖² over the box a⁺ ∈ [a(u_min), a(u_max)]. Plant the
  // optimum as before: a* = Π(Cᵀw) in that box, d = C a* + w; then u* = inverse map of a*.
  std::mt19937 rng(13);
  const Eigen::MatrixXd C = Random(kDofs, kMuscles, &rng, -1.0, 1.0);
  const Eigen::VectorXd a0 = Random(kMuscles, 1, &rng, 0.05, 0.5);
  Eigen::VectorXd w = Random(kDofs, 1, &rng, -1.0, 1.0);
  const ActivationDynamics dyn;
  Eigen::VectorXd lo(kMuscles), hi(kMuscles);
  for (int i = 0; i < kMuscles; ++i) {
    lo[i] = ActivationAfterWindow(0.02, a0[i], 0.01, dyn).activation;
    hi[i] = ActivationAfterWindow(1.0, a0[i], 0.01, dyn).activation;
  }
  w *= 0.6 / (C.transpose() * w).maxCoeff();
  const Eigen::VectorXd a_star = (C.transpose() * w).cwiseMax(lo).cwiseMin(hi);
  int active = 0;
  for (int i = 0; i < kMuscles; ++i) active += a_star[i] == lo[i] || a_star[i] == hi[i];
  ASSERT_GT(active, 0);
  ASSERT_LT(active, kMuscles);
  StaticOptimizationProblem p = ProblemWithEliminatedForm(C, C * a_star + w, 0.010, &rng);
  p.activation = a0;
  const StaticOptimizationResult r = SolveStaticOptimization(p, a0);
  EXPECT_TRUE(r.outcome.converged()) << r.outcome.message;
  EXPECT_LT((r.predicted_activation - a_star).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((r.reserve_control - w).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(r.kkt_residual, 1e-12);
  EXPECT_LE(r.subproblems, kMuscles + 1);
  // The excitations reproduce the activations through the window (and respect the box).
  for (int i = 0; i < kMuscles; ++i) {
    EXPECT_NEAR(ActivationAfterWindow(r.excitation[i], a0[i], 0.01, dyn).activation, a_star[i], 1e-13);
    EXPECT_GE(r.excitation[i], 0.02);
    EXPECT_LE(r.excitation[i], 1.0);
  }
}

TEST(StaticOptimization, ActivationChangeTermHasThePlantedOptimum) {
  // ½‖a⁺‖² + ½‖d − C a⁺‖² + ½w‖a⁺ − a(t)‖² is stationary where (1 + w)a⁺ − w·a(t) = Cᵀx,
  // x = d − C a⁺: plant x = v and a⁺* = (Cᵀv + w·a(t))/(1 + w) inside the box.
  std::mt19937 rng(17);
  const double w = 10;
  const Eigen::MatrixXd C = Random(kDofs, kMuscles, &rng, 0.0, 1.0);
  const Eigen::VectorXd v = Random(kDofs, 1, &rng, 0.0, 0.05);
  const Eigen::VectorXd a0 = Random(kMuscles, 1, &rng, 0.1, 0.3);
  const Eigen::VectorXd a_star = (C.transpose() * v + w * a0) / (1 + w);
  StaticOptimizationProblem p = ProblemWithEliminatedForm(C, C * a_star + v, 0.010, &rng);
  p.activation = a0;
  StaticOptimizationOptions o;
  o.activation_change_weight = w;
  for (int i = 0; i < kMuscles; ++i) {
    ASSERT_GT(a_star[i], ActivationAfterWindow(0.02, a0[i], 0.01, ActivationDynamics{}).activation);
    ASSERT_LT(a_star[i], ActivationAfterWindow(1.0, a0[i], 0.01, ActivationDynamics{}).activation);
  }
  const StaticOptimizationResult r = SolveStaticOptimization(p, a0, o);
  EXPECT_TRUE(r.outcome.converged()) << r.outcome.message;
  EXPECT_LT((r.predicted_activation - a_star).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((r.reserve_control - v).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(r.cost, a_star.squaredNorm() + v.squaredNorm() + w * (a_star - a0).squaredNorm(), 1e-12);
  // Without the term the optimum moves (to Cᵀv): the term is really in the problem.
  const StaticOptimizationResult plain = SolveStaticOptimization(p, a0);
  EXPECT_GT((plain.predicted_activation - a_star).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(StaticOptimization, WeakMusclesSaturateAndReservesTakeTheRest) {
  // One DoF, one muscle that can produce at most 1 rad/s² at u = 1: asking 3 rad/s² leaves
  // the rest to the reserve, which then costs much more than the muscle at its bound.
  StaticOptimizationProblem p;
  p.qddot_target = Eigen::VectorXd::Constant(1, 3.0);
  p.qddot_passive = Eigen::VectorXd::Zero(1);
  p.qddot_per_force = Eigen::MatrixXd::Constant(1, 1, 0.01);
  p.qddot_per_reserve = Eigen::MatrixXd::Constant(1, 1, 2.0);
  p.force_offset = Eigen::VectorXd::Zero(1);
  p.force_slope = Eigen::VectorXd::Constant(1, 100.0);
  p.activation = Eigen::VectorXd::Constant(1, 0.5);
  p.horizon = std::numeric_limits<double>::infinity();
  p.activation_dynamics.assign(1, ActivationDynamics{});
  p.reserve_optimal_torque = Eigen::VectorXd::Constant(1, 0.1);
  const StaticOptimizationResult r = SolveStaticOptimization(p, Eigen::VectorXd::Constant(1, 0.3));
  EXPECT_DOUBLE_EQ(r.excitation[0], 1.0);
  // q̈ = 0.01·100·1 + 2·0.1·x = 3 → x = 10, τ = 1 N·m.
  EXPECT_NEAR(r.reserve_control[0], 10.0, 1e-9);
  EXPECT_NEAR(r.reserve_torque[0], 1.0, 1e-10);
  EXPECT_LT(r.kkt_residual, 1e-12);
}

TEST(StaticOptimization, BadDataIsRejected) {
  std::mt19937 rng(5);
  StaticOptimizationProblem p = ProblemWithEliminatedForm(Random(kDofs, kMuscles, &rng, 0, 1),
                                                          Eigen::VectorXd::Zero(kDofs), 0.01, &rng);
  StaticOptimizationProblem nan = p;
  nan.qddot_target[2] = std::nan("");
  EXPECT_THROW(SolveStaticOptimization(nan, p.activation), InputError);
  StaticOptimizationProblem singular = p;
  singular.qddot_per_reserve.row(1).setZero();
  EXPECT_THROW(SolveStaticOptimization(singular, p.activation), NumericalError);
  StaticOptimizationOptions o;
  o.excitation_min = 0.5;
  o.excitation_max = 0.4;
  try {
    o.validate();
    ADD_FAILURE() << "accepted excitation_min > excitation_max";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "excitation_min");
    EXPECT_NE(std::string(e.what()).find("got 0.5"), std::string::npos) << e.what();
  }
}

// "Converged" means every subproblem converged (header), not only the last one. The planted
// case (found by a search over seeds and iteration limits): with max_iterations = 4 the first
// active-set subproblem stops at its limit and all 15 later ones converge, so the end point
// is a KKT point and only the count of stopped subproblems can tell.
TEST(StaticOptimization, ASubproblemStoppedByItsIterationLimitIsNotConvergence) {
  std::mt19937 rng(45);
  const Eigen::MatrixXd C = Random(kDofs, kMuscles, &rng, -1.0, 1.0);
  Eigen::VectorXd w = Random(kDofs, 1, &rng, -1.0, 1.0);
  w *= 1.5 / (C.transpose() * w).maxCoeff();
  const Eigen::VectorXd u_star = (C.transpose() * w).cwiseMax(0.02).cwiseMin(1.0);
  StaticOptimizationProblem p = ProblemWithEliminatedForm(C, C * u_star + w, 0.01, &rng);
  p.activation = Random(kMuscles, 1, &rng, 0.05, 0.5);
  const Eigen::VectorXd start = Eigen::VectorXd::Constant(kMuscles, 0.5);
  StaticOptimizationOptions tight;
  tight.max_iterations = 4;
  const StaticOptimizationResult r = SolveStaticOptimization(p, start, tight);
  EXPECT_EQ(r.unconverged_subproblems, 1);
  EXPECT_GT(r.subproblems, 2);
  EXPECT_LT(r.kkt_residual, 1e-8) << "the trap: the end point itself passes the KKT test";
  EXPECT_FALSE(r.outcome.converged()) << r.outcome.message;
  EXPECT_TRUE(r.outcome.IsSolutionUsable());
  EXPECT_NE(r.outcome.message.find("max_iterations 4"), std::string::npos) << r.outcome.message;
  // With the default limit every subproblem converges.
  const StaticOptimizationResult d = SolveStaticOptimization(p, start);
  EXPECT_EQ(d.unconverged_subproblems, 0);
  EXPECT_TRUE(d.outcome.converged()) << d.outcome.message;
}

// The header promises InputError for bad sizes (they are the caller's data), naming the field.
TEST(StaticOptimization, InconsistentSizesAreInputErrorsNamingTheField) {
  std::mt19937 rng(5);
  const StaticOptimizationProblem p = ProblemWithEliminatedForm(Random(kDofs, kMuscles, &rng, 0, 1),
                                                                Eigen::VectorXd::Zero(kDofs), 0.01, &rng);
  struct Case {
    const char* field;
    std::function<void(StaticOptimizationProblem&)> edit;
  };
  const std::vector<Case> cases = {
      {"qddot_passive", [](StaticOptimizationProblem& q) { q.qddot_passive.resize(kDofs - 1); }},
      {"qddot_per_force", [](StaticOptimizationProblem& q) { q.qddot_per_force.conservativeResize(kDofs, kMuscles - 1); }},
      {"qddot_per_reserve", [](StaticOptimizationProblem& q) { q.qddot_per_reserve.conservativeResize(kDofs - 1, kDofs); }},
      {"force_offset", [](StaticOptimizationProblem& q) { q.force_offset.resize(kMuscles + 1); }},
      {"activation", [](StaticOptimizationProblem& q) { q.activation.resize(3); }},
      {"activation_dynamics", [](StaticOptimizationProblem& q) { q.activation_dynamics.pop_back(); }},
      {"reserve_optimal_torque", [](StaticOptimizationProblem& q) { q.reserve_optimal_torque.resize(2); }},
  };
  for (const Case& c : cases) {
    StaticOptimizationProblem bad = p;
    c.edit(bad);
    try {
      SolveStaticOptimization(bad, p.activation);
      ADD_FAILURE() << c.field << ": accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), c.field) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << c.field << ": not an InputError: " << e.what();
    }
  }
  try {
    SolveStaticOptimization(p, Eigen::VectorXd::Constant(kMuscles - 2, 0.1));
    ADD_FAILURE() << "accepted a warm start of the wrong size";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "warm_start") << e.what();
  }
}

}  // namespace
}  // namespace msk
