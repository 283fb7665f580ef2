// The arm's state equations as a StiffOdeSystem (arm_esdirk.h), with a
// Jacobian that uses the model's structure (docs/model.md §6).
//
// State y [n = 10 + 2m], m muscles:
//   y = [q (5) [rad] | u = q̇ (5) [rad/s] | z (2m): a_1..a_m [-], l_1..l_m [m]]
// (z in Simbody's order: the muscle element's activations, then fiber lengths).
//   f(y) = [q̇ | u̇ = M⁻¹(τ_applied − c) | ȧ_i = ActivationDerivative(u_i, a_i) |
//           l̇_i = v_m(a_i, l_i, l_mt,i(q))]                          (docs/method.md Eq. 1–6)
// Excitations and reserve torques are discrete variables of the State,
// constant between edits.
//
// Structured Jacobian J = ∂f/∂y (kStructured):
//   * the 10 mechanical columns (q, u) by forward differences of the whole
//     right-hand side (one realisation each);
//   * the 2m muscle columns in closed form from the model's structure: a
//     muscle's (a_i, l_i) enter only its own ȧ_i, l̇_i and its tendon force
//     F_t,i, and u̇ is affine in the generalised forces, so
//       ∂u̇/∂z_i = M⁻¹ Rᵀ e_i ∂F_t,i/∂z_i   (R [m × 5] = moment arms, virtual work),
//     ∂q̇/∂z = 0, ∂ż_j/∂z_i = 0 for j ≠ i; the scalar derivatives ∂ȧ_i/∂a_i,
//     ∂l̇_i/∂(a_i, l_i), ∂F_t,i/∂(a_i, l_i) by forward differences of the muscle
//     functions alone (thelen_muscle.h).
//   Cost ≈ 12 realisations instead of 42 (kFiniteDifference: every column by
//   forward differences; kept as the oracle of the test).
#pragma once

#include "pipeline/model/simbody_guard.h"

#include <Eigen/Core>

#include "pipeline/model/arm.h"
#include "pipeline/model/arm_esdirk.h"

namespace msk {

class ArmOde : public StiffOdeSystem {
 public:
  enum class JacobianMode { kStructured, kFiniteDifference };
  // Works on a copy of `initial` (excitations, reserves and all other
  // discrete variables come from it).
  ArmOde(const Arm& arm, const SimTK::State& initial, JacobianMode mode = JacobianMode::kStructured);

  int size() const override { return n_; }
  void Derivative(double t, const Eigen::VectorXd& y, Eigen::VectorXd* f) override;
  void Jacobian(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& f, Eigen::MatrixXd* J) override;

  // y of a state, and a state set to y (time t) and realised to Acceleration.
  Eigen::VectorXd Pack(const SimTK::State& s) const;
  void Unpack(const Eigen::VectorXd& y, SimTK::State* s) const;
  // The working state: holds the discrete variables; after EnsureAt(t, y) it
  // is at (t, y), realised to Acceleration.
  SimTK::State& state() { return state_; }
  const SimTK::State& state() const { return state_; }
  void EnsureAt(double t, const Eigen::VectorXd& y);
  // Call after the working state was edited from outside.
  void Invalidate() { valid_ = false; }

  // Absolute tolerances for relative accuracy `accuracy`: accuracy × scale
  // with scales kPositionScale (q), kSpeedScale (u), 1 (a) and l_opt,i (l_i).
  Eigen::VectorXd Tolerances(double accuracy) const;
  static constexpr double kPositionScale = 1.0;  // [rad]
  // [rad/s]: the task's speeds, not 1 rad/s. In contact the peg creeps at
  // ~0.5 mm/s (u ~ 1e-3 rad/s) and lands at <= ~20 mm/s (~0.05 rad/s at the
  // 0.4 m lever); with a 1 rad/s scale the velocity tolerance at accuracy
  // 1e-4 was 10 % of the creep speed and the peg pose was 2–4 µm off a 1e-9
  // reference after 0.5 s of landing on the top face or of random
  // excitations; with 0.05 rad/s, 0.25–0.43 µm (docs/model.md §6). The
  // position and muscle scales matter far less (measured).
  static constexpr double kSpeedScale = 0.05;

  const Arm& arm() const { return arm_; }
  long realizations() const { return realizations_; }

 private:
  void Realize(double t, const Eigen::VectorXd& y);
  void Read(Eigen::VectorXd* f) const;

  const Arm& arm_;
  JacobianMode mode_;
  SimTK::State state_;
  int n_ = 0, m_ = 0;
  bool valid_ = false;  // state_ holds (t_, y_) realised to Acceleration
  double t_ = 0;
  Eigen::VectorXd y_;
  long realizations_ = 0;
};

}  // namespace msk
