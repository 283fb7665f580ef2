// msk::Arm — the 16-muscle 5-DoF arm on Simbody (docs/method.md §1, Eq. 1–6;
// docs/design.md §6; docs/model.md). Built from a ModelSpec (datasets/models/arm16.json).
//
// Multibody: ground —pin(shoulder_rot)→ humerus —pin(elbow_flexion)→ ulna
//   —pin(pro_sup)→ radius —CoupledWrist(deviation, flexion)→ hand (+ peg welded).
// No constraints: nq = nu = 5, ordered as kArmCoordinateNames, and
//   q̈ = M(q)⁻¹ [G(q) + C(q, q̇) + Rᵀ(q)·F_t + τ_res + τ_limits + τ_contact]   (Eq. 6)
// with R [16×5] the moment arms (−∂l/∂q), F_t the tendon forces.
// Muscles: Thelen 2003 equilibrium model (pipeline/model/thelen_muscle.h); per
// muscle two Simbody z-states, activation a [-] and fiber length l_m [m]:
//   ȧ = ActivationDerivative(u, a)  (Eq. 1–2),  l̇_m = v_m from Eq. 3–5.
// Excitations u [16] and reserve torques τ_res [5, N m] are discrete state
// variables (piecewise constant between control ticks).
//
// All methods are const and take the State explicitly (Simbody style), so one
// Arm serves any number of states in one thread. Threads: build one Arm per
// thread (0.2 ms from a loaded ModelSpec, BM_BuildArm). Sharing one Simbody
// System between threads, even with one State each, gave diverging results
// and a stale-cache exception in our tests; one Arm per thread is
// bit-identical to the serial run (tests/unit/model_arm_sim_test.cpp).
// Units: SI inside (m, s, rad, N, N m).
#pragma once

#include "pipeline/model/simbody_guard.h"

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/model/arm_options.h"
#include "pipeline/model/model_spec.h"
#include "pipeline/model/muscle_path.h"
#include "pipeline/model/peg_hole_contact.h"
#include "pipeline/model/peg_hole_geometry.h"
#include "pipeline/model/thelen_muscle.h"

namespace msk {

using Vector5d = Eigen::Matrix<double, 5, 1>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// Peg pose as 6 numbers [x, y, z (m), θx, θy, θz (rad)] in the hole frame
// (bottom-face centre; body-fixed XYZ angles, peg_hole_geometry.h).
inline Vector6d PegPoseVector(const PegPose& p) {
  Vector6d v;
  v << p.x, p.y, p.z, p.theta_x, p.theta_y, p.theta_z;
  return v;
}

// q̈ = qddot0 + B·[F_t (n_muscles, N); τ_res (5, N m)] at a fixed state
// (positions and velocities), docs/design.md §6. qddot0 [rad/s²] holds gravity,
// Coriolis, joint limits/damping and contact at that state.
struct AccelerationMap {
  Vector5d qddot0 = Vector5d::Zero();
  Eigen::MatrixXd B;  // 5 × (n_muscles + 5) [rad/s² per N or per N m]
};

class Arm {
 public:
  explicit Arm(ModelSpec spec, const ArmOptions& options = {});
  static std::unique_ptr<Arm> Load(const std::string& model_path, const ArmOptions& options = {});
  ~Arm();
  Arm(const Arm&) = delete;
  Arm& operator=(const Arm&) = delete;

  // ------------------------------------------------------------ model data
  const ModelSpec& spec() const { return spec_; }
  const ArmOptions& options() const { return options_; }
  static constexpr int num_dofs() { return kNumArmDofs; }
  int num_muscles() const { return static_cast<int>(spec_.muscles.size()); }
  std::vector<std::string> coordinate_names() const;
  std::vector<std::string> muscle_names() const;
  const std::vector<ThelenParameters>& muscle_parameters() const { return params_; }
  const std::vector<ThelenConstants>& muscle_constants() const { return constants_; }  // of muscle_parameters()
  Vector5d range_min() const;  // joint ranges [rad]
  Vector5d range_max() const;
  PegHoleGeometry geometry() const;          // peg and hole solids from the model file
  ContactParameters contact_parameters() const;
  const SimTK::Transform& X_GH() const { return X_GH_; }  // hole frame in ground

  // ------------------------------------------------------------ Simbody access
  const SimTK::MultibodySystem& system() const { return *system_; }
  const SimTK::SimbodyMatterSubsystem& matter() const { return *matter_; }
  const SimTK::MobilizedBody& hand_body() const;

  // A realised (Velocity) state at the insertion posture, q̇ = 0, a = u = a_min,
  // reserves 0 and fiber lengths in equilibrium.
  SimTK::State DefaultState() const;

  // ------------------------------------------------------------ state access
  Vector5d q(const SimTK::State& s) const;
  Vector5d qdot(const SimTK::State& s) const;
  void SetQ(SimTK::State& s, const Vector5d& q) const;
  void SetQDot(SimTK::State& s, const Vector5d& qdot) const;
  Eigen::VectorXd activations(const SimTK::State& s) const;     // [n_muscles]
  Eigen::VectorXd fiber_lengths(const SimTK::State& s) const;   // [m]
  Eigen::VectorXd excitations(const SimTK::State& s) const;     // [n_muscles]
  Vector5d reserve_torques(const SimTK::State& s) const;        // [N m]
  void SetActivations(SimTK::State& s, const Eigen::VectorXd& a) const;
  void SetFiberLengths(SimTK::State& s, const Eigen::VectorXd& l) const;
  void SetExcitations(SimTK::State& s, const Eigen::VectorXd& u) const;
  void SetReserveTorques(SimTK::State& s, const Vector5d& tau) const;
  // Solves each fiber length for equilibrium (Eq. 4) at the state's a, q, q̇.
  // Returns the number of muscles whose solve did not converge.
  int EquilibrateMuscles(SimTK::State& s) const;

