// What msk-sweep stores, in one place for the run and the merge (so that a merged file is
// written by the same code as an unsharded one): the /grid datasets of every point, and
// each point's group /points/NNNNNN (schemas/sweep.schema.json).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/io/artefact_reader.h"
#include "pipeline/io/artefact_writer.h"
#include "pipeline/sim/sweep_grid.h"
#include "pipeline/sim/sweep_point.h"

namespace msk::stage {

// "/points/000042".
std::string PointGroup(int index);

// The definition of every point (/grid).
struct GridRecord {
  std::vector<std::int64_t> part, trials, inside_mouth, set_index;
  std::vector<std::string> feedback, controller;
  Eigen::VectorXd tilt, direction;
  Eigen::MatrixXd lowest_point, start_pose, hole_offset, dysfunctional;
  double peg_radius = 0, hole_radius = 0;
  nlohmann::json definition;  // the experiment's /sweep

  static GridRecord From(const std::vector<SweepPoint>& points, const nlohmann::json& definition, int num_muscles,
                         double peg_radius, double hole_radius);
  static GridRecord Read(const io::ArtefactReader& file);
  void Put(io::ArtefactWriter& w) const;
  int size() const { return static_cast<int>(part.size()); }
};

// One point's stored result.
struct PointRecord {
  std::string status;
  std::vector<std::int64_t> success;
  Eigen::VectorXd depth, error, penetration;  // [n_run]
  std::int64_t touched = 0;
  Eigen::VectorXd start_q, touch_pose, final_pose;
  nlohmann::json metrics;  // wall times, message: not compared between runs

  static PointRecord From(const SweepPointResult& result, double wall_time_s);
  static PointRecord Read(const io::ArtefactReader& file, const std::string& group);
  void Put(io::ArtefactWriter& w, const std::string& group) const;
};

}  // namespace msk::stage
