// The effective set-up of an msk-sweep run, from the request's files: the experiment and its
// /sweep section, the points, the shared context of the points (model, planner, IK and CMC
// options, W^C, learned feed-forwards) and the provenance every output of this sweep records.
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/provenance.h"
#include "pipeline/sim/sweep_grid.h"
#include "pipeline/sim/sweep_point.h"
#include "runners/parallel_units.h"
#include "stages/msk-sweep/sweep_stage.h"

namespace msk::stage {

struct SweepSetup {
  SweepContext context;
  SweepConfig sweep;
  std::vector<SweepPoint> points;
  runners::Shard shard;
  Provenance provenance;  // config without the shard: identical for every shard of a sweep
  double peg_radius = 0, hole_radius = 0;
};

// Reads and checks everything (InputError naming file and field); `read_inputs` = false
// skips the artefacts (for --print-config).
SweepSetup MakeSweepSetup(const SweepRequest& request, bool read_inputs);

}  // namespace msk::stage