  // ------------------------------------------------------------ muscles
  Eigen::VectorXd MuscleTendonLengths(const SimTK::State& s) const;  // l_mt [m]
  Eigen::VectorXd MuscleTendonSpeeds(const SimTK::State& s) const;   // l̇_mt [m/s]
  // R [n_muscles × 5], R(i, k) = −∂l_i/∂q_k [m], by virtual work: the
  // generalised force of unit tension applied along path i.
  Eigen::MatrixXd MomentArms(const SimTK::State& s) const;
  // The same by central differences of the path length, step h [rad].
  Eigen::MatrixXd MomentArmsByFiniteDifference(const SimTK::State& s, double h = 1e-6) const;
  PathGeometry MusclePathGeometry(const SimTK::State& s, int muscle) const;
  // Equilibrium-model quantities of every muscle at the state (Eq. 3–5).
  std::vector<MuscleDynamics> MuscleStates(const SimTK::State& s) const;
  Eigen::VectorXd TendonForces(const SimTK::State& s) const;  // [N]

  // ------------------------------------------------------------ dynamics
  AccelerationMap ComputeAccelerationMap(const SimTK::State& s) const;
  Vector5d Accelerations(const SimTK::State& s) const;  // q̈ with all forces [rad/s²]
  // Kinetic + potential energy [J]: gravity, joint-limit springs and the contact's
  // elastic part (muscles, damping and friction are not conservative).
  double MechanicalEnergy(const SimTK::State& s) const;

  // ------------------------------------------------------------ peg kinematics
  PegPose PegPoseInHole(const SimTK::State& s) const;
  // ∂[x, y, z, θx, θy, θz]/∂q [6 × 5] (m/rad, rad/rad), analytic from
  // Simbody's frame Jacobian: rows 0–2 = R_HG·J_v, rows 3–5 = E(θ)⁻¹·R_HG·J_ω.
  Eigen::Matrix<double, 6, 5> PegPoseJacobian(const SimTK::State& s) const;
  // Velocity of the peg frame origin in H [m/s] and angular velocity [rad/s].
  Eigen::Matrix<double, 6, 1> PegVelocityInHole(const SimTK::State& s) const;

  // ------------------------------------------------------------ contact
  bool has_contact() const { return contact_ != nullptr; }
  // Contact forces on the peg (hole frame, about the bottom-face centre),
  // touching flag, penetration, peg pose (peg_hole_contact.h). Requires
  // has_contact(); state realised to Velocity (done here).
  ContactReport Contact(const SimTK::State& s) const;

  // ------------------------------------------------------------ internals shared with force elements
  FramePoses Poses(const SimTK::State& s) const;  // needs Position stage
  struct FrameVelocity { SimTK::Vec3 w, v_origin; };  // in ground
  std::array<FrameVelocity, kNumModelFrames> Velocities(const SimTK::State& s) const;
  // Angular velocity of the proximal row relative to the radius per unit ḋ and
  // ḟ, in ground (needed to load points fixed to the proximal row).
  struct ProximalRowRates { SimTK::Vec3 w_dev, w_flex; };
  ProximalRowRates ProximalRowRatesAt(const SimTK::State& s, const FramePoses& X) const;
  // Applies tension T [N] along a path geometry.
  void ApplyTension(const SimTK::State& s, const FramePoses& X, const PathGeometry& g, double T,
                    SimTK::Vector_<SimTK::SpatialVec>& body_forces, SimTK::Vector& mobility_forces) const;
  // The same with the proximal-row rates computed once by the caller
  // (ProximalRowRatesAt(s, X)); for loops over many paths.
  void ApplyTension(const FramePoses& X, const ProximalRowRates& rates, const PathGeometry& g, double T,
                    SimTK::Vector_<SimTK::SpatialVec>& body_forces, SimTK::Vector& mobility_forces) const;
  // u: the generalised speeds q̇ (moving path points move with theirs).
  double PathSpeed(const FramePoses& X, const std::array<FrameVelocity, kNumModelFrames>& V, const SimTK::Vector& u,
                   const PathGeometry& g) const;
  const MusclePath& path(int i) const { return paths_[i]; }

 private:
  class MuscleElement;
  class ReserveElement;
  class LimitElement;
  friend class MuscleElement;

  ModelSpec spec_;
  ArmOptions options_;
  std::vector<ThelenParameters> params_;
  std::vector<ThelenConstants> constants_;
  std::vector<MusclePath> paths_;
  std::unique_ptr<class CoupledWrist> wrist_;
  class CoupledWristMobilizer* wrist_mobilizer_ = nullptr;  // owned by the System
  SimTK::Transform X_GH_, X_BP_;
  std::unique_ptr<SimTK::MultibodySystem> system_;
  // Subsystem handles: the System owns the subsystems' implementation; these are the handles
  // through which the Arm uses them (held here so they are freed with the Arm).
  std::unique_ptr<SimTK::SimbodyMatterSubsystem> matter_;
  std::unique_ptr<SimTK::GeneralForceSubsystem> forces_;
  std::array<SimTK::MobilizedBodyIndex, 4> mobod_{};  // humerus, ulna, radius, hand
  SimTK::ForceIndex gravity_, muscles_, reserves_, limits_, contact_index_;
  const MuscleElement* muscle_element_ = nullptr;
  const ReserveElement* reserve_element_ = nullptr;
  const PegHoleContact* contact_ = nullptr;  // owned by its Force::Custom (the System)
};

}  // namespace msk
