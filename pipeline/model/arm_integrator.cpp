#include "pipeline/model/arm_integrator.h"

#include "pipeline/core/error.h"
#include "pipeline/core/require.h"

namespace msk {

void IntegratorOptions::validate() const {
  RequireInput(accuracy > 0 && accuracy < 1, "integrator/accuracy", "0 < accuracy < 1", accuracy);
  RequireInput(max_step >= 0, "integrator/max_step", "max_step >= 0 (0 = no limit)", max_step);
  RequireInputCount(bdf_order_limit >= 1 && bdf_order_limit <= 5, "integrator/bdf_order_limit", "1..5", bdf_order_limit);
  RequireInputCount(esdirk_order >= 2 && esdirk_order <= 4, "integrator/esdirk_order", "2, 3 or 4", esdirk_order);
}

IntegratorOptions::Method ParseIntegratorMethod(const std::string& name) {
  if (name == "esdirk") return IntegratorOptions::Method::kEsdirk;
  if (name == "cpodes") return IntegratorOptions::Method::kCPodes;
  if (name == "rk-merson") return IntegratorOptions::Method::kRungeKuttaMerson;
  throw InputError("", "integrator/method",
                   "expected \"esdirk\", \"cpodes\" or \"rk-merson\", got \"" + name + "\"");
}

const char* ToString(IntegratorOptions::Method m) {
  switch (m) {
    case IntegratorOptions::Method::kEsdirk: return "esdirk";
    case IntegratorOptions::Method::kCPodes: return "cpodes";
    case IntegratorOptions::Method::kRungeKuttaMerson: return "rk-merson";
  }
  return "?";
}

ArmIntegrator::ArmIntegrator(const Arm& arm, const SimTK::State& initial, const IntegratorOptions& options)
    : arm_(arm), options_(options) {
  options_.validate();
  if (options_.method == IntegratorOptions::Method::kEsdirk) {
    ode_ = std::make_unique<ArmOde>(arm, initial,
                                    options_.structured_jacobian ? ArmOde::JacobianMode::kStructured
                                                                 : ArmOde::JacobianMode::kFiniteDifference);
    EsdirkOptions eo;
    eo.max_step = options_.max_step;
    esdirk_ = std::make_unique<EsdirkIntegrator>(
        *ode_, EsdirkTableau::OfOrder(options_.esdirk_order), eo,
        ode_->Tolerances(options_.accuracy));
    const Eigen::VectorXd y0 = ode_->Pack(initial);
    esdirk_->Reset(initial.getTime(), y0);
    if (!esdirk_->f().allFinite())
      throw NumericalError("integrator initialisation failed: the initial state cannot be evaluated");
    ode_->EnsureAt(esdirk_->t(), esdirk_->y());
    return;
  }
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

const SimTK::State& ArmIntegrator::state() const { return esdirk_ ? ode_->state() : integ_->getState(); }
double ArmIntegrator::time() const { return esdirk_ ? esdirk_->t() : integ_->getTime(); }

SimTK::State& ArmIntegrator::UpdState() {
  dirty_ = true;
  return esdirk_ ? ode_->state() : integ_->updAdvancedState();
}

void ArmIntegrator::StepTo(double t) {
  if (esdirk_) {
    if (dirty_) {
      // Restart from the edited state (its y may have changed too).
      ode_->Invalidate();
      esdirk_->Reset(esdirk_->t(), ode_->Pack(ode_->state()));
      dirty_ = false;
    }
    if (t > esdirk_->t()) {
      try {
        esdirk_->AdvanceTo(t);
      } catch (const NumericalError& e) {
        throw NumericalError(std::string("integration failed: ") + e.what());
      }
    }
    ode_->EnsureAt(esdirk_->t(), esdirk_->y());
    return;
  }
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

long ArmIntegrator::num_steps() const { return esdirk_ ? esdirk_->stats().steps : integ_->getNumStepsTaken(); }
long ArmIntegrator::num_realizations() const {
  return esdirk_ ? ode_->realizations() : integ_->getNumRealizations();
}
const EsdirkStats* ArmIntegrator::esdirk_stats() const { return esdirk_ ? &esdirk_->stats() : nullptr; }

}  // namespace msk
