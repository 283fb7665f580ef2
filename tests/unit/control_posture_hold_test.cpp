// Oracle tests of msk::PostureHold (pipeline/control/posture_hold.h) on the shipped arm.
// The oracle is statics computed from the arm's own moment arms and tendon forces at fibre
// equilibrium (Arm::MomentArms, Arm::TendonForces), not from the hold's linearised plant:
// the muscle torques τ(u) = R(q)ᵀ F(u) map to a wrench (f, m) at the peg's bottom-face centre
// through J₅ᵀ (f, m) = τ, J₅ = ∂(x, y, z, θx, θy)/∂q.
//   * The press: the hold leaves F_p of the arm's weight to the hole, so its torques differ
//     from the press-free hold's by −J_pᵀ (0, 0, F_p).
//   * Pivot::kPegTip: with a command du on top of u0, τ(u0 + du) − τ(u0 of the kWrist hold)
//     carries no horizontal force at the tip; with kWrist it carries the command's own.
//   * The damping: at q = q_ref, moving, the hold's excitations give the contact-free arm
//     q̈ = −K_v q̇, computed by Arm::Accelerations (all forces: gravity, Coriolis, joint
//     damping, tendon forces at fibre equilibrium) and not by the hold's linearised plant.
#include "pipeline/control/posture_hold.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include "pipeline/model/arm.h"

