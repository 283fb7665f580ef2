// An analytic CmcPlant (cmc_plant.h): a rigid-tendon, constant-moment-arm muscle model on a
// pendulum-like multibody with a constant mass matrix, for tests and benchmarks of CMC where
// every quantity has a closed form.
//   M q̈ = τ_g(q) − D q̇ + Rᵀ F + τ_res,     τ_g,i(q) = −G_i·sin(q_i)        [N·m]
//   F = F0 ⊙ a                               (tendon force, force–length–velocity = 1)
//   ȧ = Eq. 1–2, integrated exactly (activation_window.h) for u held over each Advance.
// So the static posture q (q̇ = 0, q̈ = 0) needs the net torque τ = G ⊙ sin(q).
// q, q̇ integrated by classical RK4 with steps ≤ max_step. Units: SI.
#pragma once

#include <Eigen/Core>

#include "pipeline/control/cmc_plant.h"

namespace msk {

struct AnalyticPlantSpec {
  Eigen::MatrixXd mass_matrix;       // M [n_q × n_q] kg·m², symmetric positive definite
  Eigen::VectorXd gravity_torque;    // G [n_q] N·m
  Eigen::VectorXd damping;           // D (diagonal) [n_q] N·m·s/rad
  Eigen::MatrixXd moment_arms;       // R [n_m × n_q] m (generalised force per newton)
  Eigen::VectorXd max_force;         // F0 [n_m] N
  ActivationDynamics activation;     // shared by all muscles
  double max_step = 2.5e-4;          // RK4 step bound [s]
  // Throws InputError naming the field.
  void validate() const;
};

// A 5-DoF, 16-muscle spec with arm-like magnitudes (hand + peg about the wrist, forearm
// about the elbow, …) and antagonist pairs on every DoF.
AnalyticPlantSpec ArmLikeAnalyticPlantSpec();

class AnalyticPlant : public CmcPlant {
 public:
  explicit AnalyticPlant(AnalyticPlantSpec spec);

  int num_coordinates() const override { return static_cast<int>(spec_.gravity_torque.size()); }
  int num_muscles() const override { return static_cast<int>(spec_.max_force.size()); }
  std::vector<std::string> coordinate_names() const override;
  std::vector<std::string> muscle_names() const override;
  std::vector<ActivationDynamics> activation_dynamics() const override;
  void Reset(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
             const Eigen::VectorXd& activation,
             const Eigen::VectorXd& reserve_torque = Eigen::VectorXd()) override;
  double time() const override { return t_; }
  Eigen::VectorXd q() const override { return q_; }
  Eigen::VectorXd qdot() const override { return qdot_; }
  Eigen::VectorXd activation() const override { return a_; }
  Eigen::VectorXd tendon_force() const override { return spec_.max_force.cwiseProduct(a_); }
  PlantLinearization Linearize() const override;
  PlantLinearization LinearizeAt(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) const override;
  // Rigid tendon: F0 ⊙ a(t+T; u), exactly.
  Eigen::VectorXd PredictTendonForces(const Eigen::VectorXd& excitation, double horizon,
                                      const Eigen::VectorXd& qddot_start,
                                      const Eigen::VectorXd& qddot_end) const override;
  void Advance(const Eigen::VectorXd& excitation, const Eigen::VectorXd& reserve_torque,
               double duration) override;

  // Generalised gravity torque τ_g(q) [N·m].
  Eigen::VectorXd GravityTorque(const Eigen::VectorXd& q) const;
  const AnalyticPlantSpec& spec() const { return spec_; }

 private:
  Eigen::VectorXd Acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                               const Eigen::VectorXd& a, const Eigen::VectorXd& tau) const;
  AnalyticPlantSpec spec_;
  Eigen::MatrixXd m_inv_;
  double t_ = 0;
  Eigen::VectorXd q_, qdot_, a_, tau_;  // tau_: reserves acting now (Reset / last Advance)
};

}  // namespace msk
