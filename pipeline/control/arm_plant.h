// msk::Arm (pipeline/model/arm.h) as a CmcPlant (cmc_plant.h): the real Simbody model with
// Thelen muscles (activation and fiber length z-states), joint limits/damping and, when the
// arm was built with it, peg–hole contact.
//   Linearize: Arm::ComputeAccelerationMap (calcResidualForceIgnoringConstraints +
//     multiplyByMInv, no finite differences) gives q̈₀, B_m = M⁻¹Rᵀ and B_r = M⁻¹; the tendon
//     force of each muscle as an affine function of activation at its frozen fiber state is
//     thelen_muscle.h ActuationAtState(a, l_m, v_m, l_mt) with f_V frozen at the current
//     activation, so F_offset + F_slope·a(t) equals the current tendon force.
//   Advance: excitations and reserve torques are the arm's discrete state variables; they are
//     set, then a Simbody TimeStepper integrates the whole model (error-controlled RK-Merson
//     by default, CPodes BDF for contact-stiff runs) to t + duration.
// One State and one integrator per ArmPlant: use one instance per thread, and one Arm per
// thread too (sharing an Arm across threads was measured to fail inside Simbody, docs/cmc.md).
// Simbody stays out of this header.
#pragma once

#include <memory>
#include <string>

#include "pipeline/control/cmc_plant.h"

namespace msk {

class Arm;

struct ArmPlantOptions {
  std::string integrator = "rk_merson";  // "rk_merson" | "cpodes"
  double accuracy = 1e-6;                // integrator relative accuracy
  double max_step = 0;                   // [s], 0 = integrator's choice
  // Throws InputError naming the field.
  void validate() const;
};

class ArmPlant : public CmcPlant {
 public:
  ArmPlant(const Arm& arm, const ArmPlantOptions& options = {});  // `arm` must outlive it
  ~ArmPlant() override;

  int num_coordinates() const override;
  int num_muscles() const override;
  std::vector<std::string> coordinate_names() const override;
  std::vector<std::string> muscle_names() const override;
  std::vector<ActivationDynamics> activation_dynamics() const override;
  void Reset(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
             const Eigen::VectorXd& activation,
             const Eigen::VectorXd& reserve_torque = Eigen::VectorXd()) override;
  double time() const override;
  Eigen::VectorXd q() const override;
  Eigen::VectorXd qdot() const override;
  Eigen::VectorXd activation() const override;
  Eigen::VectorXd tendon_force() const override;
  PlantLinearization Linearize() const override;
  PlantLinearization LinearizeAt(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) const override;
  // Per muscle, RK4 on the fiber length (substeps ≤ 1 ms) with a(t) in closed form
  // (activation_window.h) and l_mt(t) from the current length, speed and the moment arms
  // (cmc_plant.h); F from EvaluateMuscle.
  Eigen::VectorXd PredictTendonForces(const Eigen::VectorXd& excitation, double horizon,
                                      const Eigen::VectorXd& qddot_start,
                                      const Eigen::VectorXd& qddot_end) const override;
  void Advance(const Eigen::VectorXd& excitation, const Eigen::VectorXd& reserve_torque,
               double duration) override;

  // Integrator steps taken so far (all Advance calls).
  long integrator_steps() const { return steps_; }
  // Advance calls that ended with the peg touching the hole (0 when the arm has no contact).
  int touching_samples() const { return touching_; }
  const Arm& arm() const { return arm_; }

 private:
  struct Impl;
  const Arm& arm_;
  ArmPlantOptions options_;
  std::unique_ptr<Impl> impl_;
  long steps_ = 0;
  int touching_ = 0;
};

}  // namespace msk
