// sweep.h5 → SweepData: the grid and each point's last trial (schemas/sweep.schema.json).
#include "pipeline/io/artefact_reader.h"
#include "stages/msk-report/report_inputs.h"

#include <cmath>
#include <cstdio>

#include "pipeline/core/error.h"

namespace msk::stage::report {

SweepData ReadSweep(const io::ArtefactReader& r) {
  SweepData s;
  s.part = r.Ints("/grid/part");
  s.feedback = r.Strings("/grid/feedback");
  s.controller = r.Strings("/grid/controller");
  s.trials = r.Ints("/grid/trials");
  s.inside_mouth = r.Ints("/grid/inside_mouth");
  s.tilt = r.Vector("/grid/tilt");
  s.direction = r.Vector("/grid/tilt_direction");
  s.lowest_point = r.Matrix("/grid/lowest_point");
  s.start_pose = r.Matrix("/grid/start_pose");
  s.dysfunctional_count = r.Matrix("/grid/dysfunctional").rowwise().sum();
  s.peg_radius = r.Scalar("/grid/peg_radius");
  s.hole_radius = r.Scalar("/grid/hole_radius");
  const int n = s.size();
  s.depth = s.error = s.penetration = Eigen::VectorXd::Constant(n, std::nan(""));
  for (int i = 0; i < n; ++i) {
    char name[24];
    std::snprintf(name, sizeof name, "/points/%06d", i);
    const std::string g = name;
    if (!r.Has(g + "/status"))
      throw InputError(r.path(), g, "is missing: a shard's file? msk-report reads a whole sweep (msk-sweep merge)");
    s.status.push_back(r.Strings(g + "/status").at(0));
    const std::vector<std::int64_t> success = r.Ints(g + "/success");
    s.success.push_back(success.back());
    s.depth[i] = r.Vector(g + "/insertion_depth").tail(1)[0];
    s.error[i] = r.Vector(g + "/orientation_error").tail(1)[0];
    s.penetration[i] = r.Vector(g + "/max_penetration").tail(1)[0];
  }
  return s;
}

}  // namespace msk::stage::report
