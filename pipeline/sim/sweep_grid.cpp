#include "pipeline/sim/sweep_grid.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "pipeline/core/error.h"
#include "pipeline/core/units.h"
#include "pipeline/synergy/random.h"

namespace msk {
namespace {

constexpr double kMm = 1e-3;

SweepController ControllerFrom(const nlohmann::json& j) {
  SweepController c;
  c.learned = j.at("kind") == "learned";
  c.ilc_trials = c.learned ? 1 : j.at("ilc_trials").get<int>();
  return c;
}

std::vector<double> Radians(const nlohmann::json& degrees) {
  std::vector<double> out;
  for (const auto& d : degrees) out.push_back(d.get<double>() * kRadPerDeg);
  return out;
}

double Binomial(int n, int k) {
  double c = 1;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

}  // namespace

const char* ToString(SweepPart part) {
  switch (part) {
    case SweepPart::kReference: return "reference";
    case SweepPart::kStartGrid: return "start-grid";
    case SweepPart::kRobustness: return "robustness";
  }
  return "?";
}

SweepConfig SweepConfigFrom(const Experiment& e, int num_muscles) {
  if (!e.json.contains("sweep"))
    throw InputError(e.file, "/sweep", "this experiment has no sweep section (docs/sweep.md, paper.json's for an example)");
  const nlohmann::json& s = e.json.at("sweep");
  const nlohmann::json& g = s.at("start_grid");
  const nlohmann::json& r = s.at("robustness");
  SweepConfig c;
  c.grid_feedback = g.at("feedback").get<std::vector<std::string>>();
  c.lattice_step = g.at("lattice_step_mm").get<double>() * kMm;
  c.band = g.at("band_mm").get<double>() * kMm;
  c.tilts = Radians(g.at("tilt_deg"));
  c.directions = Radians(g.at("tilt_direction_deg"));
  c.grid_controller = ControllerFrom(g.at("controller"));
  c.robustness_feedback = r.at("feedback");
  c.dysfunctional_counts = r.at("dysfunctional_counts").get<std::vector<int>>();
  c.sets_per_count = r.at("sets_per_count");
  c.robustness_controller = ControllerFrom(r.at("controller"));
  for (size_t i = 0; i < c.dysfunctional_counts.size(); ++i) {
    const int k = c.dysfunctional_counts[i];
    if (k >= num_muscles)
      throw InputError(e.file, "/sweep/robustness/dysfunctional_counts/" + std::to_string(i),
                       "expected fewer than the model's " + std::to_string(num_muscles) + " muscles, got " + std::to_string(k));
    if (c.sets_per_count > Binomial(num_muscles, k))
      throw InputError(e.file, "/sweep/robustness/sets_per_count",
                       "asks for " + std::to_string(c.sets_per_count) + " distinct sets of " + std::to_string(k) +
                           " muscles, but there are only " + FormatNumber(Binomial(num_muscles, k)));
  }
  return c;
}

Eigen::Matrix<double, 6, 1> StartPose(const StartGeometry& g, double r) {
  const double st = std::sin(g.tilt), ct = std::cos(g.tilt);
  const Eigen::Vector2d d(std::cos(g.direction), std::sin(g.direction));
  const Eigen::Vector2d c = g.lowest_point - r * ct * d;
  Eigen::Matrix<double, 6, 1> pose;
  pose << c.x(), c.y(), g.lowest_height + r * st, std::atan2(-st * d.y(), ct), std::asin(st * d.x()), 0.0;
  return pose;
}

StartGeometry DescribeStart(const Eigen::Matrix<double, 6, 1>& pose, double r) {
  const double tx = pose[3], ty = pose[4];
  const Eigen::Vector3d axis(std::sin(ty), -std::sin(tx) * std::cos(ty), std::cos(tx) * std::cos(ty));
  StartGeometry g;
  const double horizontal = axis.head<2>().norm();
  g.tilt = std::atan2(horizontal, axis.z());
  g.direction = horizontal > 0 ? std::atan2(axis.y(), axis.x()) : 0.0;
  const Eigen::Vector2d d(std::cos(g.direction), std::sin(g.direction));
  g.lowest_point = pose.head<2>() + r * std::cos(g.tilt) * d;
  g.lowest_height = pose[2] - r * std::sin(g.tilt);
  return g;
}

std::vector<int> RandomMuscleSet(int n, int k, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<int> order(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
  // The first k places of a Fisher–Yates shuffle; Bits() % m is a fixed function of the
  // (standard-specified) engine output, so the sets do not depend on the standard library.
  for (int i = 0; i < k; ++i) {
    const int j = i + static_cast<int>(rng.Bits() % static_cast<std::uint64_t>(n - i));
    std::swap(order[static_cast<size_t>(i)], order[static_cast<size_t>(j)]);
  }
  std::vector<int> set(order.begin(), order.begin() + k);
  std::sort(set.begin(), set.end());
  return set;
}

std::vector<SweepPoint> ExpandSweep(const Experiment& e, const SweepConfig& c, double r, double R, int num_muscles) {
  std::vector<SweepPoint> points;
  Eigen::Matrix<double, 6, 1> shipped;
  shipped << e.initial_position[0], e.initial_position[1], e.initial_position[2], e.initial_orientation[0],
      e.initial_orientation[1], e.initial_orientation[2];
  const StartGeometry shipped_start = DescribeStart(shipped, r);
  auto add = [&](SweepPoint p) {
    p.index = static_cast<int>(points.size());
    points.push_back(std::move(p));
  };
  for (const std::string& fb : c.grid_feedback) {
    SweepPoint p;
    p.part = SweepPart::kReference;
    p.feedback = fb;
    p.controller = c.grid_controller;
    p.start = shipped_start;
    p.start_pose = p.arm_pose = shipped;
    add(p);
  }
  const double reach = R + c.band;
  const int n = static_cast<int>(std::floor(reach / c.lattice_step + 1e-9));
  for (const std::string& fb : c.grid_feedback)
    for (double tilt : c.tilts)
      for (double direction : c.directions)
        for (int iy = -n; iy <= n; ++iy)
          for (int ix = -n; ix <= n; ++ix) {
            const Eigen::Vector2d low(ix * c.lattice_step, iy * c.lattice_step);
            if (low.norm() > reach + 1e-12) continue;
            SweepPoint p;
            p.part = SweepPart::kStartGrid;
            p.feedback = fb;
            p.controller = c.grid_controller;
            p.start = {tilt, direction, low, shipped_start.lowest_height};
            // The arm: the shipped bottom-face centre, tilted; the hole moved to put p under it.
            const Eigen::Vector2d d(std::cos(direction), std::sin(direction));
            const Eigen::Vector2d arm_low = shipped.head<2>() + r * std::cos(tilt) * d;
            p.arm_pose = StartPose({tilt, direction, arm_low, shipped_start.lowest_height}, r);
            p.hole_offset = arm_low - low;
            p.start_pose = p.arm_pose;
            p.start_pose.head<2>() -= p.hole_offset;
            add(p);
          }
  for (int k : c.dysfunctional_counts) {
    std::set<std::vector<int>> drawn;
    for (int j = 0, attempt = 0; j < c.sets_per_count; ++attempt) {
      std::vector<int> set = RandomMuscleSet(num_muscles, k, MixSeed(e.seed, static_cast<std::uint64_t>(k) * 1000000 + attempt));
      if (!drawn.insert(set).second) continue;  // distinct sets only (SweepConfigFrom checks there are enough)
      SweepPoint p;
      p.part = SweepPart::kRobustness;
      p.feedback = c.robustness_feedback;
      p.controller = c.robustness_controller;
      p.start = shipped_start;
      p.start_pose = p.arm_pose = shipped;
      p.dysfunctional = std::move(set);
      p.set_index = j++;
      add(p);
    }
  }
  return points;
}

}  // namespace msk
