#include "pipeline/model/simbody_guard.h"

#include "stages/msk-cmc/cmc_stage.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include "pipeline/control/arm_plant.h"
#include "pipeline/control/cmc.h"
#include "pipeline/control/experiment_options.h"
#include "pipeline/control/orientation_effect.h"
#include "pipeline/core/error.h"
#include "pipeline/core/experiment.h"
#include "pipeline/core/provenance.h"
#include "pipeline/core/units.h"
#include "pipeline/io/artefact_reader.h"
#include "pipeline/io/artefact_writer.h"
#include "pipeline/model/arm.h"
#include "runners/parallel_units.h"

namespace msk::stage {
namespace {

const std::vector<std::string> kMovements = {"approach", "theta_x", "theta_y"};


nlohmann::json OptionsJson(const CmcOptions& o, const ArmPlantOptions& p, const ArmOptions& arm) {
  const StaticOptimizationOptions& so = o.optimizer;
  return {{"window_s", o.window},
          {"kp", o.kp},
          {"kv", o.kv},
          {"force_model", o.force_model == ForceModel::kWindowIntegrated ? "window_integrated" : "frozen"},
          {"state_prediction", o.state_prediction},
          {"force_refits", o.force_refits},
          {"reserve_optimal_torque_Nm", o.reserve_optimal_torque},
          {"lock_optimal_torque_Nm", o.lock_optimal_torque},
          {"max_reserve_torque_Nm", o.max_reserve_torque},
          {"initial_iterations", o.initial_iterations},
          {"static_optimization",
           {{"muscle_cost", so.muscle_cost == MuscleCost::kActivation ? "activation" : "excitation"},
            {"excitation_bounds", {so.excitation_min, so.excitation_max}},
            {"activation_change_weight", so.activation_change_weight},
            {"max_iterations", so.max_iterations},
            {"function_tolerance", so.function_tolerance},
            {"gradient_tolerance", so.gradient_tolerance},
            {"parameter_tolerance", so.parameter_tolerance}}},
          {"plant", {{"integrator", p.integrator}, {"accuracy", p.accuracy}, {"max_step_s", p.max_step}}},
          {"arm", ArmOptionsJson(arm)}};
}

struct Setup {
  Experiment experiment;
  CmcOptions cmc;
  ArmPlantOptions plant;
  ArmOptions arm;  // the force elements of every Arm this stage builds (and records)
  nlohmann::json config;
};

Setup MakeSetup(const CmcRequest& r) {
  Setup s{LoadExperiment(r.experiment), {}, {}, {}, {}};
  s.cmc = CmcOptionsFrom(s.experiment);
  s.config = {{"experiment", StageConfig(s.experiment, "msk-cmc")}, {"cmc", OptionsJson(s.cmc, s.plant, s.arm)}};
  return s;
}

// One movement's result with what the artefact needs.
struct Unit {
  CmcResult result;
  long integrator_steps = 0;
  int touching_samples = 0;
  double wall_time_s = 0;
  Eigen::MatrixXd orientation_effect;  // 2 × n_m at the first sample
};

nlohmann::json SummaryJson(const CmcResult& r, const Unit& u, const std::vector<std::string>& failures) {
  const CmcSummary& s = r.summary;
  nlohmann::json per_dof = nlohmann::json::object();
  for (size_t i = 0; i < r.coordinate_names.size(); ++i) {
    const double ratio = s.peak_net_torque[i] > 0 ? s.peak_reserve[i] / s.peak_net_torque[i] : 0.0;
    per_dof[r.coordinate_names[i]] = {{"tracking_rms_deg", s.rms_error[i] * kDegPerRad},
                                      {"tracking_peak_deg", s.peak_error[i] * kDegPerRad},
                                      {"reserve_peak_Nm", s.peak_reserve[i]},
                                      {"net_torque_peak_Nm", s.peak_net_torque[i]},
                                      {"reserve_ratio", ratio}};
  }
  nlohmann::json per_muscle = nlohmann::json::object();
  for (size_t j = 0; j < r.muscle_names.size(); ++j) {
    const Eigen::Index k = static_cast<Eigen::Index>(j);
    per_muscle[r.muscle_names[j]] = {{"activation_min", r.activation.row(k).minCoeff()},
                                     {"activation_max", r.activation.row(k).maxCoeff()},
                                     {"activation_mean", r.activation.row(k).mean()}};
  }
  return {{"termination", ToString(s.outcome.termination)},
          {"message", s.outcome.message},
          {"duration_s", s.duration_s},
          {"wall_time_s", u.wall_time_s},
          {"real_time_factor", u.wall_time_s > 0 ? s.duration_s / u.wall_time_s : 0.0},
          {"dofs", per_dof},
          {"muscles", per_muscle},
          {"activation_range", {s.min_activation, s.max_activation}},
          {"excitation_range", {s.min_excitation, s.max_excitation}},
          {"solver", {{"total_iterations", s.total_iterations},
                      {"max_window_iterations", s.max_window_iterations},
                      {"nonconverged_windows", s.nonconverged_windows},
                      {"worst_kkt_residual", s.worst_kkt_residual},
                      {"force_prediction_rms_N", std::isfinite(s.force_prediction_rms)
                                                     ? nlohmann::json(s.force_prediction_rms)
                                                     : nlohmann::json(nullptr)},
                      {"integrator_steps", u.integrator_steps}}},
          {"contact_samples", u.touching_samples},
          {"locked_coordinates", [&] {
             std::vector<std::string> names;
             for (int c : r.locked_coordinates) names.push_back(r.coordinate_names[static_cast<size_t>(c)]);
             return names;
           }()},
          {"criteria_met", failures.empty()},
          {"criteria_failures", failures}};
}

}  // namespace

nlohmann::json CmcConfig(const CmcRequest& r) { return MakeSetup(r).config; }

std::string RunCmcStage(const CmcRequest& r, Progress& progress) {
  const Setup s = MakeSetup(r);
  const io::ArtefactReader movements(r.movements, "movements");
  movements.RequireInput("model", r.model);  // refuses a movement file made from another model
  const std::unique_ptr<Arm> arm = Arm::Load(r.model, s.arm);
  if (movements.Strings("/coordinate_names") != arm->coordinate_names())
    throw InputError(r.movements, "/coordinate_names", "the movements' coordinates differ from the model's");

  Provenance prov;
  prov.tool = "msk-cmc";
  prov.inputs = {DescribeInput("model", r.model), DescribeInput("movements", r.movements)};
  for (auto& f : DescribeExperimentInputs("msk-cmc", r.experiment)) prov.inputs.push_back(f);
  prov.config = s.config;
  prov.seed = r.seed ? *r.seed : s.experiment.seed;
  if (!r.force && io::IsUpToDate(r.out, "activations", prov)) return r.out + " is up to date (use --force to recompute)";

  std::map<std::string, JointTrajectory> trajectories;
  for (const std::string& name : kMovements) {
    const std::string g = "/movements/" + name;
    JointTrajectory m;
    const Eigen::VectorXd t = movements.Vector(g + "/t");
    m.q = movements.Matrix(g + "/q_d");
    m.qdot = movements.Matrix(g + "/qdot_d");
    m.qddot = movements.Matrix(g + "/qddot_d");
    if (t.size() < 2) throw InputError(r.movements, g + "/t", "expected at least 2 samples");
    m.dt = (t[t.size() - 1] - t[0]) / static_cast<double>(t.size() - 1);
    if (std::abs(m.dt - 1.0 / s.experiment.controller_rate) > 1e-9 * m.dt)
      throw InputError(r.movements, g + "/t",
                       "sampled every " + std::to_string(m.dt) + " s, but the experiment's controller rate is " +
                           std::to_string(s.experiment.controller_rate) + " Hz");
    trajectories[name] = std::move(m);
  }

  io::ArtefactWriter w("activations", r.out, prov);
  std::set<std::string> done;
  if (!r.force) {
    std::string note;
    for (const std::string& unit : w.Resume(&note)) done.insert(unit.substr(unit.rfind('/') + 1));
    if (!note.empty()) progress.Note("msk-cmc: " + note);
  }
  w.PutStrings("/muscle_names", arm->muscle_names());
  w.PutStrings("/coordinate_names", arm->coordinate_names());

  // Coordinates locked while tracking the basic movements (/cmc/basic_movements_locked).
  std::vector<int> locked;
  const std::vector<std::string> coords = arm->coordinate_names();
  for (const std::string& c : s.experiment.cmc.basic_movements_locked)
    locked.push_back(static_cast<int>(std::find(coords.begin(), coords.end(), c) - coords.begin()));
  runners::RunUnits<Unit>(
      kMovements, done, r.threads,
      [&](const std::string& name) {
        // One Arm per task: sharing one Arm between threads (one State each) fails inside
        // Simbody ("State Cache entry was out of date with respect to one of its explicit
        // prerequisites", measured with --threads 2), so each movement builds its own.
        const Arm task_arm(arm->spec(), s.arm);
        ArmPlant plant(task_arm, s.plant);
        Unit u;
        CmcOptions options = s.cmc;
        if (name != "approach") options.locked_coordinates = locked;
        try {
          u.result = RunCmc(plant, trajectories.at(name), options);
        } catch (const NumericalError& e) {
          throw NumericalError("movement " + name + " of " + r.movements + ": " + e.what());
        }
        u.integrator_steps = plant.integrator_steps();
        u.touching_samples = plant.touching_samples();
        u.wall_time_s = u.result.summary.wall_time_s;
        u.orientation_effect = OrientationEffect(task_arm, u.result.q.row(0).transpose(), u.result.qdot.row(0).transpose(),
                                                 u.result.activation.col(0));
        return u;
      },
      [&](const std::string& name, Unit&& u) {
        const CmcResult& c = u.result;
        const std::string g = "/movements/" + name;
        const std::vector<std::string> failures = CheckCmcCriteria(c);
        w.PutVector(g + "/t", c.t);
        w.PutMatrix(g + "/U", c.excitation);
        w.PutMatrix(g + "/A", c.activation);
        w.PutMatrix(g + "/muscle_force", c.muscle_force);
        w.PutMatrix(g + "/q", c.q);
        w.PutMatrix(g + "/q_d", c.q_desired);
        w.PutMatrix(g + "/tracking_error", c.tracking_error);
        w.PutMatrix(g + "/reserve_torque", c.reserve_torque);
        w.PutMatrix(g + "/net_torque", c.net_torque);
        w.PutInts(g + "/solver_iterations",
                  std::vector<std::int64_t>(c.solver_iterations.data(), c.solver_iterations.data() + c.solver_iterations.size()));
        w.PutVector(g + "/solver_cost", c.solver_cost);
        w.PutMatrix(g + "/orientation_effect", u.orientation_effect);
        w.PutJsonAttribute(g, "summary", SummaryJson(c, u, failures));
        w.Checkpoint(g);
        char line[200];
        std::snprintf(line, sizeof line, "%s: %.2f s in %.2f s wall, tracking RMS max %.3f deg, peak max %.3f deg%s",
                      name.c_str(), c.summary.duration_s, u.wall_time_s, c.summary.rms_error.maxCoeff() * kDegPerRad,
                      c.summary.peak_error.maxCoeff() * kDegPerRad, failures.empty() ? "" : " (criteria NOT met)");
        progress.Note("msk-cmc: " + std::string(line));
        for (const std::string& f : failures) progress.Note("msk-cmc: " + name + ": " + f);
      },
      progress);
  w.Commit();
  return "wrote " + r.out;
}

}  // namespace msk::stage
