// The tonic part u0 of the excitations: the least activation that holds the arm's posture
// against gravity (and its own passive forces) while pressing the peg onto the hole — the
// "activation that holds the posture" of docs/trials.md §2, recomputed by the controller at
// every tick. Static optimisation (Eq. 16–17 with T = ∞, static_optimization.h):
//   min Σ a²  s.t.  q̈(q, q̇; a) = q̈*,   q̈* = −K_p (q − q_ref) − K_v q̇,   a = u ∈ [u_L, u_U],
// with q̈(q, q̇; a) = q̈₀ + B_m (F_offset + F_slope ⊙ a) + B_r Jᵀ f_press: the accelerations of
// the contact-free arm with the tendon forces of the equilibrium model at (q, q̇) (fibers in
// equilibrium at the warm-start activation) and an upward force f_press = (0, 0, F_p) at the
// peg's bottom-face centre (J = ∂p/∂q of that point in the hole frame). So the muscles hold
// everything but F_p of the arm's weight: in free space the arm accelerates down, on the hole
// it is held when the hole pushes back with F_p (the ARIE "keep moving down" of stages 2 and
// 4). The contact force itself is never compensated (the hold's arm has no contact), so the
// environment's reaction is left to move the peg, which is what makes x and y "relaxed".
// K_p, K_v: a weak joint-space impedance towards q_ref [1/s², 1/s] that gives the otherwise
// neutral posture (gravity compensated exactly) a little stability; the orientation is the
// synergies' job. Muscles listed as unavailable (dysfunctional) keep u_L: the hold re-routes
// the tonic load to the others.
// Reserves: the optimiser's reserve torques (optimal torque T_o) are not applied; they are
// reported as the torque the muscles could not deliver.
// Units: rad, s, N, N m. One PostureHold per thread (it owns a contact-free Arm).
#pragma once

#include <Eigen/Core>

#include <memory>
#include <vector>

#include "pipeline/model/model_spec.h"

namespace msk {

using Vector5d = Eigen::Matrix<double, 5, 1>;

struct PostureHoldOptions {
  double press_force = 2.0;             // F_p [N] (≥ 0)
  double stiffness = 2.0;               // K_p [1/s²] (≥ 0)
  double damping = 3.0;                 // K_v [1/s] (≥ 0)
  double excitation_min = 0.02;         // u_L
  double excitation_max = 1.0;          // u_U
  double reserve_optimal_torque = 0.05; // T_o [N m]
  int iterations = 1;                   // fiber-equilibrium ↔ optimisation passes per Solve
  // Where the orientation command turns the peg (docs/trials.md §2): kWrist = the command's
  // muscles act alone (their tendon forces turn the hand about the wrist, and the peg's
  // bottom-face centre is pushed sideways with it); kPegTip = the hold also cancels the
  // horizontal force that the command exerts at the bottom-face centre, so the command turns
  // the peg about its tip — the remote-centre compliance of assembly robots (Whitney).
  enum class Pivot { kWrist, kPegTip } pivot = Pivot::kWrist;
  void validate() const;                // InputError naming the field
};

class PostureHold {
 public:
  // unavailable: one flag per muscle (empty = all available).
  PostureHold(const ModelSpec& spec, const PostureHoldOptions& options, std::vector<bool> unavailable = {});
  ~PostureHold();
  PostureHold(const PostureHold&) = delete;
  PostureHold& operator=(const PostureHold&) = delete;

  // u0 [n_muscles] at (q, q̇) with reference posture q_ref; warm [n_muscles] seeds the fiber
  // equilibrium and the optimiser (the previous tick's u0).
  Eigen::VectorXd Solve(const Vector5d& q, const Vector5d& qdot, const Vector5d& q_ref, const Eigen::VectorXd& warm);
  // The same with another press force F_p [N] than the options' (the ARIE stages press differently).
  Eigen::VectorXd Solve(const Vector5d& q, const Vector5d& qdot, const Vector5d& q_ref, const Eigen::VectorXd& warm,
                        double press_force);
  // The same with the orientation command's excitation increment du [n_muscles] (the
  // controller adds it to u0). With Pivot::kPegTip the hold's arm also carries the horizontal
  // part of the command's tip force, f_xy = [J₅⁻ᵀ M B_m (F_slope ⊙ du)]_{x,y}, next to the
  // press (J₅ = ∂(x, y, z, θx, θy)/∂q of the bottom-face centre, M = B_r⁻¹), so the real arm
  // applies −f_xy there and u0 + du exerts no horizontal force at the tip; kWrist ignores du.
  Eigen::VectorXd Solve(const Vector5d& q, const Vector5d& qdot, const Vector5d& q_ref, const Eigen::VectorXd& warm,
                        double press_force, const Eigen::VectorXd& command);
  // Reserve torques of the last Solve [N m]: what the muscles could not deliver.
  const Vector5d& residual_torque() const { return residual_; }
  const PostureHoldOptions& options() const { return options_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  PostureHoldOptions options_;
  Vector5d residual_ = Vector5d::Zero();
};

}  // namespace msk
