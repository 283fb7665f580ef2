// Error-controlled forward integration of an Arm state (DESIGN.md §6): CPodes
// (BDF + Newton; the choice for stiff peg–hole contact) or RK-Merson (explicit,
// fine without contact). Excitations and reserve torques are discrete state
// variables, constant between edits; after an edit through UpdState() the
// integrator restarts from the edited state at the next StepTo (as Simbody's
// TimeStepper does after an event handler changed the state), so results do
// not depend on how often you step, only on when you edit.
#pragma once

#include "pipeline/model/simbody_guard.h"

#include <memory>
#include <string>

#include "pipeline/model/arm.h"

namespace msk {

struct IntegratorOptions {
  enum class Method { kCPodes, kRungeKuttaMerson };
  Method method = Method::kCPodes;
  double accuracy = 1e-4;      // relative accuracy (Simbody setAccuracy) [-]; 1e-4 is faster than
                               // 1e-3 in contact (fewer Newton failures, bench/arm_simulate_bench)
  double max_step = 0.0;       // largest step [s]; 0 = no limit
  int bdf_order_limit = 2;     // CPodes only (1..5); 2 is A-stable-ish, robust with contact
  void validate() const;       // InputError naming the field ("integrator/<name>")
};
IntegratorOptions::Method ParseIntegratorMethod(const std::string& name);  // "cpodes" | "rk-merson"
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

  long num_steps() const;      // successful steps since construction
  long num_attempts() const;   // step attempts (incl. rejected)
  const Arm& arm() const { return arm_; }

 private:
  const Arm& arm_;
  IntegratorOptions options_;
  std::unique_ptr<SimTK::Integrator> integ_;
  bool dirty_ = false;
  long steps_offset_ = 0, attempts_offset_ = 0;
};

}  // namespace msk