namespace msk {
namespace {

const ModelSpec& Spec() {
  static const ModelSpec spec = LoadModelSpec(DefaultModelPath());
  return spec;
}

// The arm at (q, q̇) with excitation = activation = u and its fibres in equilibrium.
SimTK::State MuscleState(const Arm& arm, const Vector5d& q, const Vector5d& qdot, const Eigen::VectorXd& u) {
  SimTK::State s = arm.DefaultState();
  arm.SetQ(s, q);
  arm.SetQDot(s, qdot);
  arm.SetActivations(s, u);
  arm.SetExcitations(s, u);
  EXPECT_EQ(arm.EquilibrateMuscles(s), 0);
  return s;
}

struct Statics {
  Eigen::Matrix<double, 5, 5> J5;  // rows x, y, z, θx, θy of PegPoseJacobian
  Eigen::MatrixXd R;               // moment arms [n_muscles × 5]
  const Arm* arm;
  Vector5d q;
  // Muscle torques at excitation = activation = u, fibres in equilibrium, q̇ = 0.
  Vector5d Torque(const Eigen::VectorXd& u) const {
    return R.transpose() * arm->TendonForces(MuscleState(*arm, q, Vector5d::Zero(), u));
  }
  // The tip wrench (f, m) of joint torques τ.
  Eigen::Matrix<double, 5, 1> Wrench(const Vector5d& tau) const { return J5.transpose().fullPivLu().solve(tau); }
};

Statics At(const Arm& arm, const Vector5d& q) {
  Statics st;
  st.arm = &arm;
  st.q = q;
  SimTK::State s = arm.DefaultState();
  arm.SetQ(s, q);
  arm.SetQDot(s, Vector5d::Zero());
  st.J5 = arm.PegPoseJacobian(s).topRows<5>();
  st.R = arm.MomentArms(s);
  return st;
}

PostureHoldOptions Options(PostureHoldOptions::Pivot pivot) {
  PostureHoldOptions o;
  o.stiffness = 0;
  o.damping = 0;
  o.iterations = 4;  // fibre equilibrium ↔ optimisation to convergence
  o.pivot = pivot;
  return o;
}

Vector5d StartPosture() {
  Vector5d q;
  for (int k = 0; k < 5; ++k) q[k] = Spec().insertion_posture[k];
  return q;
}

int Muscle(const Arm& arm, const std::string& name) {
  const auto names = arm.muscle_names();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  ADD_FAILURE() << "no muscle " << name;
  return 0;
}

TEST(PostureHold, PressIsTheVerticalForceLeftToTheHole) {
  const Arm arm(Spec());
  const Statics st = At(arm, StartPosture());
  PostureHold hold(Spec(), Options(PostureHoldOptions::Pivot::kWrist));
  const Eigen::VectorXd warm = Eigen::VectorXd::Constant(arm.num_muscles(), 0.05);
  const Eigen::VectorXd u_free = hold.Solve(st.q, Vector5d::Zero(), st.q, warm, 0.0);
  const Eigen::VectorXd u_press = hold.Solve(st.q, Vector5d::Zero(), st.q, u_free, 5.0);
  ASSERT_LT(hold.residual_torque().norm(), 1e-3) << "the hold needs reserves here: not a muscle solution";
  const Eigen::Matrix<double, 5, 1> w = st.Wrench(st.Torque(u_press) - st.Torque(u_free));
  // The muscles hold 5 N less of the weight: at the tip they push down with 5 N.
  EXPECT_NEAR(w[2], -5.0, 0.05);
  EXPECT_NEAR(w[0], 0.0, 0.05);
  EXPECT_NEAR(w[1], 0.0, 0.05);
}

TEST(PostureHold, PegTipPivotCancelsTheCommandsHorizontalTipForce) {
  const Arm arm(Spec());
  const Statics st = At(arm, StartPosture());
  const int nm = arm.num_muscles();
  const Eigen::VectorXd warm = Eigen::VectorXd::Constant(nm, 0.05);
  const double press = 2.0;
  PostureHold wrist(Spec(), Options(PostureHoldOptions::Pivot::kWrist));
  const Eigen::VectorXd u0 = wrist.Solve(st.q, Vector5d::Zero(), st.q, warm, press);
  ASSERT_LT(wrist.residual_torque().norm(), 1e-3);
  // A wrist command: radial extensor and flexor up (the synergies' main muscles), the ulnar
  // extensor down to its floor.
  Eigen::VectorXd du = Eigen::VectorXd::Zero(nm);
  du[Muscle(arm, "ECRL")] = 0.15;
  du[Muscle(arm, "FCR")] = 0.10;
  du[Muscle(arm, "ECU")] = 0.02 - u0[Muscle(arm, "ECU")];
  const Eigen::Matrix<double, 5, 1> w_command = st.Wrench(st.Torque(u0 + du) - st.Torque(u0));
  const double f_command = w_command.head<2>().norm();
  ASSERT_GT(f_command, 0.5) << "the command pushes the tip sideways by less than 0.5 N: nothing to cancel";

  PostureHold tip(Spec(), Options(PostureHoldOptions::Pivot::kPegTip));
  Eigen::VectorXd u0_tip = u0;
  for (int pass = 0; pass < 3; ++pass) u0_tip = tip.Solve(st.q, Vector5d::Zero(), st.q, u0_tip, press, du);
  ASSERT_LT(tip.residual_torque().norm(), 1e-3);
  const Eigen::Matrix<double, 5, 1> w = st.Wrench(st.Torque(u0_tip + du) - st.Torque(u0));
  EXPECT_LT(w.head<2>().norm(), 0.02 * f_command) << "horizontal tip force " << w.head<2>().transpose()
                                                  << " N against the command's " << w_command.head<2>().transpose();
  // The vertical force and the moments are the command's: only the horizontal force changed.
  EXPECT_NEAR(w[2], w_command[2], 0.02 * w_command.norm());
  EXPECT_NEAR(w[3], w_command[3], 0.02 * w_command.tail<2>().norm());
  EXPECT_NEAR(w[4], w_command[4], 0.02 * w_command.tail<2>().norm());
}

// The hold brakes a moving arm at q̈ = −K_v q̇: a hand swinging at ≈ 60°/s, as when a jam of
// the peg releases (docs/trials.md §2, §5.2), at paper.json's K_v = 60 s⁻¹, ci.json's 30 s⁻¹
// and the earlier 3 s⁻¹. The muscles must deliver it without reserves, or the damping is only
// nominal.
TEST(PostureHold, DampingBrakesAMovingArmAtMinusKvTimesItsVelocity) {
  ArmOptions contact_free;
  contact_free.contact = false;
  const Arm arm(Spec(), contact_free);
  const Vector5d q = StartPosture();
  Vector5d qdot;
  qdot << 0.1, -0.2, 0.5, 1.0, -1.0;  // rad/s, in coordinate order: the wrist at ≈ 60°/s
  const std::vector<std::string> names = arm.coordinate_names();
  for (const double kv : {3.0, 30.0, 60.0}) {
    PostureHoldOptions o = Options(PostureHoldOptions::Pivot::kWrist);
    o.damping = kv;
    PostureHold hold(Spec(), o);
    Eigen::VectorXd u = Eigen::VectorXd::Constant(arm.num_muscles(), 0.05);
    for (int pass = 0; pass < 3; ++pass) u = hold.Solve(q, qdot, q, u, 0.0);
    ASSERT_LT(hold.residual_torque().norm(), 1e-3) << "K_v " << kv << ": the muscles cannot brake it";
    const Vector5d qddot = arm.Accelerations(MuscleState(arm, q, qdot, u));
    // 2 % of the braking, plus 0.2 rad/s²: the hold's plant takes the tendon forces at the
    // fibre equilibrium of its warm start, and at 1 rad/s the arm's differ from them by
    // ≈ 0.1–0.16 rad/s² at the wrist at either K_v (measured).
    // Without the damping term the error would be K_v·|q̇|, 3–30 rad/s² here.
    for (int k = 0; k < 5; ++k)
      EXPECT_NEAR(qddot[k], -kv * qdot[k], 0.02 * kv * qdot.cwiseAbs().maxCoeff() + 0.2)
          << "K_v " << kv << ", " << names[static_cast<size_t>(k)];
  }
}

}  // namespace
}  // namespace msk
