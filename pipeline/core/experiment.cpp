#include "pipeline/core/experiment.h"

#include <cmath>

#include "pipeline/core/error.h"
#include "pipeline/core/json_config.h"
#include "pipeline/core/provenance.h"
#include "pipeline/core/units.h"

namespace msk {
namespace {

constexpr double kMm = 1e-3;

StageGains Gains(const nlohmann::json& j) {
  StageGains g;
  g.K_fb = j.at("K_fb");
  g.D_fb = j.at("D_fb");
  g.K_ff = j.at("K_ff");
  g.D_ff = j.at("D_ff");
  g.alpha = j.at("alpha");
  g.duration = j.at("duration_s");
  return g;
}

}  // namespace

nlohmann::json Experiment::section(const std::string& pointer) const {
  return json.at(nlohmann::json::json_pointer(pointer));
}

const Condition& Experiment::condition(const std::string& name) const {
  for (const auto& c : conditions)
    if (c.name == name) return c;
  throw InputError(file, "/conditions", "no condition \"" + name + "\" in this experiment");
}

Experiment ExperimentFromJson(const nlohmann::json& doc, const std::string& file) {
  ValidateJson(doc, "experiment", file);
  Experiment e;
  e.file = file;
  e.json = doc;
  e.name = doc.at("name");
  e.description = doc.at("description");
  e.seed = doc.at("seed").get<std::uint64_t>();
  e.controller_rate = doc.at("/controller/rate_hz"_json_pointer);
  for (int i = 0; i < 3; ++i) {
    e.initial_position[i] = doc.at("/initial_state/position_mm"_json_pointer)[i].get<double>() * kMm;
    e.initial_orientation[i] = doc.at("/initial_state/orientation_deg"_json_pointer)[i].get<double>() * kRadPerDeg;
  }
  const auto& task = doc.at("task");
  e.clearance = task.at("clearance_mm").get<double>() * kMm;
  e.mu_static = task.at("/friction/static"_json_pointer);
  e.mu_dynamic = task.at("/friction/dynamic"_json_pointer);
  e.mu_viscous = task.at("/friction/viscous"_json_pointer);
  e.success_depth = task.at("success_depth_mm").get<double>() * kMm;
  const auto& mv = doc.at("movements");
  e.approach_speed = mv.at("/approach/speed_mm_per_s"_json_pointer).get<double>() * kMm;
  e.approach_stop_above_contact = mv.at("/approach/stop_above_contact_mm"_json_pointer).get<double>() * kMm;
  for (const auto& [name, slot] : {std::make_pair("theta_x", &e.theta_x), std::make_pair("theta_y", &e.theta_y)}) {
    const auto& b = mv.at(name);
    slot->amplitude = b.at("amplitude_deg").get<double>() * kRadPerDeg;
    slot->duration = b.at("duration_s").get<double>();
    slot->centre = {b.at("centre_deg")[0].get<double>() * kRadPerDeg, b.at("centre_deg")[1].get<double>() * kRadPerDeg};
  }
  if (mv.contains("basic_position_mm")) {
    const auto& p = mv.at("basic_position_mm");
    e.basic_position = std::array<double, 3>{p[0].get<double>() * kMm, p[1].get<double>() * kMm, p[2].get<double>() * kMm};
  }
  const auto& ik = mv.at("inverse_kinematics");
  e.ik.position_weight = ik.at("position_weight_per_m");
  e.ik.orientation_weight = ik.at("orientation_weight_per_rad");
  e.ik.smoothness_weight = ik.at("smoothness_weight");
  e.ik.max_iterations = ik.at("max_iterations");
  e.ik.max_position_residual = ik.at("max_position_residual_mm").get<double>() * kMm;
  e.ik.max_orientation_residual = ik.at("max_orientation_residual_deg").get<double>() * kRadPerDeg;
  const auto& cmc = doc.at("cmc");
  e.cmc.window = cmc.at("window_s");
  e.cmc.kp = cmc.at("kp");
  e.cmc.kv = cmc.at("kv");
  e.cmc.excitation_min = cmc.at("excitation_bounds")[0];
  e.cmc.excitation_max = cmc.at("excitation_bounds")[1];
  e.cmc.reserve_optimal_torque = cmc.at("reserve_optimal_torque_Nm");
  e.cmc.basic_movements_locked = cmc.at("basic_movements_locked").get<std::vector<std::string>>();
  const auto& syn = doc.at("synergies");
  e.synergies.per_dof = syn.at("per_dof");
  if (!syn.at("sparseness").is_null()) e.synergies.sparseness = syn.at("sparseness").get<double>();
  e.synergies.restarts = syn.at("restarts");
  e.synergies.max_iterations = syn.at("max_iterations");
  e.synergies.tolerance = syn.at("tolerance");
  e.synergies.window = syn.at("window");
  if (!syn.at("activation_floor").is_null()) e.synergies.activation_floor = syn.at("activation_floor").get<double>();
  e.synergies.direction = syn.at("direction");
  e.u_L = doc.at("/excitation_limits/u_L"_json_pointer);
  e.u_U = doc.at("/excitation_limits/u_U"_json_pointer);
  e.quantisation_step = doc.at("/feedback/quantisation_step_deg"_json_pointer).get<double>() * kRadPerDeg;
  for (const char* fb : {"high-precision", "low-precision"}) {
    const auto& g = doc.at("gains").at(fb);
    e.gains[fb] = {Gains(g.at("settle")), Gains(g.at("rotate")), std::nullopt, std::nullopt};
    if (g.contains("insert")) {
      StageGains insert;
      insert.K_fb = g.at("/insert/K_fb"_json_pointer);
      insert.D_fb = g.at("/insert/D_fb"_json_pointer);  // its duration is /insert's (Experiment::insert_duration)
      e.gains[fb].insert = insert;
      if (g.at("insert").contains("in_rotate_below_mm"))
        e.gains[fb].insert_gains_in_rotate_below = kMm * g.at("/insert/in_rotate_below_mm"_json_pointer).get<double>();
    }
  }
  e.insert_duration = doc.at("/insert/duration_s"_json_pointer);
  e.ilc_trials = doc.at("/ilc/trials"_json_pointer);
  if (doc.at("ilc").contains("q_filter_hz")) e.ilc_q_filter_hz = doc.at("/ilc/q_filter_hz"_json_pointer).get<double>();
  if (doc.at("ilc").contains("learn_above_depth_mm"))
    e.ilc_learn_above_depth = kMm * doc.at("/ilc/learn_above_depth_mm"_json_pointer).get<double>();
  for (auto it = doc.at("dysfunction_sets").begin(); it != doc.at("dysfunction_sets").end(); ++it)
    e.dysfunction_sets[std::stoi(it.key())] = it.value().get<std::vector<std::string>>();

  const auto& tc = doc.at("trial_controller");
  e.trial_controller.excitation_law = tc.at("excitation_law");
  e.trial_controller.press_settle = tc.at("/press_N/settle"_json_pointer);
  e.trial_controller.press_rotate = tc.at("/press_N/rotate"_json_pointer);
  e.trial_controller.press_insert = tc.at("/press_N/insert"_json_pointer);
  e.trial_controller.posture_stiffness = tc.at("posture_stiffness_per_s2");
  e.trial_controller.posture_damping = tc.at("posture_damping_per_s");
  e.trial_controller.insert_excitation = tc.at("insert_excitation");
  if (tc.contains("orientation_pivot")) e.trial_controller.orientation_pivot = tc.at("orientation_pivot");
  e.trial_controller.approach_timeout = tc.at("approach_timeout_s");
  e.trial_controller.sensitivity_step = tc.at("/sensitivity/step"_json_pointer);
  e.trial_controller.sensitivity_horizon = tc.at("/sensitivity/horizon_s"_json_pointer);

  // Cross-field rules.
  if (!(e.u_L < e.u_U))
    throw InputError(file, "/excitation_limits", "expected u_L < u_U, got " + std::to_string(e.u_L) + " and " +
                                                     std::to_string(e.u_U));
  if (!(e.cmc.excitation_min < e.cmc.excitation_max))
    throw InputError(file, "/cmc/excitation_bounds", "expected [lower, upper] with lower < upper");
  for (const auto& [fb, g] : e.gains)
    if (g.insert && e.trial_controller.insert_excitation == "u_L")
      throw InputError(file, "/gains/" + fb + "/insert",
                       "stage-4 orientation feedback needs /trial_controller/insert_excitation \"tonic\" (u_L holds every muscle at its minimum)");
  if (e.mu_dynamic > e.mu_static)
    throw InputError(file, "/task/friction/dynamic", "expected dynamic friction <= static friction");
  for (const auto& [k, muscles] : e.dysfunction_sets)
    if (static_cast<int>(muscles.size()) != k)
      throw InputError(file, "/dysfunction_sets/" + std::to_string(k),
                       "expected " + std::to_string(k) + " muscles, got " + std::to_string(muscles.size()));
  const auto& conds = doc.at("conditions");
  for (size_t i = 0; i < conds.size(); ++i) {
    Condition c;
    c.name = conds[i];
    if (c.name == "high-precision" || c.name == "low-precision") {
      c.feedback = c.name;
    } else if (c.name == "baseline-feedback-only" || c.name == "baseline-muscle-ilc") {
      c.feedback = "high-precision";
      c.controller = c.name == "baseline-feedback-only" ? "feedback-only" : "muscle-ilc";
    } else {
      c.feedback = "high-precision";
      const int k = std::stoi(c.name.substr(std::string("dysfunction-").size()));
      if (!e.dysfunction_sets.count(k))
        throw InputError(file, "/conditions/" + std::to_string(i),
                         "condition " + c.name + " needs /dysfunction_sets/" + std::to_string(k));
      c.dysfunctional_muscles = e.dysfunction_sets.at(k);
    }
    e.conditions.push_back(c);
  }
  return e;
}

const std::vector<std::string>& ExperimentSectionsOf(const std::string& stage) {
  static const std::map<std::string, std::vector<std::string>> table = {
      {"msk-movements", {"/controller", "/initial_state", "/task", "/movements"}},
      {"msk-cmc", {"/controller", "/cmc"}},
      {"msk-synergies", {"/synergies", "/seed"}},
      {"msk-trials", {"/controller", "/initial_state", "/task", "/excitation_limits", "/feedback", "/gains",
                      "/insert", "/ilc", "/dysfunction_sets", "/trial_controller", "/seed"}},
      {"msk-report", {"/name", "/description", "/conditions", "/task", "/ilc"}},
      // The sweep re-solves the approach (movements, CMC) for each start and runs the trials'
      // controller (docs/sweep.md §2).
      {"msk-sweep", {"/controller", "/initial_state", "/task", "/movements", "/cmc", "/excitation_limits", "/feedback",
                     "/gains", "/insert", "/ilc", "/dysfunction_sets", "/trial_controller", "/seed", "/sweep"}},
  };
  auto it = table.find(stage);
  if (it == table.end()) {
    std::string known;
    for (const auto& [name, sections] : table) known += (known.empty() ? "" : ", ") + name;
    throw InputError("", "stage", "unknown stage \"" + stage + "\"; expected one of " + known);
  }
  return it->second;
}

std::vector<InputFile> DescribeExperimentInputs(const std::string& stage, const std::string& path) {
  std::vector<InputFile> out;
  for (const auto& section : ExperimentSectionsOf(stage)) out.push_back(DescribeInput("experiment", path, section));
  return out;
}

nlohmann::json StageConfig(const Experiment& e, const std::string& stage) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& section : ExperimentSectionsOf(stage)) out[section] = e.section(section);
  return out;
}

Experiment LoadExperiment(const std::string& path) { return ExperimentFromJson(ReadJsonFile(path), path); }

}  // namespace msk
