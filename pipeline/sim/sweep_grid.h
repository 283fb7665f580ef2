// The points of an msk-sweep run (docs/sweep.md §1–2), from the experiment's /sweep section.
//
// A start state is named by where the peg's lowest rim point projects onto the hole's top
// plane, p = (x_low, y_low) in the hole frame, and by the tilt: its magnitude θ (angle between
// the peg axis and the hole axis) and direction φ (of the lowest rim point from the peg axis,
// in the hole's xy plane, from +x towards +y). With peg radius r the lowest rim point lies
// r·cos θ from the axis along d = (cos φ, sin φ), so the peg's bottom-face centre is
//   c = p − r·cos θ·d,  z = h + r·sin θ,
// h the lowest point's height (the shipped start's, so every approach is as long), and the
// body-fixed XYZ angles (θz = 0) have the peg axis R·e_z = (sin θy, −sin θx cos θy, cos θx cos θy)
// = (sin θ cos φ, sin θ sin φ, cos θ):  θy = asin(sin θ cos φ),  θx = atan2(−sin θ sin φ, cos θ).
// The paper's condition (docs/method.md §6) is |p| < R, R the hole radius.
//
// How a start is put on the arm (docs/sweep.md §2): the arm's 5 DoF cannot move the peg
// ±40 mm sideways at a fixed tilt (IK finds no posture within the joint ranges), so the
// offset is made by moving the hole, the tilt by the arm. The arm starts with the peg's
// bottom-face centre where the shipped start has it (c₀, in the hole frame of the model),
// tilted by (θ, φ) — its posture solved by IK and its approach by CMC, as for the shipped
// start — and the hole is translated in its own plane by o = p₀ − p, p₀ that pose's lowest
// point, so that relative to the moved hole the lowest point projects at p. Physically the
// same as the peg starting at p over a fixed hole with the arm in that posture.
//
// Parts, in point order (index = position in ExpandSweep's list):
//   reference  the shipped start (/initial_state, exactly) per start-grid feedback kind;
//   start-grid p on the square lattice k·step (k integer) with |p| ≤ R + band, for every tilt,
//              direction and feedback kind (order: feedback, tilt, direction, lattice row y,
//              column x);
//   robustness the shipped start, for each k of dysfunctional_counts, sets_per_count distinct
//              sets of k muscles drawn by a seeded Fisher–Yates shuffle (MixSeed(seed, k·10⁶ + attempt), repeats redrawn).
// Units: SI (m, rad).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/core/experiment.h"

namespace msk {

enum class SweepPart { kReference = 0, kStartGrid = 1, kRobustness = 2 };
const char* ToString(SweepPart part);

struct SweepController {
  bool learned = true;  // learned: one trial with the condition's learned h_ff; else ILC from h_ff = 0
  int ilc_trials = 1;   // trials of an ILC point (1 for learned)
  int trials() const { return learned ? 1 : ilc_trials; }
};

struct SweepConfig {
  std::vector<std::string> grid_feedback;
  double lattice_step = 0, band = 0;           // [m]
  std::vector<double> tilts, directions;       // [rad]
  SweepController grid_controller;
  std::string robustness_feedback;
  std::vector<int> dysfunctional_counts;
  int sets_per_count = 0;
  SweepController robustness_controller;
};

// /sweep of the experiment; InputError naming the file and field when absent or when a
// robustness count asks for more distinct sets than there are (C(n_muscles, k)).
SweepConfig SweepConfigFrom(const Experiment& experiment, int num_muscles);

struct StartGeometry {
  double tilt = 0, direction = 0;        // θ, φ [rad]
  Eigen::Vector2d lowest_point{0, 0};    // p [m]
  double lowest_height = 0;              // h [m]
};

// Pose [x, y, z, θx, θy, θz] of the peg's bottom-face centre for a start geometry (θz = 0).
Eigen::Matrix<double, 6, 1> StartPose(const StartGeometry& g, double peg_radius);
// The inverse, from any pose (θz ignored; φ = 0 for an upright peg).
StartGeometry DescribeStart(const Eigen::Matrix<double, 6, 1>& pose, double peg_radius);

struct SweepPoint {
  int index = 0;
  SweepPart part = SweepPart::kReference;
  std::string feedback;
  SweepController controller;
  StartGeometry start;
  Eigen::Matrix<double, 6, 1> start_pose;  // relative to the (moved) hole
  Eigen::Matrix<double, 6, 1> arm_pose;    // the arm's start, in the model's hole frame (IK target)
  Eigen::Vector2d hole_offset{0, 0};       // o [m], along the hole frame's x and y
  std::vector<int> dysfunctional;  // muscle indices, ascending
  int set_index = -1;              // robustness: j of its k (0-based); −1 elsewhere
};

std::vector<SweepPoint> ExpandSweep(const Experiment& experiment, const SweepConfig& config, double peg_radius,
                                    double hole_radius, int num_muscles);

// k distinct muscle indices of n, ascending, from a seed (Fisher–Yates on std::mt19937_64 bits).
std::vector<int> RandomMuscleSet(int n, int k, std::uint64_t seed);

}  // namespace msk
