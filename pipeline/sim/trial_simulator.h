// One simulated trial of the arm (docs/design.md §1 msk-trials, §6): a fixed-rate
// controller (zero-order hold) on top of the error-controlled integrator, and a
// recorder of time series at the controller rate.
//
// Timing: the controller is called at t_k = t_0 + k·T (k = 0, 1, ...,
// T = control_period) with the state at t_k, returns excitations u_k [16]
// (and optionally reserve torques), which are held over [t_k, t_{k+1}).
// The record has one row per tick k, taken after the controller decision
// (so row k holds the state at t_k and the u applied from t_k on).
// Between ticks the integrator is error-controlled (ArmIntegrator), so results
// do not depend on internal step sizes; same inputs → bit-identical records.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pipeline/model/arm.h"
#include "pipeline/model/arm_integrator.h"

namespace msk {

// What a controller sees at a tick. SI units; pose in the hole frame.
struct ControlInput {
  double t = 0;                        // [s]
  Vector5d q = Vector5d::Zero();       // [rad]
  Vector5d qdot = Vector5d::Zero();    // [rad/s]
  PegPose pose;                        // peg bottom-face centre and XYZ angles in H
  Vector6d peg_velocity = Vector6d::Zero();  // (v [m/s], ω [rad/s]) in H
  bool touching = false;               // any peg–hole contact
  Eigen::Vector3d contact_force = Eigen::Vector3d::Zero();  // on the peg, in H [N]
  Eigen::Vector3d contact_moment = Eigen::Vector3d::Zero(); // about the bottom-face centre, in H [N m]
  double max_penetration = 0;          // [m]
  Eigen::VectorXd activations;         // [n_muscles]
  Eigen::VectorXd tendon_forces;       // [n_muscles] [N]
};

struct ControlOutput {
  Eigen::VectorXd excitations;                    // [n_muscles], in [0, 1] (Thelen clamps to [a_min, 1])
  Vector5d reserve_torques = Vector5d::Zero();    // [N m]
  bool stop = false;                              // end the trial after this tick
};

using Controller = std::function<void(const ControlInput&, ControlOutput&)>;

struct TrialOptions {
  double duration = 1.0;         // [s] after the initial time
  double control_period = 0.01;  // T [s] (100 Hz)
  IntegratorOptions integrator;  // ESDIRK (L-stable, order 4), accuracy 1e-4 by default (arm_integrator.h)
  bool record = true;
  // Integrator steps the whole trial may take (0 = no limit). A trial past it ends with
  // status kStepBudgetExhausted: a configuration the integrator can only creep through
  // (e.g. a level peg whose bottom face lies on the hole's edge) must not run for minutes.
  long max_steps = 0;
  void validate() const;         // InputError naming the field ("trial/<name>")
  // Control ticks RunTrial runs: floor(duration / control_period), with 1e-9 of
  // slack so that e.g. 1.2 s / 0.01 s is 120 (a remainder is not simulated).
  int ticks() const;
};

// Time series, one row per control tick (n rows).
struct TrialRecord {
  std::vector<double> t;                 // [s]
  Eigen::MatrixXd q, qdot;               // n × 5 [rad], [rad/s]
  Eigen::MatrixXd pose;                  // n × 6 [m, rad] (x, y, z, θx, θy, θz) in H
  Eigen::MatrixXd contact_force;         // n × 3 [N] in H
  Eigen::MatrixXd contact_moment;        // n × 3 [N m] about the bottom-face centre, in H
  std::vector<int> touching;             // 0/1
  std::vector<double> max_penetration;   // [m]
  Eigen::MatrixXd excitations;           // n × n_muscles
  Eigen::MatrixXd activations;           // n × n_muscles
  Eigen::MatrixXd fiber_lengths;         // n × n_muscles [m]
  Eigen::MatrixXd tendon_forces;         // n × n_muscles [N]
  Eigen::MatrixXd reserve_torques;       // n × 5 [N m]
  int rows() const { return static_cast<int>(t.size()); }
};

struct TrialSummary {
  enum class Status { kCompleted, kStoppedByController, kIntegratorFailed, kStepBudgetExhausted };
  Status status = Status::kCompleted;
  std::string message;
  double sim_time = 0;          // simulated [s]
  double wall_time = 0;         // [s]
  long steps = 0;               // integrator steps
  double max_penetration = 0;   // over all ticks [m]
  SimTK::State final_state;     // state at the last tick reached
};
const char* ToString(TrialSummary::Status s);

// Runs the trial from `initial` (its time is t_0). `record` may be null.
// Throws InputError for bad options; integrator failure is reported in the
// summary (status kIntegratorFailed, record kept up to the failure).
TrialSummary RunTrial(const Arm& arm, const SimTK::State& initial, const TrialOptions& options,
                      const Controller& controller, TrialRecord* record);

// A controller holding constant excitations.
Controller ConstantExcitation(const Eigen::VectorXd& u);

}  // namespace msk
