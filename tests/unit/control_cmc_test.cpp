#include "pipeline/control/cmc.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/control/analytic_plant.h"
#include "pipeline/control/minimum_jerk.h"
#include "pipeline/core/error.h"
#include "pipeline/model/thelen_muscle.h"

namespace msk {
namespace {

JointTrajectory Hold(const Eigen::VectorXd& q, int n, double h) {
  JointTrajectory m;
  m.dt = h;
  m.q = q.transpose().replicate(n, 1);
  m.qdot = Eigen::MatrixXd::Zero(n, q.size());
  m.qddot = Eigen::MatrixXd::Zero(n, q.size());
  return m;
}

// Every DoF moves by a minimum-jerk swing (Eq. 13–14), sampled analytically.
JointTrajectory Swing(const Eigen::VectorXd& q0, const Eigen::VectorXd& amplitude, double duration, double h) {
  const int n = static_cast<int>(std::round(duration / h)) + 1;
  JointTrajectory m = Hold(q0, n, h);
  for (int i = 0; i < q0.size(); ++i) {
    const RestToRestPath p = MakeBasicProfile(BasicProfile::kSwing, amplitude[i], duration);
    for (int k = 0; k < n; ++k) {
      const ProfileSample s = p.Evaluate(k * h);
      m.q(k, i) += s.position;
      m.qdot(k, i) = s.velocity;
      m.qddot(k, i) = s.acceleration;
    }
  }
  return m;
}

const Eigen::VectorXd kPosture = (Eigen::VectorXd(5) << 0.2, 0.6, -0.1, 0.15, -0.2).finished();

TEST(Cmc, StaticPostureNeedsTheAnalyticGravityTorque) {
  AnalyticPlant plant(ArmLikeAnalyticPlantSpec());
  const CmcResult r = RunCmc(plant, Hold(kPosture, 101, 0.005));
  const Eigen::VectorXd expected = plant.spec().gravity_torque.cwiseProduct(kPosture.array().sin().matrix());
  for (int k = 0; k < 101; ++k) {
    EXPECT_LT((r.net_torque.row(k).transpose() - expected).cwiseAbs().maxCoeff(), 1e-6) << k;
    EXPECT_LT(r.tracking_error.row(k).cwiseAbs().maxCoeff(), 1e-8) << k;
  }
  // Held by muscles, not by the (heavily penalised) reserves.
  EXPECT_LT(r.summary.peak_reserve.maxCoeff(), 0.01 * expected.cwiseAbs().minCoeff());
  EXPECT_TRUE(CheckCmcCriteria(r).empty());
}

TEST(Cmc, TracksAMinimumJerkSwingWithinTheCriteria) {
  AnalyticPlant plant(ArmLikeAnalyticPlantSpec());
  const Eigen::VectorXd amp = (Eigen::VectorXd(5) << 0.05, 0.1, 0.2, 0.15, 0.2).finished();
  const CmcResult r = RunCmc(plant, Swing(kPosture, amp, 2.0, 0.005));
  const std::vector<std::string> failures = CheckCmcCriteria(r);
  for (const std::string& f : failures) ADD_FAILURE() << f;
  EXPECT_EQ(r.summary.nonconverged_windows, 0);
  EXPECT_GE(r.excitation.minCoeff(), 0.02);
  EXPECT_LE(r.excitation.maxCoeff(), 1.0);
}

TEST(Cmc, ActivationCostHoldsAPostureWithConstantActivations) {
  // With the QP in a(t+T) the static optimum is a⁺ = a(t): the posture is held with constant
  // activations and u = a. The literal Σu² (kExcitation) cannot: its optimum is never at
  // u = a(t) (the activation map's kink), so activations keep moving (docs/cmc.md).
  AnalyticPlant plant(ArmLikeAnalyticPlantSpec());
  const CmcResult r = RunCmc(plant, Hold(kPosture, 51, 0.01));
  const Eigen::MatrixXd du = r.excitation.rightCols(50) - r.excitation.leftCols(50);
  EXPECT_LT(du.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((r.excitation - r.activation).cwiseAbs().maxCoeff(), 1e-9);
  CmcOptions literal;
  literal.optimizer.muscle_cost = MuscleCost::kExcitation;
  AnalyticPlant plant2(ArmLikeAnalyticPlantSpec());
  const CmcResult l = RunCmc(plant2, Hold(kPosture, 51, 0.01), literal);
  EXPECT_GT((l.excitation - l.activation).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(Cmc, ReplayingTheRecordedExcitationsReproducesTheRecordedActivations) {
  AnalyticPlant plant(ArmLikeAnalyticPlantSpec());
  const Eigen::VectorXd amp = Eigen::VectorXd::Constant(5, 0.1);
  const JointTrajectory m = Swing(kPosture, amp, 1.0, 0.01);
  const CmcResult r = RunCmc(plant, m);
  const int n = m.num_samples();
  // (a) the plant itself, replayed from the recorded initial state: identical trajectory.
  AnalyticPlant replay(ArmLikeAnalyticPlantSpec());
  replay.Reset(0, m.q.row(0).transpose(), m.qdot.row(0).transpose(), r.activation.col(0));
  for (int k = 0; k + 1 < n; ++k) {
    replay.Advance(r.excitation.col(k), r.reserve_torque.row(k).transpose(), m.dt);
    EXPECT_EQ((replay.activation() - r.activation.col(k + 1)).cwiseAbs().maxCoeff(), 0.0) << k;
    EXPECT_EQ((replay.q() - r.q.row(k + 1).transpose()).cwiseAbs().maxCoeff(), 0.0) << k;
  }
  // (b) an independent integration of Eq. 1–2 (thelen_muscle.h, RK4) from the recorded U.
  ThelenParameters p;
  Eigen::VectorXd a = r.activation.col(0);
  const int sub = 200;
  const double h = m.dt / sub;
  for (int k = 0; k + 1 < n; ++k) {
    for (int i = 0; i < a.size(); ++i) {
      const double u = r.excitation(i, k);
      for (int s = 0; s < sub; ++s) {
        const double k1 = ActivationDerivative(u, a[i], p);
        const double k2 = ActivationDerivative(u, a[i] + 0.5 * h * k1, p);
        const double k3 = ActivationDerivative(u, a[i] + 0.5 * h * k2, p);
        const double k4 = ActivationDerivative(u, a[i] + h * k3, p);
        a[i] += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
    }
    EXPECT_LT((a - r.activation.col(k + 1)).cwiseAbs().maxCoeff(), 1e-9) << k;
  }
}

TEST(Cmc, IsDeterministic) {
  const JointTrajectory m = Swing(kPosture, Eigen::VectorXd::Constant(5, 0.1), 0.5, 0.01);
  AnalyticPlant p1(ArmLikeAnalyticPlantSpec()), p2(ArmLikeAnalyticPlantSpec());
  const CmcResult a = RunCmc(p1, m), b = RunCmc(p2, m);
  EXPECT_EQ(a.excitation, b.excitation);
  EXPECT_EQ(a.activation, b.activation);
  EXPECT_EQ(a.q, b.q);
}

TEST(Cmc, WeakMusclesMakeAnInfeasibleWindow) {
  AnalyticPlantSpec spec = ArmLikeAnalyticPlantSpec();
  spec.max_force *= 0.001;  // cannot hold the arm against gravity
  AnalyticPlant plant(spec);
  CmcOptions o;
  o.max_reserve_torque = 0.1;
  try {
    RunCmc(plant, Hold(kPosture, 20, 0.01), o);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("infeasible window"), std::string::npos) << e.what();
  }
}

TEST(Cmc, BadTrajectoryIsInputError) {
  AnalyticPlant plant(ArmLikeAnalyticPlantSpec());
  JointTrajectory m = Hold(kPosture, 20, 0.01);
  m.q(5, 2) = std::nan("");
  try {
    RunCmc(plant, m);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "q_d[5][2]");
  }
  m = Hold(kPosture, 20, 0.01);
  m.qddot = Eigen::MatrixXd::Zero(20, 4);
  EXPECT_THROW(RunCmc(plant, m), InputError);
  CmcOptions o;
  o.window = 0;
  EXPECT_THROW(RunCmc(plant, Hold(kPosture, 20, 0.01), o), InputError);
}

}  // namespace
}  // namespace msk
