// CMC on the real Simbody arm (msk::Arm through ArmPlant): oracle tests.
#include "pipeline/model/simbody_guard.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/control/arm_plant.h"
#include "pipeline/control/cmc.h"
#include "pipeline/control/experiment_options.h"
#include "pipeline/control/movement_plan.h"
#include "pipeline/core/experiment.h"
#include "pipeline/core/units.h"
#include "pipeline/kinematics/arm_kinematics.h"
#include "pipeline/model/arm.h"
#include "pipeline/model/thelen_muscle.h"
#include "tests/common/paper_experiment.h"

namespace msk {
namespace {

using testing::PaperExperiment;

ArmOptions NoContact() {
  ArmOptions o;
  o.contact = false;
  return o;
}

// The movements of paper.json on `arm`, with the basic movements shortened to `duration`.
MovementSet Movements(const Arm& arm, double duration) {
  ArmPoseKinematics kin(arm);
  MovementPlanOptions o = MovementPlanOptionsFrom(PaperExperiment(), arm.geometry().peg_radius);
  o.theta_x.duration = o.theta_y.duration = duration;
  return PlanMovements(kin, o, IkOptionsFrom(PaperExperiment()), arm.q(arm.DefaultState()));
}

JointTrajectory Trajectory(const Movement& m) {
  return JointTrajectory{m.targets.dt, m.solution.q, m.solution.qdot, m.solution.qddot};
}

CmcOptions Options() {
  CmcOptions o = CmcOptionsFrom(PaperExperiment());
  o.reserve_optimal_torque = 0.05;  // docs/cmc.md: the paper.json value 1.0 fails the reserve criterion
  return o;
}

// Holding q still without joint springs, damping and contact needs τ = ∂V/∂q, V the
// gravitational potential (central differences of the energy at q̇ = 0: an oracle independent
// of the M⁻¹ route CMC uses). Returns that torque at the paper's initial posture.
Eigen::VectorXd GravityHoldingTorque(const Arm& arm, const Eigen::VectorXd& q) {
  SimTK::State s = arm.DefaultState();
  Eigen::VectorXd tau(5);
  const double h = 1e-6;
  for (int i = 0; i < 5; ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    arm.SetQ(s, qp);
    const double vp = arm.MechanicalEnergy(s);
    arm.SetQ(s, qm);
    const double vm = arm.MechanicalEnergy(s);
    tau[i] = (vp - vm) / (2 * h);
  }
  return tau;
}

const Arm& GravityOnlyArm() {
  static const Arm arm = [] {
    ArmOptions ao = NoContact();
    ao.joint_limits = false;
    ao.joint_damping = false;
    return Arm(LoadModelSpec(DefaultModelPath()), ao);
  }();
  return arm;
}

CmcResult Hold(const Arm& arm, const Eigen::VectorXd& q, const CmcOptions& options) {
  const int n = 31;  // 0.3 s
  JointTrajectory hold{0.01, q.transpose().replicate(n, 1), Eigen::MatrixXd::Zero(n, 5), Eigen::MatrixXd::Zero(n, 5)};
  ArmPlant plant(arm);
  return RunCmc(plant, hold, options);
}

TEST(CmcArm, StaticPostureAgainstGravityNeedsTheAnalyticNetTorque) {
  const Arm& arm = GravityOnlyArm();
  const Eigen::VectorXd q = Movements(arm, 1.0).initial_q;
  const Eigen::VectorXd expected = GravityHoldingTorque(arm, q);
  // The classic model (frozen fiber state, map at t, Eq. 16 alone): an exact static
  // equilibrium, so the net torque is the analytic one at every sample.
  CmcOptions classic = Options();
  classic.force_model = ForceModel::kFrozen;
  classic.state_prediction = false;
  classic.optimizer.activation_change_weight = 0;
  const CmcResult r = Hold(arm, q, classic);
  for (int k = 0; k < r.t.size(); ++k)
    for (int i = 0; i < 5; ++i)
      EXPECT_NEAR(r.net_torque(k, i), expected[i], 1e-5 + 1e-5 * std::abs(expected[i]))
          << r.coordinate_names[i] << " at sample " << k;
  EXPECT_LT(r.tracking_error.cwiseAbs().maxCoeff(), 1e-5);
  // Carried by the muscles: the reserves stay below 1 % of the net torque.
  for (int i = 0; i < 5; ++i) EXPECT_LT(r.summary.peak_reserve[i], 0.01 * std::abs(expected[i]) + 1e-6);
}

TEST(CmcArm, StaticPostureWithTheDefaultModelJittersAboutTheAnalyticNetTorque) {
  // The default (window-integrated forces, activation-change penalty) predicts the tendon's
  // lag; holding still, its one-window-ahead inversion leaves a small ripple (docs/cmc.md):
  // measured ≤ 1.6e-3 N·m per sample, ≤ 2e-4 N·m on average, < 6e-4 rad tracking error.
  const Arm& arm = GravityOnlyArm();
  const Eigen::VectorXd q = Movements(arm, 1.0).initial_q;
  const Eigen::VectorXd expected = GravityHoldingTorque(arm, q);
  const CmcResult r = Hold(arm, q, Options());
  const Eigen::VectorXd mean = r.net_torque.colwise().mean().transpose();
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(mean[i], expected[i], 5e-4) << r.coordinate_names[i];
    for (int k = 0; k < r.t.size(); ++k)
      EXPECT_NEAR(r.net_torque(k, i), expected[i], 3e-3) << r.coordinate_names[i] << " at sample " << k;
  }
  EXPECT_LT(r.tracking_error.cwiseAbs().maxCoeff(), 1e-3);
}

TEST(CmcArm, ForwardSimulationOfTheRecordedExcitationsReproducesTheRecordedActivations) {
  const Arm arm(LoadModelSpec(DefaultModelPath()), NoContact());
  const MovementSet set = Movements(arm, 1.0);
  const JointTrajectory m = Trajectory(set.movements[1]);  // theta_x, 1 s
  ArmPlant plant(arm);
  const CmcResult r = RunCmc(plant, m, Options());
  const int n = m.num_samples();
  // (a) The real model replayed from the recorded initial state with the recorded U and
  // reserve torques: the same activations and joint angles.
  ArmPlant replay(arm);
  replay.Reset(0, r.q.row(0).transpose(), r.qdot.row(0).transpose(), r.activation.col(0));
  double worst_a = 0, worst_q = 0;
  for (int k = 0; k + 1 < n; ++k) {
    replay.Advance(r.excitation.col(k), r.reserve_torque.row(k).transpose(), m.dt);
    worst_a = std::max(worst_a, (replay.activation() - r.activation.col(k + 1)).cwiseAbs().maxCoeff());
    worst_q = std::max(worst_q, (replay.q() - r.q.row(k + 1).transpose()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_a, 1e-12);
  EXPECT_LT(worst_q, 1e-12);
  // (b) Eq. 1–2 integrated on their own (thelen_muscle.h, RK4 in 0.1 ms steps) from the
  // recorded U: the activations the arm's integrator produced, to its accuracy.
  Eigen::VectorXd a = r.activation.col(0);
  const int sub = 100;
  const double h = m.dt / sub;
  double worst = 0;
  for (int k = 0; k + 1 < n; ++k) {
    for (int i = 0; i < a.size(); ++i) {
      const ThelenParameters& p = arm.muscle_parameters()[i];
      const double u = r.excitation(i, k);
      for (int j = 0; j < sub; ++j) {
        const double k1 = ActivationDerivative(u, a[i], p);
        const double k2 = ActivationDerivative(u, a[i] + 0.5 * h * k1, p);
        const double k3 = ActivationDerivative(u, a[i] + 0.5 * h * k2, p);
        const double k4 = ActivationDerivative(u, a[i] + h * k3, p);
        a[i] += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
    }
    worst = std::max(worst, (a - r.activation.col(k + 1)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(CmcArm, TracksTheApproachAndAShortBasicMovementWithinTheCriteria) {
  const Arm arm(LoadModelSpec(DefaultModelPath()), NoContact());
  const MovementSet set = Movements(arm, 2.0);
  for (int which : {0, 2}) {  // approach (1.2 s), theta_y in 2 s (twice the paper's speed)
    const Movement& mv = set.movements[which];
    ArmPlant plant(arm);
    const CmcResult r = RunCmc(plant, Trajectory(mv), Options());
    for (const std::string& f : CheckCmcCriteria(r)) ADD_FAILURE() << mv.name << ": " << f;
    EXPECT_EQ(r.summary.nonconverged_windows, 0) << mv.name;
    EXPECT_GE(r.summary.min_excitation, 0.02 - 1e-12);
    EXPECT_LE(r.summary.max_excitation, 1.0 + 1e-12);
    // Determinism: the same inputs give bit-identical results.
    if (which == 0) {
      ArmPlant again(arm);
      const CmcResult r2 = RunCmc(again, Trajectory(mv), Options());
      EXPECT_EQ(r.excitation, r2.excitation);
      EXPECT_EQ(r.activation, r2.activation);
    }
  }
}

}  // namespace
}  // namespace msk
