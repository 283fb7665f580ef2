// msk-report's inputs: the artefacts given to --in, sorted by kind, read through
// pipeline/io (every reader check applies: kind, version, status, dims, NaN, stale
// inputs), checked against the experiment and against each other, and reduced to
// the few arrays the page draws. Units stay SI here; figures and tables convert.
//
// Refused with an InputError naming the file and the field (exit 2):
//   - an unreadable, truncated or non-msk file, a wrong kind/version (the reader);
//   - a kind the report does not read, or two files of one kind / one condition;
//   - a trials file of another experiment (/@experiment), of a condition the
//     experiment does not define (/@condition), whose feedback, controller or
//     dysfunctional muscles are not the condition's, or whose learning curve
//     does not have one entry per trial;
//   - an artefact made from another --model, another version of an experiment
//     section it read, or another upstream artefact than the one given.
// Not given at all is not an error: the artefact or condition is "missing".
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/core/experiment.h"
#include "pipeline/core/provenance.h"

namespace msk::io {
class ArtefactReader;
}

namespace msk::stage::report {

// The two baseline controllers the page compares with the synergy ILC; they are
// expected whether or not the experiment lists them.
extern const std::vector<std::string> kBaselineConditions;
extern const char* const kDofs[2];  // "theta_x", "theta_y"

// Provenance of one input artefact (its root attributes) and its own digest.
struct ArtefactInfo {
  std::string role;  // "movements", "activations", "synergies", "trials high-precision"
  std::string path;
  std::string sha256;
  std::string schema;  // "msk.trials v1"
  std::string created_by, status;
  std::uint64_t seed = 0;
  nlohmann::json config;
  std::vector<InputFile> inputs;
};

struct MovementTarget {
  Eigen::VectorXd t;            // [n] s
  Eigen::MatrixXd pose_target;  // [n × 6] m, m, m, rad, rad, rad
};

struct CmcMovement {
  Eigen::VectorXd t;                                   // [n] s
  Eigen::MatrixXd q, q_d, tracking_error, reserve;     // [n × 5] rad, rad, rad, N m
  nlohmann::json summary;                              // the movement's `summary` attribute
  // Whether CMC held `coordinate` with a lock in this movement (summary locked_coordinates):
  // its reserve column is then the lock's torque, not a muscle deficit.
  bool IsLocked(const std::string& coordinate) const;
};

struct CmcData {
  std::vector<std::string> coordinate_names, muscle_names;
  std::map<std::string, CmcMovement> movements;  // approach, theta_x, theta_y
};

struct SynergyDof {
  Eigen::MatrixXd W;                  // [16 × l], column 1 = positive direction
  Eigen::MatrixXd H;                  // [l × n]
  Eigen::VectorXd acceleration_sign;  // [n]
  Eigen::VectorXd sparseness;         // [l]
  std::vector<std::int64_t> ranks;    // VAF-vs-rank sweep
  Eigen::VectorXd vaf_by_rank;
  double vaf = 0;
};

struct SynergyData {
  std::vector<std::string> muscle_names;
  Eigen::MatrixXd W_C;  // [16 × 2]
  double cos_W_C = 0;
  SynergyDof dof[2];    // theta_x, theta_y
};

// The signals of one trial the page draws.
struct TrialSignals {
  int index = 0;                       // 1-based trial number
  Eigen::VectorXd t;                   // [n] s
  std::vector<std::int64_t> stage;     // [n] 1..4
  Eigen::MatrixXd theta, theta_d, theta_seen;  // [n × 2] rad
  Eigen::MatrixXd pose;                // [n × 6]
  Eigen::MatrixXd contact_force;       // [n × 3] N
  Eigen::MatrixXd u;                   // [16 × n]
  nlohmann::json metrics;
};

struct LearningCurve {  // one entry per trial, SI
  Eigen::VectorXd error, error_settle, error_rotate;  // rad
  Eigen::VectorXd insertion_depth, max_penetration;   // m
  std::vector<std::int64_t> success;
};

struct ConditionData {
  std::string name, feedback, controller, excitation_law;
  std::vector<std::string> dysfunctional_muscles, muscle_names;
  Eigen::Matrix2d S = Eigen::Matrix2d::Zero();  // rad per unit intensity
  double condition_number = 0;
  int trials = 0;
  LearningCurve curve;
  TrialSignals last;
  double wall_time_s = 0;  // sum over trials
};

// msk-sweep's result (sweep.h5), per point in grid order, SI; the last trial of each point.
struct SweepData {
  std::vector<std::int64_t> part;           // 0 reference, 1 start grid, 2 robustness
  std::vector<std::string> feedback, controller, status;
  std::vector<std::int64_t> trials, inside_mouth, success;
  Eigen::VectorXd tilt, direction;          // rad
  Eigen::MatrixXd lowest_point, start_pose; // [n × 2], [n × 6]
  Eigen::VectorXd dysfunctional_count;      // [n]
  Eigen::VectorXd depth, error, penetration;  // [n] m, rad, m (NaN: no trial ran)
  double peg_radius = 0, hole_radius = 0;
  int size() const { return static_cast<int>(part.size()); }
  // A trial ran from the point (the start was reached and its approach worked).
  bool reached(int i) const { return status[static_cast<size_t>(i)] != "start-unreachable" && status[static_cast<size_t>(i)] != "approach-failed"; }
};
SweepData ReadSweep(const io::ArtefactReader& sweep);  // report_sweep_inputs.cpp

struct ReportInputs {
  Experiment experiment;
  std::optional<std::map<std::string, MovementTarget>> movements;
  std::optional<CmcData> cmc;
  std::optional<SynergyData> synergies;
  std::map<std::string, ConditionData> conditions;  // by condition name
  std::optional<SweepData> sweep;
  std::vector<std::string> expected_conditions;     // the experiment's, then the baselines
  std::vector<ArtefactInfo> artefacts;              // upstream first, then conditions in experiment order
  std::map<std::string, std::optional<double>> stage_wall_time_s;  // "msk-cmc" -> s (nullopt: not recorded)

  const ConditionData* condition(const std::string& name) const;
};

struct LoadRequest {
  std::string experiment;            // required
  std::string model;                 // optional: artefacts must have been made from it
  std::vector<std::string> inputs;   // any order
};

ReportInputs LoadReportInputs(const LoadRequest& request);

}  // namespace msk::stage::report
