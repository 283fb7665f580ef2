// Metrics of one assembly trial (docs/design.md §4 of the project's docs/trials.md §4):
//   orientation error: mean over the ticks of stages 2–3 of (|θx − θd,x| + |θy − θd,y|)/2,
//     against the TRUE orientation (with low-precision feedback the controller sees a rounded
//     θ, the metric does not); the same over stage 2 and over stage 3 alone;
//   insertion depth: −z of the peg's bottom-face centre at the end of the trial (positive
//     below the hole's top surface);
//   success: the trial ran to its end (no integrator failure), the peg's bottom-face centre is
//     inside the bore (radial offset < hole radius − peg radius + 1 mm: a peg that broke
//     through a face in a failed run is not "inserted") and the insertion depth ≥ the
//     experiment's success depth (20 mm);
//   max penetration and contact-force peak over the whole trial.
// Units: SI (rad, m, N).
#pragma once

#include <array>
#include <string>

#include "pipeline/sim/assembly_trial.h"

namespace msk {

struct AssemblyTrialMetrics {
  double mean_orientation_error = 0;         // [rad]
  double mean_orientation_error_settle = 0;  // [rad]
  double mean_orientation_error_rotate = 0;  // [rad]
  double insertion_depth = 0;                // [m]
  bool success = false;
  double max_penetration = 0;                // [m]
  double contact_force_peak = 0;             // [N]
  std::array<double, 4> stage_start{};       // [s]
  bool touched = false;
  bool all_finite = true;                    // no NaN/Inf in the record
  std::string status;                        // completed | integrator-failed | ...
};

// clearance = hole radius − peg radius [m].
AssemblyTrialMetrics ComputeTrialMetrics(const AssemblyTrialResult& trial, double success_depth, double clearance);

}  // namespace msk
