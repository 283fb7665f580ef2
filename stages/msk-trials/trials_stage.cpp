#include "pipeline/model/simbody_guard.h"

#include "stages/msk-trials/trials_stage.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include <Eigen/SVD>

#include "pipeline/control/iterative_learning.h"
#include "pipeline/control/orientation_effect.h"
#include "pipeline/core/error.h"
#include "pipeline/core/experiment.h"
#include "pipeline/core/provenance.h"
#include "pipeline/core/units.h"
#include "pipeline/io/artefact_reader.h"
#include "pipeline/io/artefact_writer.h"
#include "pipeline/io/hdf5_store.h"
#include "pipeline/model/arm.h"
#include "pipeline/model/task_contact.h"
#include "pipeline/sim/assembly_options.h"
#include "pipeline/sim/assembly_trial.h"
#include "pipeline/sim/trial_metrics.h"

namespace msk::stage {
namespace {


struct Inputs {
  std::string synergies, activations;
};

Inputs SortInputs(const std::vector<std::string>& files) {
  const auto sorted = io::SortInputsByKind(files, {"synergies", "activations"}, {"msk-synergies", "msk-cmc"}, "msk-trials");
  return {sorted.at("synergies"), sorted.at("activations")};
}

struct Setup {
  Experiment experiment;
  Condition condition;
  AssemblyControllerOptions controller;
  int trials = 1;
  nlohmann::json config;
};

// Everything but W and G, which come from the artefacts and the arm.
Setup MakeSetup(const TrialsRequest& r) {
  Setup s{LoadExperiment(r.experiment), {}, {}, 1, {}};
  s.condition = s.experiment.condition(r.condition);
  s.controller = AssemblyOptionsFrom(s.experiment, s.condition);
  s.trials = IlcTrialsOf(s.experiment, s.condition);
  const Experiment& e = s.experiment;
  const AssemblyControllerOptions& o = s.controller;
  s.config = {{"experiment", StageConfig(e, "msk-trials")},
              {"condition",
               {{"name", s.condition.name},
                {"feedback", s.condition.feedback},
                {"controller", s.condition.controller},
                {"dysfunctional_muscles", s.condition.dysfunctional_muscles},
                {"trials", s.trials}}},
              {"controller", AssemblyOptionsJson(o)}};
  return s;
}

// The state every trial starts from: the approach's first sample (at rest), fibers in
// equilibrium.
SimTK::State InitialState(const Arm& arm, const io::ArtefactReader& activations) {
  return RestingStartState(arm, activations.Matrix("/movements/approach/q").row(0).transpose(),
                           activations.Matrix("/movements/approach/A").col(0),
                           activations.Matrix("/movements/approach/U").col(0), activations.path());
}

// The muscle-space baseline's map from the orientation error to the 16 excitations: each
// muscle's own effect on (θx, θy) at the start of stage 2 (orientation_effect.h), each
// column scaled so that its instantaneous gain E·G on its own DoF equals the synergy
// channel's E·W_C (docs/trials.md §6).
Eigen::MatrixXd MuscleMap(const Eigen::MatrixXd& E, const Eigen::MatrixXd& W_C) {
  Eigen::MatrixXd G = E.transpose();
  for (int c = 0; c < 2; ++c) {
    const double own = E.row(c).dot(G.col(c)), synergy = std::abs(E.row(c).dot(W_C.col(c)));
    G.col(c) *= own > 0 ? synergy / own : 0.0;
  }
  return G;
}

std::vector<std::int64_t> ToInts(const std::vector<int>& v) { return {v.begin(), v.end()}; }

Eigen::VectorXd ToVector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

std::string TrialName(int k) {
  char name[16];
  std::snprintf(name, sizeof name, "%04d", k);
  return name;
}

nlohmann::json MetricsJson(const AssemblyTrialMetrics& m, const AssemblyTrialResult& t) {
  return {{"success", m.success},
          {"insertion_depth_mm", m.insertion_depth * 1e3},
          {"max_penetration_mm", m.max_penetration * 1e3},
          {"contact_force_peak_N", m.contact_force_peak},
          {"mean_orientation_error_deg", m.mean_orientation_error * kDegPerRad},
          {"mean_orientation_error_settle_deg", m.mean_orientation_error_settle * kDegPerRad},
          {"mean_orientation_error_rotate_deg", m.mean_orientation_error_rotate * kDegPerRad},
          {"stage_start_s", m.stage_start},
          {"touched_in_approach", m.touched},
          {"all_finite", m.all_finite},
          {"wall_time_s", t.summary.wall_time},
          {"integrator_steps", t.summary.steps},
          {"status", m.status},
          {"message", t.summary.message}};
}

void PutTrial(io::ArtefactWriter& w, const std::string& g, const AssemblyRecord& r) {
  w.PutVector(g + "/t", ToVector(r.t));
  w.PutInts(g + "/stage", ToInts(r.stage));
  w.PutMatrix(g + "/q", r.q);
  w.PutMatrix(g + "/theta", r.theta);
  w.PutMatrix(g + "/theta_seen", r.theta_seen);
  w.PutMatrix(g + "/theta_d", r.theta_d);
  w.PutMatrix(g + "/e", r.e);
  w.PutInts(g + "/touching", ToInts(r.touching));
  w.PutMatrix(g + "/pose", r.pose);
  w.PutMatrix(g + "/contact_force", r.contact_force);
  w.PutVector(g + "/penetration", ToVector(r.penetration));
  w.PutMatrix(g + "/h_fb", r.h_fb);
  w.PutMatrix(g + "/h_ff", r.h_ff);
  w.PutMatrix(g + "/u", r.u.transpose());
  w.PutMatrix(g + "/a", r.a.transpose());
  w.PutMatrix(g + "/muscle_force", r.muscle_force.transpose());
}

// The learning window of a stored trial (resume): e and h_ff of its stage-2/3 rows, ė
// recomputed exactly as ErrorRate did (backward difference, 0 at the first row).
LearningWindow WindowFromTree(const io::ArtefactTree& tree, const std::string& g, int N, int channels,
                              double period, const std::string& file) {
  const io::Dataset* stage = tree.find(g + "/stage");
  const io::Dataset* e = tree.find(g + "/e");
  const io::Dataset* h = tree.find(g + "/h_ff");
  const io::Dataset* pose = tree.find(g + "/pose");
  if (!stage || !e || !h || h->dims.size() != 2 || static_cast<int>(h->dims[1]) != channels || !pose ||
      pose->dims.size() != 2 || pose->dims[1] != 6)
    throw InputError(file, g, "checkpointed trial lacks stage, e, h_ff or pose of the expected shape");
  LearningWindow w;
  w.e = Eigen::MatrixXd::Zero(N, 2);
  w.edot = Eigen::MatrixXd::Zero(N, 2);
  w.h_ff = Eigen::MatrixXd::Zero(N, channels);
  w.z = Eigen::VectorXd::Zero(N);
  int j = 0;
  for (size_t row = 0; row < stage->i64.size() && j < N; ++row) {
    if (stage->i64[row] != 2 && stage->i64[row] != 3) continue;
    for (int c = 0; c < 2; ++c) w.e(j, c) = e->f64[row * 2 + static_cast<size_t>(c)];
    for (int c = 0; c < channels; ++c) w.h_ff(j, c) = h->f64[row * static_cast<size_t>(channels) + static_cast<size_t>(c)];
    w.z[j] = pose->f64[row * 6 + 2];
    if (j > 0) w.edot.row(j) = (w.e.row(j) - w.e.row(j - 1)) / period;
    ++j;
  }
  return w;
}

}  // namespace

nlohmann::json TrialsConfig(const TrialsRequest& r) { return MakeSetup(r).config; }

std::string RunTrialsStage(const TrialsRequest& r, Progress& progress) {
  Setup s = MakeSetup(r);
  AssemblyControllerOptions& o = s.controller;
  const Inputs in = SortInputs(r.inputs);
  const io::ArtefactReader synergies(in.synergies, "synergies");
  const io::ArtefactReader activations(in.activations, "activations");
  activations.RequireInput("model", r.model);
  synergies.RequireInput("activations", in.activations);
  io::RequireSameExperimentSections(activations, r.experiment);
  io::RequireSameExperimentSections(synergies, r.experiment);

  // The experiment's task (friction; its clearance checked) on the model's contact (task_contact.h).
  const std::unique_ptr<Arm> arm = std::make_unique<Arm>(WithExperimentTask(LoadModelSpec(r.model), s.experiment));
  const std::vector<std::string> muscles = arm->muscle_names();
  if (synergies.Strings("/muscle_names") != muscles)
    throw InputError(in.synergies, "/muscle_names", "the synergies' muscles differ from the model's");
  if (activations.Strings("/muscle_names") != muscles)
    throw InputError(in.activations, "/muscle_names", "the activations' muscles differ from the model's");
  const int nm = arm->num_muscles();
  o.dysfunctional.assign(static_cast<size_t>(nm), false);
  for (const std::string& name : s.condition.dysfunctional_muscles) {
    const auto it = std::find(muscles.begin(), muscles.end(), name);
    if (it == muscles.end())
      throw InputError(r.experiment, "/dysfunction_sets/" + std::to_string(s.condition.dysfunctional_muscles.size()),
                       "names muscle \"" + name + "\", which the model does not have");
    o.dysfunctional[static_cast<size_t>(it - muscles.begin())] = true;
  }
  const Eigen::MatrixXd W_C = synergies.Matrix("/W_C");
  const Eigen::MatrixXd U = activations.Matrix("/movements/approach/U");
  const Eigen::VectorXd t_approach = activations.Vector("/movements/approach/t");
  if (t_approach.size() >= 2 &&
      std::abs((t_approach[1] - t_approach[0]) - o.control_period) > 1e-9 * o.control_period)
    throw InputError(in.activations, "/movements/approach/t", "sampled at another rate than the experiment's controller");

  Provenance prov;
  prov.tool = "msk-trials";
  prov.inputs = {DescribeInput("model", r.model), DescribeInput("synergies", in.synergies),
                 DescribeInput("activations", in.activations)};
  for (auto& f : DescribeExperimentInputs("msk-trials", r.experiment)) prov.inputs.push_back(f);
  prov.config = s.config;
  prov.seed = r.seed ? *r.seed : s.experiment.seed;
  if (!r.force && io::IsUpToDate(r.out, "trials", prov)) return r.out + " is up to date (use --force to recompute)";

  // Stage 1 is open loop and the same in every trial: run it once (docs/trials.md §3).
  o.W = W_C;
  o.G = Eigen::Matrix2d::Identity();
  const SimTK::State initial = InitialState(*arm, activations);
  ApproachResult approach;
  try {
    approach = RunApproach(*arm, initial, U, o);
  } catch (const NumericalError& e) {
    throw NumericalError(r.condition + ": " + e.what());
  }
  if (s.condition.controller == "muscle-ilc") {
    const Eigen::MatrixXd E = OrientationEffect(*arm, arm->q(approach.final_state), arm->qdot(approach.final_state),
                                                arm->activations(approach.final_state));
    o.G = MuscleMap(E, W_C);
    o.W = Eigen::MatrixXd::Identity(nm, nm);
  }
  const Eigen::VectorXd u0 = TonicExcitation(*arm, approach, o);
  const int N = LearningTicks(o);

  io::ArtefactWriter w("trials", r.out, prov);
  std::set<std::string> done;
  if (!r.force) {
    std::string note;
    done = w.Resume(&note);
    if (!note.empty()) progress.Note("msk-trials: " + note);
  }
  w.PutAttribute("/", "experiment", s.experiment.name);
  w.PutAttribute("/", "condition", s.condition.name);
  w.PutAttribute("/", "feedback", s.condition.feedback);
  w.PutAttribute("/", "controller", s.condition.controller);
  w.PutAttribute("/", "excitation_law", std::string(ToString(o.law)));
  w.PutStrings("/muscle_names", muscles);
  w.PutStrings("/dysfunctional_muscles", s.condition.dysfunctional_muscles);
  w.PutMatrix("/W_C", W_C);
  w.PutVector("/u0", u0);
  w.PutVector("/initial_q", arm->q(initial));

  // The synergy → orientation sensitivity at the start of stage 2 (central differences).
  if (!done.count("/sensitivity")) {
    const double dh = s.experiment.trial_controller.sensitivity_step;
    const double horizon = s.experiment.trial_controller.sensitivity_horizon;
    Eigen::Matrix2d S;
    for (int j = 0; j < 2; ++j) {
      const Eigen::Vector2d v = Eigen::Vector2d::Unit(j) * dh;
      S.col(j) = (ProbeOrientation(*arm, approach, o, u0, v, horizon) - ProbeOrientation(*arm, approach, o, u0, -v, horizon)) /
                 (2 * dh);
    }
    const Eigen::JacobiSVD<Eigen::Matrix2d> svd(S);
    const Eigen::Vector2d sv = svd.singularValues();
    const double cond = sv[1] > 0 ? sv[0] / sv[1] : std::numeric_limits<double>::infinity();
    w.PutMatrix("/sensitivity/S", S);
    w.PutScalar("/sensitivity/condition_number", std::isfinite(cond) ? cond : 1e300);
    const Vector5d q_settle = arm->q(approach.final_state);  // one object: begin and end below must be of the same
    w.PutJsonAttribute("/sensitivity", "summary",
                       {{"step", dh},
                        {"horizon_s", horizon},
                        {"t_s", approach.t_settle},
                        {"touched", approach.touched},
                        {"q_rad", std::vector<double>(q_settle.data(), q_settle.data() + q_settle.size())},
                        {"singular_values", {sv[0], sv[1]}},
                        {"excitation_law", ToString(o.law)}});
    w.Checkpoint("/sensitivity");
    char line[200];
    std::snprintf(line, sizeof line, "sensitivity at stage 2 (t = %.2f s): S = [%.3f %.3f; %.3f %.3f] rad per unit h, cond %.1f",
                  approach.t_settle, S(0, 0), S(0, 1), S(1, 0), S(1, 1), cond);
    progress.Note("msk-trials: " + std::string(line));
  }

  const std::vector<const StageGains*> gains_of_tick = GainsOfTicks(o);
  LearningWindow previous;
  std::vector<nlohmann::json> metrics;
  for (int k = 1; k <= s.trials; ++k) {
    const std::string g = "/trials/" + TrialName(k);
    if (done.count(g)) {
      previous = WindowFromTree(w.tree(), g, N, static_cast<int>(o.W.cols()), o.control_period, w.partial_path());
      metrics.push_back(nlohmann::json::parse(io::GetStringAttribute(w.tree(), g, "metrics", w.partial_path())));
      continue;
    }
    Eigen::MatrixXd h_ff = Eigen::MatrixXd::Zero(N, o.W.cols());
    if (k > 1) {
      h_ff = NextFeedforward(previous, gains_of_tick, o, k, s.experiment.ilc_q_filter_hz,
                             s.experiment.ilc_learn_above_depth);  // Eq. 33–34, Q
    }
    AssemblyTrialResult trial = RunAssemblyTrial(*arm, approach, o, h_ff, u0);
    const AssemblyTrialMetrics m = ComputeTrialMetrics(trial, s.experiment.success_depth, arm->geometry().hole_radius - arm->geometry().peg_radius);
    PutTrial(w, g, trial.record);
    const nlohmann::json mj = MetricsJson(m, trial);
    w.PutJsonAttribute(g, "metrics", mj);
    w.Checkpoint(g);
    metrics.push_back(mj);
    previous = std::move(trial.window);
    char line[240];
    std::snprintf(line, sizeof line, "%s trial %d: error %.3f deg, depth %.1f mm%s, penetration %.4f mm, %.1f s wall%s",
                  s.condition.name.c_str(), k, m.mean_orientation_error * kDegPerRad, m.insertion_depth * 1e3,
                  m.success ? " (inserted)" : "", m.max_penetration * 1e3, trial.summary.wall_time,
                  m.status == "completed" ? "" : (" [" + m.status + "]").c_str());
    progress.Note("msk-trials: " + std::string(line));
  }

  Eigen::VectorXd err(s.trials), err2(s.trials), err3(s.trials), depth(s.trials), pen(s.trials);
  std::vector<std::int64_t> success(static_cast<size_t>(s.trials));
  // A trial that stopped before a stage has no error for it: NaN in metrics, null in its JSON
  // (JSON has no NaN), NaN again in the learning curve. get<double>() on null used to throw
  // after every trial had run.
  const auto error_rad = [](const nlohmann::json& m, const char* key) {
    const nlohmann::json& v = m.at(key);
    return v.is_null() ? std::nan("") : v.get<double>() / kDegPerRad;
  };
  for (int k = 0; k < s.trials; ++k) {
    const nlohmann::json& m = metrics[static_cast<size_t>(k)];
    err[k] = error_rad(m, "mean_orientation_error_deg");
    err2[k] = error_rad(m, "mean_orientation_error_settle_deg");
    err3[k] = error_rad(m, "mean_orientation_error_rotate_deg");
    depth[k] = m.at("insertion_depth_mm").get<double>() * 1e-3;
    pen[k] = m.at("max_penetration_mm").get<double>() * 1e-3;
    success[static_cast<size_t>(k)] = m.at("success").get<bool>() ? 1 : 0;
  }
  w.PutVector("/learning_curve/mean_orientation_error", err);
  w.PutVector("/learning_curve/mean_orientation_error_settle", err2);
  w.PutVector("/learning_curve/mean_orientation_error_rotate", err3);
  w.PutVector("/learning_curve/insertion_depth", depth);
  w.PutVector("/learning_curve/max_penetration", pen);
  w.PutInts("/learning_curve/success", success);
  w.Commit();
  char line[200];
  std::snprintf(line, sizeof line, "wrote %s: %d trials, last error %.3f deg, depth %.1f mm (%s)", r.out.c_str(), s.trials,
                err[s.trials - 1] * kDegPerRad, depth[s.trials - 1] * 1e3, success.back() ? "inserted" : "not inserted");
  return line;
}

}  // namespace msk::stage
