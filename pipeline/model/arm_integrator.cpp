#include "pipeline/model/arm_integrator.h"

#include "pipeline/core/error.h"

namespace msk {

void IntegratorOptions::validate() const {
  if (!(accuracy > 0 && accuracy < 1)) throw InputError("", "integrator/accuracy", "expected 0 < accuracy < 1");
  if (!(max_step >= 0)) throw InputError("", "integrator/max_step", "expected max_step >= 0 (0 = no limit)");
  if (bdf_order_limit < 1 || bdf_order_limit > 5)
    throw InputError("", "integrator/bdf_order_limit", "expected 1..5");
}

IntegratorOptions::Method ParseIntegratorMethod(const std::string& name) {
  if (name == "cpodes") return IntegratorOptions::Method::kCPodes;
  if (name == "rk-merson") return IntegratorOptions::Method::kRungeKuttaMerson;
  throw InputError("", "integrator/method", "expected \"cpodes\" or \"rk-merson\", got \"" + name + "\"");
}

const char* ToString(IntegratorOptions::Method m) {
  return m == IntegratorOptions::Method::kCPodes ? "cpodes" : "rk-merson";
}

ArmIntegrator::ArmIntegrator(const Arm& arm, const SimTK::State& initial, const IntegratorOptions& options)
    : arm_(arm), options_(options) {
  options_.validate();
  if (options_.method == IntegratorOptions::Method::kCPodes) {
    auto* c = new SimTK::CPodesIntegrator(arm.system(), SimTK::CPodes::BDF, SimTK::CPodes::Newton);
    c->setOrderLimit(options_.bdf_order_limit);
    integ_.reset(c);
  } else {
    integ_.reset(new SimTK::RungeKuttaMersonIntegrator(arm.system()));
  }
  integ_->setAccuracy(options_.accuracy);
  if (options_.max_step > 0) integ_->setMaximumStepSize(options_.max_step);
  integ_->setReturnEveryInternalStep(false);
  integ_->setInternalStepLimit(1000000);  // contact transients need many steps per tick
  try {
    integ_->initialize(initial);
  } catch (const std::exception& e) {
    throw NumericalError(std::string("integrator initialisation failed: ") + e.what());
  }
}

ArmIntegrator::~ArmIntegrator() = default;

const SimTK::State& ArmIntegrator::state() const { return integ_->getState(); }
double ArmIntegrator::time() const { return integ_->getTime(); }

SimTK::State& ArmIntegrator::UpdState() {
  dirty_ = true;
  return integ_->updAdvancedState();
}

void ArmIntegrator::StepTo(double t) {
  try {
    if (dirty_) {
      integ_->reinitialize(SimTK::Stage::Position, false);
      dirty_ = false;
    }
    while (integ_->getTime() < t) {
      const auto status = integ_->stepTo(t);
      if (status == SimTK::Integrator::EndOfSimulation || integ_->isSimulationOver())
        throw NumericalError(std::string("integration ended early at t = ") + std::to_string(integ_->getTime()) +
                             " s: " + SimTK::Integrator::getTerminationReasonString(integ_->getTerminationReason()));
    }
  } catch (const NumericalError&) {
    throw;
  } catch (const std::exception& e) {
    throw NumericalError(std::string("integration failed at t = ") + std::to_string(integ_->getTime()) +
                         " s: " + e.what());
  }
}

long ArmIntegrator::num_steps() const { return integ_->getNumStepsTaken(); }
long ArmIntegrator::num_attempts() const { return integ_->getNumStepsAttempted(); }

}  // namespace msk
