// The assembly controller of one condition of an experiment (docs/trials.md §2), shared by
// msk-trials and msk-sweep so that both run exactly the same controller:
//   AssemblyOptionsFrom   the experiment's /controller, /gains/<feedback>, /insert,
//                         /excitation_limits, /feedback, /trial_controller → options (W, G and the
//                         dysfunctional flags are left to the caller: they come from artefacts and
//                         the model); the feedback-only baseline gets K_ff = D_ff = 0;
//   AssemblyOptionsJson   those options as JSON (the stages' effective configuration);
//   IlcTrialsOf           trials of the condition (/ilc/trials; 1 for feedback-only: identical);
//   GainsOfTicks          the stage gains of each learning-window tick (Eq. 33–34 use them):
//                         tick j is stage 2's while j·T < T2, stage 3's after (AriePlanner);
//   NextFeedforward       h_ff of trial k ≥ 2 from trial k−1's learning window (Eq. 33–34), then
//                         the experiment's Q-filter when it has one (iterative_learning.h);
//                         with a depth limit d, the ticks whose peg was deeper than d in the
//                         bore contribute no error (e = ė = 0 there: h_ff keeps its value),
//                         since the bore, not the arm, sets the orientation there;
//   RestingStartState     the state a trial starts from: joint angles q, activations and
//                         excitations at rest (q̇ = 0), fibers in equilibrium (Eq. 4).
#pragma once

#include "pipeline/model/simbody_guard.h"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "pipeline/core/experiment.h"
#include "pipeline/model/arm.h"
#include "pipeline/sim/assembly_trial.h"

namespace msk {

AssemblyControllerOptions AssemblyOptionsFrom(const Experiment& experiment, const Condition& condition);

nlohmann::json AssemblyOptionsJson(const AssemblyControllerOptions& options);

int IlcTrialsOf(const Experiment& experiment, const Condition& condition);

std::vector<const StageGains*> GainsOfTicks(const AssemblyControllerOptions& options);

Eigen::MatrixXd NextFeedforward(const LearningWindow& previous, const std::vector<const StageGains*>& gains_of_tick,
                                const AssemblyControllerOptions& options, int trial, std::optional<double> q_filter_hz,
                                std::optional<double> learn_above_depth = std::nullopt);

// NumericalError (prefixed with `where`) when a fiber has no equilibrium.
SimTK::State RestingStartState(const Arm& arm, const Vector5d& q, const Eigen::VectorXd& activations,
                               const Eigen::VectorXd& excitations, const std::string& where);

}  // namespace msk
