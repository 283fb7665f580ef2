#include "pipeline/model/simbody_guard.h"

#include "pipeline/sim/assembly_options.h"

#include "pipeline/control/iterative_learning.h"
#include "pipeline/core/error.h"

namespace msk {

AssemblyControllerOptions AssemblyOptionsFrom(const Experiment& e, const Condition& c) {
  AssemblyControllerOptions o;
  o.control_period = 1.0 / e.controller_rate;
  const GainSet& gains = e.gains.at(c.feedback);
  o.plan.settle_duration = gains.settle.duration;
  o.plan.rotate_duration = gains.rotate.duration;
  o.plan.insert_duration = e.insert_duration;
  o.plan.approach_timeout = e.trial_controller.approach_timeout;
  o.law = ParseExcitationLaw(e.trial_controller.excitation_law);
  o.insert_excitation = ParseInsertExcitation(e.trial_controller.insert_excitation);
  o.gains = gains;
  if (c.controller == "feedback-only") {
    // h_ff ≡ 0: no learning, so every trial would be the same.
    for (StageGains* g : {&o.gains.settle, &o.gains.rotate}) g->K_ff = g->D_ff = 0;
  }
  o.feedback = ParseFeedbackKind(c.feedback);
  o.quantisation_step = e.quantisation_step;
  o.u_L = e.u_L;
  o.u_U = e.u_U;
  o.hold.press_force = e.trial_controller.press_settle;
  o.press_rotate = e.trial_controller.press_rotate;
  o.press_insert = e.trial_controller.press_insert;
  o.hold.stiffness = e.trial_controller.posture_stiffness;
  o.hold.damping = e.trial_controller.posture_damping;
  o.hold.pivot = ParseOrientationPivot(e.trial_controller.orientation_pivot);
  o.hold.reserve_optimal_torque = e.cmc.reserve_optimal_torque;
  return o;
}

namespace {

nlohmann::json GainsJson(const StageGains& g) {
  return {{"K_fb", g.K_fb}, {"D_fb", g.D_fb}, {"K_ff", g.K_ff}, {"D_ff", g.D_ff}, {"alpha", g.alpha}, {"duration_s", g.duration}};
}

nlohmann::json InsertFeedbackJson(const GainSet& g) {
  if (!g.insert) return nullptr;
  nlohmann::json j{{"K_fb", g.insert->K_fb}, {"D_fb", g.insert->D_fb}};
  if (g.insert_gains_in_rotate_below) j["in_rotate_below_mm"] = 1e3 * *g.insert_gains_in_rotate_below;
  return j;
}

}  // namespace

nlohmann::json AssemblyOptionsJson(const AssemblyControllerOptions& o) {
  return {{"control_period_s", o.control_period},
          {"excitation_law", ToString(o.law)},
          {"insert_excitation", ToString(o.insert_excitation)},
          {"settle", GainsJson(o.gains.settle)},
          {"rotate", GainsJson(o.gains.rotate)},
          {"insert_feedback", InsertFeedbackJson(o.gains)},
          {"insert_duration_s", o.plan.insert_duration},
          {"approach_timeout_s", o.plan.approach_timeout},
          {"u_L", o.u_L},
          {"u_U", o.u_U},
          {"press_N", {{"settle", o.hold.press_force}, {"rotate", o.press_rotate}, {"insert", o.press_insert}}},
          {"posture_stiffness_per_s2", o.hold.stiffness},
          {"posture_damping_per_s", o.hold.damping},
          {"orientation_pivot", ToString(o.hold.pivot)},
          {"hold_reserve_optimal_torque_Nm", o.hold.reserve_optimal_torque},
          {"integrator", {{"accuracy", o.integrator.accuracy}}}};
}

int IlcTrialsOf(const Experiment& e, const Condition& c) { return c.controller == "feedback-only" ? 1 : e.ilc_trials; }

std::vector<const StageGains*> GainsOfTicks(const AssemblyControllerOptions& o) {
  const int N = LearningTicks(o);
  std::vector<const StageGains*> gains(static_cast<size_t>(N));
  for (int j = 0; j < N; ++j)
    gains[static_cast<size_t>(j)] = j * o.control_period < o.plan.settle_duration - 1e-9 ? &o.gains.settle : &o.gains.rotate;
  return gains;
}

Eigen::MatrixXd NextFeedforward(const LearningWindow& previous, const std::vector<const StageGains*>& gains_of_tick,
                                const AssemblyControllerOptions& o, int trial, std::optional<double> q_filter_hz,
                                std::optional<double> learn_above_depth) {
  Eigen::MatrixXd e = previous.e, edot = previous.edot;
  if (learn_above_depth) {
    MSK_DEMAND(previous.z.size() == e.rows(), "learning window without the peg's depth");
    for (Eigen::Index j = 0; j < e.rows(); ++j)
      if (DeeperThan(previous.z[j], *learn_above_depth)) e.row(j).setZero(), edot.row(j).setZero();
  }
  Eigen::MatrixXd h_ff = LearnFeedforward(previous.h_ff, e, edot, gains_of_tick, o.G, trial);
  if (q_filter_hz) h_ff = ZeroPhaseLowPass(h_ff, *q_filter_hz, o.control_period);
  return h_ff;
}

SimTK::State RestingStartState(const Arm& arm, const Vector5d& q, const Eigen::VectorXd& activations,
                               const Eigen::VectorXd& excitations, const std::string& where) {
  SimTK::State s = arm.DefaultState();
  arm.SetQ(s, q);
  arm.SetQDot(s, Vector5d::Zero());
  arm.SetActivations(s, activations);
  arm.SetExcitations(s, excitations);
  if (arm.EquilibrateMuscles(s) > 0) throw NumericalError(where + ": no fiber equilibrium at the start state");
  return s;
}

}  // namespace msk
