// The experiment configuration (datasets/experiments/*.json, checked against
// schemas/experiment.schema.json), as typed values in SI units (m, s, rad).
// The JSON uses mm/deg/s in key names for people; this struct is what the
// library uses. Cross-field rules a JSON Schema cannot say (u_L < u_U, the
// dysfunction set k has k muscles, a condition names a defined set, ...)
// are checked here with the same "file: /json/pointer: expected ..." errors.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace msk {

struct StageGains {  // one row of docs/method.md §5's tables
  double K_fb = 0, D_fb = 0, K_ff = 0, D_ff = 0, alpha = 0;
  double duration = 0;  // s
};

struct GainSet {
  StageGains settle;  // ARIE stage 2
  StageGains rotate;  // ARIE stage 3
  // Stage 4: PD feedback holding θd = 0 (K_fb, D_fb only; no learning, the window is
  // stages 2–3). nullopt = no orientation control in stage 4, the paper's stage 4.
  std::optional<StageGains> insert;
  // With insert set: stage-3 ticks whose peg (bottom-face centre) is deeper than this below
  // the hole's top [m] take insert's K_fb, D_fb for the PD part; the plan's θd and the
  // learning are unchanged. nullopt = stage 3 on the rotate gains throughout.
  std::optional<double> insert_gains_in_rotate_below;
};

struct BasicMovementConfig {
  double amplitude = 0;  // rad
  double duration = 0;   // s
  std::array<double, 2> centre{};  // θx, θy of the pose it swings about [rad]
};

struct InverseKinematicsConfig {
  double position_weight = 0;     // 1/m
  double orientation_weight = 0;  // 1/rad
  double smoothness_weight = 0;
  int max_iterations = 0;
  double max_position_residual = 0;     // m
  double max_orientation_residual = 0;  // rad
};

struct CmcConfig {
  double window = 0;  // s
  double kp = 0, kv = 0;
  double excitation_min = 0, excitation_max = 1;
  double reserve_optimal_torque = 0;  // N*m
  std::vector<std::string> basic_movements_locked;  // coordinates locked in theta_x, theta_y
};

struct SynergyConfig {
  int per_dof = 2;
  std::optional<double> sparseness;  // S_w; nullopt = unconstrained
  int restarts = 1;
  int max_iterations = 1;
  double tolerance = 0;
  int window = 1;
  std::optional<double> activation_floor;  // subtracted before the NNMF; nullopt = none
  std::string direction = "acceleration";  // acceleration | effect
};

struct Condition {
  std::string name;                 // "high-precision", "dysfunction-3", "baseline-muscle-ilc"
  std::string feedback;             // "high-precision" | "low-precision"
  std::vector<std::string> dysfunctional_muscles;
  std::string controller = "synergy-ilc";  // synergy-ilc | feedback-only | muscle-ilc
};

struct TrialControllerConfig {
  std::string excitation_law = "posture";  // literal | tonic | posture
  double press_settle = 0, press_rotate = 0, press_insert = 0;  // N, per ARIE stage
  double posture_stiffness = 0;            // 1/s²
  double posture_damping = 0;              // 1/s
  std::string insert_excitation = "tonic"; // tonic | u_L
  std::string orientation_pivot = "wrist"; // wrist | peg-tip (optional key; absent = wrist)
  double approach_timeout = 0;             // s
  double sensitivity_step = 0;             // intensity
  double sensitivity_horizon = 0;          // s
};

struct Experiment {
  std::string file;  // where it was read from
  std::string name, description;
  std::uint64_t seed = 0;
  double controller_rate = 0;  // Hz
  std::array<double, 3> initial_position{};     // m, hole frame
  std::array<double, 3> initial_orientation{};  // rad
  double clearance = 0;  // m
  double mu_static = 0, mu_dynamic = 0, mu_viscous = 0;
  double success_depth = 0;  // m
  double approach_speed = 0;               // m/s
  double approach_stop_above_contact = 0;  // m
  BasicMovementConfig theta_x, theta_y;
  // Where the basic movements are centred (m, hole frame); nullopt = initial_position.
  std::optional<std::array<double, 3>> basic_position;
  InverseKinematicsConfig ik;
  CmcConfig cmc;
  SynergyConfig synergies;
  double u_L = 0, u_U = 1;
  double quantisation_step = 0;  // rad
  std::map<std::string, GainSet> gains;  // "high-precision", "low-precision"
  double insert_duration = 0;            // s
  int ilc_trials = 0;
  std::optional<double> ilc_q_filter_hz;  // Q-filter cutoff (iterative_learning.h); nullopt = none
  // Ticks whose peg is deeper than this in the bore [m] are not learned from
  // (ilc.learn_above_depth_mm; assembly_options.h NextFeedforward); nullopt = every tick (Eq. 33).
  std::optional<double> ilc_learn_above_depth;
  std::map<int, std::vector<std::string>> dysfunction_sets;
  std::vector<Condition> conditions;
  TrialControllerConfig trial_controller;
  nlohmann::json json;  // the validated document

  // The JSON of a section ("/cmc"), for provenance and --print-config.
  nlohmann::json section(const std::string& pointer) const;
  const Condition& condition(const std::string& name) const;  // InputError if absent
};

// The experiment sections each stage reads. A stage records the digest of
// each (provenance), and the Makefile's staleness stamps come from the same
// table (msk-inspect --stage-config), so editing /synergies re-runs the
// synergies and what follows but not CMC.
const std::vector<std::string>& ExperimentSectionsOf(const std::string& stage);

// One InputFile per section of `stage` (role "experiment").
std::vector<struct InputFile> DescribeExperimentInputs(const std::string& stage, const std::string& path);

// The JSON object {section pointer: value} of a stage's sections.
nlohmann::json StageConfig(const Experiment& e, const std::string& stage);

// Reads, validates against the schema, converts to SI and checks
// cross-field rules. Any violation → InputError(file, pointer, expected).
Experiment LoadExperiment(const std::string& path);

// Same, from an already-parsed document (`file` labels messages).
Experiment ExperimentFromJson(const nlohmann::json& doc, const std::string& file);

}  // namespace msk
