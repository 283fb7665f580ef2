#include "pipeline/model/simbody_guard.h"

#include "stages/msk-sweep/sweep_stage.h"

#include <chrono>
#include <cstdio>

#include "pipeline/core/error.h"
#include "pipeline/core/units.h"
#include "pipeline/io/artefact_writer.h"
#include "runners/parallel_units.h"
#include "stages/msk-sweep/sweep_records.h"
#include "stages/msk-sweep/sweep_setup.h"

namespace msk::stage {
namespace {


nlohmann::json ShardJson(const runners::Shard& s) { return {{"index", s.index}, {"count", s.count}}; }

// The config a file of this shard records (Resume and "up to date" compare it).
Provenance ShardProvenance(const SweepSetup& s) {
  Provenance p = s.provenance;
  p.config["shard"] = ShardJson(s.shard);
  return p;
}

std::string Describe(const SweepPoint& p, const SweepPointResult& r) {
  char line[320];
  const double depth = r.trials.empty() ? std::nan("") : r.trials.back().insertion_depth * 1e3;
  std::snprintf(line, sizeof line, "point %d (%s, %s, tilt %.1f deg dir %.0f deg, lowest point %.1f %.1f mm, %zu dysfunctional): %s%s, depth %.1f mm",
                p.index, ToString(p.part), p.feedback.c_str(), p.start.tilt * kDegPerRad, p.start.direction * kDegPerRad,
                p.start.lowest_point.x() * 1e3, p.start.lowest_point.y() * 1e3, p.dysfunctional.size(),
                r.success() ? "inserted" : "not inserted", r.status == "completed" ? "" : (" [" + r.status + "]").c_str(), depth);
  return line;
}

}  // namespace

nlohmann::json SweepConfigJson(const SweepRequest& r) {
  const SweepSetup s = MakeSweepSetup(r, false);
  return ShardProvenance(s).config;
}

std::string RunSweepStage(const SweepRequest& r, ProgressMode mode) {
  const SweepSetup s = MakeSweepSetup(r, true);
  const Provenance prov = ShardProvenance(s);
  if (!r.force && io::IsUpToDate(r.out, "sweep", prov)) return r.out + " is up to date (use --force to recompute)";

  std::vector<std::string> units;
  for (const SweepPoint& p : s.points)
    if (s.shard.owns(static_cast<size_t>(p.index))) units.push_back(PointGroup(p.index));
  Progress progress("sweep points", static_cast<long>(units.size()), mode);
  io::ArtefactWriter w("sweep", r.out, prov);
  std::set<std::string> done;
  if (!r.force) {
    std::string note;
    done = w.Resume(&note);
    if (!note.empty()) progress.Note("msk-sweep: " + note);
  }
  w.PutAttribute("/", "experiment", s.context.experiment.name);
  w.PutJsonAttribute("/", "shard", ShardJson(s.shard));
  w.PutStrings("/muscle_names", [&] {
    std::vector<std::string> names;
    for (const MuscleSpec& m : s.context.model.muscles) names.push_back(m.name);
    return names;
  }());
  GridRecord::From(s.points, s.context.experiment.section("/sweep"), static_cast<int>(s.context.model.muscles.size()),
                   s.peg_radius, s.hole_radius)
      .Put(w);

  struct Computed {
    SweepPointResult result;
    double wall_time_s = 0;
  };
  runners::RunUnits<Computed>(
      units, done, r.threads,
      [&](const std::string& unit) {
        const SweepPoint& p = s.points.at(static_cast<size_t>(std::stoi(unit.substr(unit.rfind('/') + 1))));
        const auto t0 = std::chrono::steady_clock::now();
        Computed c{RunSweepPoint(p, s.context), 0};
        c.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        // The shipped start must be reachable: if it is not, the setup is broken, not the point.
        if (p.part == SweepPart::kReference && (c.result.status == "start-unreachable" || c.result.status == "approach-failed"))
          throw NumericalError("the shipped start (point " + std::to_string(p.index) + "): " + c.result.message);
        return c;
      },
      [&](const std::string& unit, Computed&& c) {
        PointRecord::From(c.result, c.wall_time_s).Put(w, unit);
        w.Checkpoint(unit);
        const SweepPoint& p = s.points.at(static_cast<size_t>(std::stoi(unit.substr(unit.rfind('/') + 1))));
        progress.Note("msk-sweep: " + Describe(p, c.result));
      },
      progress);
  w.Commit();
  progress.Finish();
  return "wrote " + r.out + ": " + std::to_string(units.size()) + " of " + std::to_string(s.points.size()) +
         " points (shard " + std::to_string(s.shard.index) + "/" + std::to_string(s.shard.count) + ")";
}

}  // namespace msk::stage
