// Error-controlled forward integration of an Arm state (docs/design.md §6,
// docs/model.md §6):
//   esdirk    (default) L-stable ESDIRK (ARK3(2)4L[2]SA, or ARK4(3)6L[2]SA),
//             simplified Newton with the arm's structured Jacobian
//             (arm_esdirk.h, arm_ode.h); the fast choice for the stiff
//             peg–hole contact (~25x real time in contact at accuracy 1e-4);
//   cpodes    Simbody's CPodes (BDF + Newton, order limit 2, finite-difference
//             Jacobian over all 42 states), the earlier default;
//   rk-merson explicit, fine without contact.
// Excitations and reserve torques are discrete state variables, constant
// between edits; after an edit through UpdState() the integrator restarts from
// the edited state at the next StepTo (as Simbody's TimeStepper does after an
// event handler changed the state). ESDIRK is a one-step method, so a restart
// costs nothing (CPodes restarts at order 1: 14x more steps in contact at
// 100 Hz ticks, measured); its StepTo(t) ends a step exactly at t (no
// interpolation), so results depend on the StepTo times and the edits — in
// RunTrial both are the controller ticks. CPodes/RK-Merson interpolate report
// times and depend on the edit times only. Either way: same calls,
// bit-identical results.
#pragma once

#include "pipeline/model/simbody_guard.h"

#include <memory>
#include <string>

#include "pipeline/model/arm.h"
#include "pipeline/model/arm_esdirk.h"
#include "pipeline/model/arm_ode.h"

namespace msk {

struct IntegratorOptions {
  enum class Method { kEsdirk, kCPodes, kRungeKuttaMerson };
  Method method = Method::kEsdirk;
  // Accuracy [-]. ESDIRK: absolute tolerances accuracy × (1 rad, 0.05 rad/s,
  // 1, l_opt) on (q, u, a, l_m), RMS norm (ArmOde::Tolerances). CPodes/RK-Merson:
  // Simbody's setAccuracy. At 1e-4 ESDIRK puts the peg within 0.5 µm /
  // 0.0003° of a 1e-9 reference in every case of docs/model.md §6 (CPodes at
  // 1e-4: up to 18 µm).
  double accuracy = 1e-4;
  double max_step = 0.0;       // largest step [s]; 0 = no limit
  int bdf_order_limit = 2;     // CPodes only (1..5); 2 is A-stable-ish, robust with contact
  // ESDIRK only: 2 (TR-BDF2, 3 stages), 3 (ARK3(2)4L[2]SA, 4 stages) or 4
  // (ARK4(3)6L[2]SA, 6 stages). At accuracy 1e-4 all stay within 0.72 µm of
  // the reference in every case measured; order 3 needs 30 % fewer evaluations
  // than 4 in sustained contact, order 2 another 30 % fewer there but up to
  // 46 % more through a landing on the top face (docs/benchmarks.md §1).
  int esdirk_order = 3;
  // ESDIRK only: structured Jacobian (10 realisations + closed-form muscle
  // columns) or finite differences over all states (the test's oracle).
  bool structured_jacobian = true;
  void validate() const;       // InputError naming the field ("integrator/<name>")
};
// "esdirk" | "cpodes" | "rk-merson"
IntegratorOptions::Method ParseIntegratorMethod(const std::string& name);
const char* ToString(IntegratorOptions::Method m);

class ArmIntegrator {
 public:
  ArmIntegrator(const Arm& arm, const SimTK::State& initial, const IntegratorOptions& options = {});
  ~ArmIntegrator();

  // The current state (realised to Acceleration after a StepTo).
  const SimTK::State& state() const;
  double time() const;
  // Edit the current state (excitations, reserves, q, ...); the integrator
  // reinitialises before the next step.
  SimTK::State& UpdState();
  // Integrates to time t [s] (>= time()). Throws NumericalError if the
  // integrator fails.
  void StepTo(double t);

  long num_steps() const;          // successful steps since construction
  long num_realizations() const;   // realisations of the system (derivative evaluations)
  const IntegratorOptions& options() const { return options_; }
  // ESDIRK's counters (nullptr for the Simbody integrators).
  const EsdirkStats* esdirk_stats() const;
  const Arm& arm() const { return arm_; }

 private:
  const Arm& arm_;
  IntegratorOptions options_;
  std::unique_ptr<SimTK::Integrator> integ_;  // cpodes, rk-merson
  std::unique_ptr<ArmOde> ode_;               // esdirk
  std::unique_ptr<EsdirkIntegrator> esdirk_;
  bool dirty_ = false;
};

}  // namespace msk
