#include "pipeline/model/simbody_guard.h"

#include "pipeline/control/arm_plant.h"

#include <algorithm>
#include <cmath>

#include "pipeline/core/error.h"
#include "pipeline/model/arm.h"

namespace msk {

struct ArmPlant::Impl {
  SimTK::State state;
  std::unique_ptr<SimTK::Integrator> integrator;
  std::unique_ptr<SimTK::TimeStepper> stepper;
};

namespace {

// RK4 step of PredictTendonForces [s]: the fiber-length ODE relaxes with time constants of a
// few ms (tendon stiffness against the force–velocity slope), so steps must stay well below.
constexpr double kPredictionStep = 1e-3;

std::unique_ptr<SimTK::Integrator> MakeIntegrator(const SimTK::MultibodySystem& system,
                                                  const ArmPlantOptions& o) {
  std::unique_ptr<SimTK::Integrator> integ;
  if (o.integrator == "cpodes")
    integ = std::make_unique<SimTK::CPodesIntegrator>(system, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
  else
    integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
  integ->setAccuracy(o.accuracy);
  if (o.max_step > 0) integ->setMaximumStepSize(o.max_step);
  return integ;
}

// Integrates `s` in place to t_end with `stepper`; returns the steps taken.
long IntegrateTo(SimTK::Integrator& integ, SimTK::TimeStepper& stepper, SimTK::State& s, double t_end) {
  stepper.initialize(s);  // discrete controls changed: restart from this state
  const long before = integ.getNumStepsTaken();
  SimTK::Integrator::SuccessfulStepStatus status;
  try {
    status = stepper.stepTo(t_end);
  } catch (const std::exception& e) {
    throw NumericalError(std::string("arm plant: integration failed before t = ") + std::to_string(t_end) +
                         " s: " + e.what());
  }
  const long steps = integ.getNumStepsTaken() - before;
  s = integ.getState();
  if (status == SimTK::Integrator::EndOfSimulation || std::abs(s.getTime() - t_end) > 1e-12 * (1 + t_end))
    throw NumericalError("arm plant: the integrator stopped at t = " + std::to_string(s.getTime()) +
                         " s instead of " + std::to_string(t_end) + " s");
  return steps;
}

}  // namespace

void ArmPlantOptions::validate() const {
  if (integrator != "rk_merson" && integrator != "cpodes")
    throw InputError("", "integrator", "expected \"rk_merson\" or \"cpodes\", got \"" + integrator + "\"");
  if (!(accuracy > 0 && accuracy < 1)) throw InputError("", "accuracy", "expected 0 < accuracy < 1");
  if (!(max_step >= 0)) throw InputError("", "max_step", "expected a step >= 0 s");
}

ArmPlant::ArmPlant(const Arm& arm, const ArmPlantOptions& options)
    : arm_(arm), options_(options), impl_(std::make_unique<Impl>()) {
  options_.validate();
  impl_->state = arm_.DefaultState();
  const SimTK::MultibodySystem& system = arm_.system();
  impl_->integrator = MakeIntegrator(system, options_);
  impl_->stepper = std::make_unique<SimTK::TimeStepper>(system, *impl_->integrator);
}

ArmPlant::~ArmPlant() = default;

int ArmPlant::num_coordinates() const { return Arm::num_dofs(); }
int ArmPlant::num_muscles() const { return arm_.num_muscles(); }
std::vector<std::string> ArmPlant::coordinate_names() const { return arm_.coordinate_names(); }
std::vector<std::string> ArmPlant::muscle_names() const { return arm_.muscle_names(); }

std::vector<ActivationDynamics> ArmPlant::activation_dynamics() const {
  std::vector<ActivationDynamics> out;
  for (const ThelenParameters& p : arm_.muscle_parameters()) {
    ActivationDynamics d;
    d.activation_time_constant = p.activation_time_constant;
    d.deactivation_time_constant = p.deactivation_time_constant;
    d.minimum_activation = p.minimum_activation;
    out.push_back(d);
  }
  return out;
}

void ArmPlant::Reset(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                     const Eigen::VectorXd& activation, const Eigen::VectorXd& reserve_torque) {
  MSK_DEMAND(q.size() == 5 && qdot.size() == 5 && activation.size() == num_muscles(), "Reset: wrong sizes");
  SimTK::State& s = impl_->state;
  s = arm_.DefaultState();
  s.setTime(t);
  arm_.SetQ(s, q);
  arm_.SetQDot(s, qdot);
  arm_.SetActivations(s, activation);
  arm_.SetExcitations(s, activation);
  MSK_DEMAND(reserve_torque.size() == 0 || reserve_torque.size() == 5, "Reset: 5 reserve torques");
  arm_.SetReserveTorques(s, reserve_torque.size() ? Vector5d(reserve_torque) : Vector5d::Zero());
  const int failed = arm_.EquilibrateMuscles(s);
  if (failed > 0)
    throw NumericalError("arm plant: the fiber equilibrium of " + std::to_string(failed) +
                         " muscle(s) did not converge at t = " + std::to_string(t) + " s");
  arm_.system().realize(s, SimTK::Stage::Velocity);
}

double ArmPlant::time() const { return impl_->state.getTime(); }
Eigen::VectorXd ArmPlant::q() const { return arm_.q(impl_->state); }
Eigen::VectorXd ArmPlant::qdot() const { return arm_.qdot(impl_->state); }
Eigen::VectorXd ArmPlant::activation() const { return arm_.activations(impl_->state); }
Eigen::VectorXd ArmPlant::tendon_force() const { return arm_.TendonForces(impl_->state); }

PlantLinearization ArmPlant::Linearize() const {
  const SimTK::State& s = impl_->state;
  const AccelerationMap map = arm_.ComputeAccelerationMap(s);
  const int nm = num_muscles();
  PlantLinearization l;
  l.qddot_passive = map.qddot0;
  l.qddot_per_force = map.B.leftCols(nm);
  l.qddot_per_reserve = map.B.rightCols(5);
  const std::vector<MuscleDynamics> muscles = arm_.MuscleStates(s);
  const Eigen::VectorXd mt_length = arm_.MuscleTendonLengths(s);
  l.force_offset.resize(nm);
  l.force_slope.resize(nm);
  for (int i = 0; i < nm; ++i) {
    const MuscleDynamics& m = muscles[i];
    const MuscleActuation act = ActuationAtState(m.activation, m.fiber_length, m.fiber_velocity,
                                                 mt_length[i], arm_.muscle_parameters()[i]);
    l.force_offset[i] = act.offset;
    l.force_slope[i] = act.slope;
  }
  return l;
}

PlantLinearization ArmPlant::LinearizeAt(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) const {
  MSK_DEMAND(q.size() == 5 && qdot.size() == 5, "LinearizeAt: wrong sizes");
  SimTK::State s = impl_->state;
  arm_.SetQ(s, q);
  arm_.SetQDot(s, qdot);
  const AccelerationMap map = arm_.ComputeAccelerationMap(s);
  PlantLinearization l;
  l.qddot_passive = map.qddot0;
  l.qddot_per_force = map.B.leftCols(num_muscles());
  l.qddot_per_reserve = map.B.rightCols(5);
  return l;
}

Eigen::VectorXd ArmPlant::PredictTendonForces(const Eigen::VectorXd& u, double horizon,
                                              const Eigen::VectorXd& qddot_start,
                                              const Eigen::VectorXd& qddot_end) const {
  MSK_DEMAND(u.size() == num_muscles() && horizon > 0 && qddot_start.size() == 5 && qddot_end.size() == 5,
             "PredictTendonForces: bad arguments");
  const SimTK::State& s = impl_->state;
  const Eigen::VectorXd a0 = arm_.activations(s), lm0 = arm_.fiber_lengths(s);
  const Eigen::VectorXd lmt = arm_.MuscleTendonLengths(s), vmt = arm_.MuscleTendonSpeeds(s);
  // l̈_mt = −R·q̈ (the q̇ᵀ(∂²l/∂q²)q̇ term is neglected: the movements are slow).
  const Eigen::MatrixXd R = arm_.MomentArms(s);
  const Eigen::VectorXd acc0 = -R * qddot_start, jerk = -R * (qddot_end - qddot_start) / horizon;
  const std::vector<ActivationDynamics> dyn = activation_dynamics();
  const int steps = std::max(1, static_cast<int>(std::ceil(horizon / kPredictionStep - 1e-9)));
  const double h = horizon / steps;
  Eigen::VectorXd f(num_muscles());
  for (int i = 0; i < num_muscles(); ++i) {
    const ThelenParameters& p = arm_.muscle_parameters()[i];
    auto a_at = [&](double t) { return ActivationAfterWindow(u[i], a0[i], t, dyn[i]).activation; };
    auto lmt_at = [&](double t) { return lmt[i] + t * (vmt[i] + t * (acc0[i] / 2 + t * jerk[i] / 6)); };
    auto v_at = [&](double t, double l) { return EvaluateMuscle(a_at(t), l, lmt_at(t), p).fiber_velocity; };
    double l = lm0[i];
    for (int k = 0; k < steps; ++k) {
      const double t = k * h;
      const double k1 = v_at(t, l);
      const double k2 = v_at(t + 0.5 * h, l + 0.5 * h * k1);
      const double k3 = v_at(t + 0.5 * h, l + 0.5 * h * k2);
      const double k4 = v_at(t + h, l + h * k3);
      l += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    f[i] = EvaluateMuscle(a_at(horizon), l, lmt_at(horizon), p).tendon_force;
  }
  return f;
}

void ArmPlant::Advance(const Eigen::VectorXd& excitation, const Eigen::VectorXd& reserve_torque,
                       double duration) {
  MSK_DEMAND(excitation.size() == num_muscles() && reserve_torque.size() == 5 && duration > 0,
             "Advance: wrong sizes or duration");
  SimTK::State& s = impl_->state;
  arm_.SetExcitations(s, excitation);
  arm_.SetReserveTorques(s, reserve_torque);
  steps_ += IntegrateTo(*impl_->integrator, *impl_->stepper, s, s.getTime() + duration);
  arm_.system().realize(s, SimTK::Stage::Velocity);
  if (arm_.has_contact() && arm_.Contact(s).touching) ++touching_;
}

}  // namespace msk
