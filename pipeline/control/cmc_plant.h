// What computed muscle control needs of a musculoskeletal plant (cmc.h). The Simbody arm
// implements it in arm_plant.h; tests implement it with analytic plants.
//
// State: generalised coordinates q [n_q] (rad), speeds q̇ [n_q] (rad/s), muscle activations
// a [n_m] (-) and whatever else the plant integrates (fiber lengths, ...). Controls:
// excitations u [n_m] (-) and reserve (virtual) generalised torques τ_res [n_q] (N·m), both
// held constant over each Advance.
//
// Linearize() returns, at the current state with positions, speeds and fiber states frozen,
//   q̈ = q̈₀ + B_m·F + B_r·τ_res                         (Eq. 6, docs/design.md §6)
//   F  = F_offset + F_slope ⊙ a                          (tendon force affine in activation)
// B_r is the response to unit generalised torques (M⁻¹ for a tree without constraints), so
// it must be invertible; B_r⁻¹·B_m is then the moment-arm matrix Rᵀ(q) [N·m per N].
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "pipeline/control/activation_window.h"

namespace msk {

struct PlantLinearization {
  Eigen::VectorXd qddot_passive;       // q̈₀ [n_q] rad/s²: gravity, Coriolis, passive joint forces
  Eigen::MatrixXd qddot_per_force;     // B_m [n_q × n_m] (rad/s²)/N
  Eigen::MatrixXd qddot_per_reserve;   // B_r [n_q × n_q] (rad/s²)/(N·m)
  Eigen::VectorXd force_offset;        // F_offset [n_m] N
  Eigen::VectorXd force_slope;         // F_slope [n_m] N per unit activation
};

class CmcPlant {
 public:
  virtual ~CmcPlant() = default;

  virtual int num_coordinates() const = 0;
  virtual int num_muscles() const = 0;
  virtual std::vector<std::string> coordinate_names() const = 0;
  virtual std::vector<std::string> muscle_names() const = 0;
  // Eq. 1–2 parameters of every muscle (used to predict a(t+T) from u).
  virtual std::vector<ActivationDynamics> activation_dynamics() const = 0;

  // Sets time t [s], q, q̇ and activations a, excitations u = a, reserve torques τ_res
  // [n_q] (empty = 0), and puts every fiber in equilibrium. Throws NumericalError if the
  // equilibrium cannot be found.
  virtual void Reset(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                     const Eigen::VectorXd& activation,
                     const Eigen::VectorXd& reserve_torque = Eigen::VectorXd()) = 0;

  virtual double time() const = 0;
  virtual Eigen::VectorXd q() const = 0;
  virtual Eigen::VectorXd qdot() const = 0;
  virtual Eigen::VectorXd activation() const = 0;    // a [n_m]
  virtual Eigen::VectorXd tendon_force() const = 0;  // F [n_m] N

  virtual PlantLinearization Linearize() const = 0;

  // q̈₀, B_m and B_r (the force terms are left empty) at positions q and speeds q̇ other than
  // the current ones, muscle states unchanged: CMC evaluates the map at its prediction of the
  // state at t+T.
  virtual PlantLinearization LinearizeAt(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) const = 0;

  // Tendon forces [n_m] N at t + T if the excitations u [n_m] were held over [t, t+T] from
  // the current state, each muscle's own states (activation, fiber length) integrated over
  // the window with the skeleton moving on at its current speeds (musculotendon lengths
  // extrapolated linearly). Muscles are independent, so one call predicts all of them.
  // CMC fits its window's affine force model through two such predictions (cmc.h).
  // `qddot_start`, `qddot_end` [n_q]: the joint accelerations assumed at t and t+T (ramped
  // linearly in between), so l_mt(s) = l_mt + l̇_mt·s − R·[q̈₀s²/2 + (q̈_T − q̈₀)s³/(6T)].
  virtual Eigen::VectorXd PredictTendonForces(const Eigen::VectorXd& excitation, double horizon,
                                              const Eigen::VectorXd& qddot_start,
                                              const Eigen::VectorXd& qddot_end) const = 0;


  // Holds u [n_m] and τ_res [n_q] over [t, t + duration] and integrates the plant
  // (duration > 0 s). Throws NumericalError if the integration fails.
  virtual void Advance(const Eigen::VectorXd& excitation, const Eigen::VectorXd& reserve_torque,
                       double duration) = 0;
};

}  // namespace msk
