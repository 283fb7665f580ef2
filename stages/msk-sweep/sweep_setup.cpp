#include "pipeline/model/simbody_guard.h"

#include "stages/msk-sweep/sweep_setup.h"

#include <set>

#include "pipeline/control/experiment_options.h"
#include "pipeline/core/error.h"
#include "pipeline/core/experiment.h"
#include "pipeline/io/artefact_reader.h"
#include "pipeline/io/hdf5_store.h"
#include "pipeline/model/arm.h"
#include "pipeline/model/task_contact.h"
#include "pipeline/sim/assembly_options.h"

namespace msk::stage {
namespace {

// The feedback kinds whose learned h_ff some point needs.
std::set<std::string> LearnedFeedback(const std::vector<SweepPoint>& points) {
  std::set<std::string> kinds;
  for (const SweepPoint& p : points)
    if (p.controller.learned) kinds.insert(p.feedback);
  return kinds;
}

// The learned controller of a condition: h_ff of its final trial over the learning window
// (stages 2–3) [N × 2].
Eigen::MatrixXd LearnedFeedforward(const io::ArtefactReader& trials, int N) {
  const std::vector<std::string> names = trials.Instances("/trials");
  if (names.empty()) throw InputError(trials.path(), "/trials", "holds no trial");
  const std::string g = "/trials/" + names.back();
  const std::vector<std::int64_t> stage = trials.Ints(g + "/stage");
  const Eigen::MatrixXd h = trials.Matrix(g + "/h_ff");
  if (h.cols() != 2)
    throw InputError(trials.path(), g + "/h_ff",
                     "has " + std::to_string(h.cols()) + " channels: the sweep runs the synergy controller (2)");
  Eigen::MatrixXd window(N, 2);
  int j = 0;
  for (size_t row = 0; row < stage.size(); ++row) {
    if (stage[row] != 2 && stage[row] != 3) continue;
    if (j == N) break;
    window.row(j++) = h.row(static_cast<Eigen::Index>(row));
  }
  if (j != N)
    throw InputError(trials.path(), g + "/stage",
                     "has " + std::to_string(j) + " ticks in stages 2-3, the experiment's stages " + std::to_string(N) +
                         ": made with other stage durations");
  return window;
}

}  // namespace

SweepSetup MakeSweepSetup(const SweepRequest& r, bool read_inputs) {
  SweepSetup s;
  SweepContext& c = s.context;
  c.experiment = LoadExperiment(r.experiment);
  if (r.seed) c.experiment.seed = *r.seed;
  c.model = WithExperimentTask(LoadModelSpec(r.model), c.experiment);  // task_contact.h
  const Arm arm(c.model);
  s.peg_radius = arm.geometry().peg_radius;
  s.hole_radius = arm.geometry().hole_radius;
  s.sweep = SweepConfigFrom(c.experiment, arm.num_muscles());
  c.plan = MovementPlanOptionsFrom(c.experiment, s.peg_radius);
  c.ik = IkOptionsFrom(c.experiment);
  c.cmc = CmcOptionsFrom(c.experiment);
  s.points = ExpandSweep(c.experiment, s.sweep, s.peg_radius, s.hole_radius, arm.num_muscles());
  s.shard = runners::ParseShard(r.shard);
  if (s.shard.count > static_cast<int>(s.points.size()))
    throw InputError("", "--shard", "asks for " + std::to_string(s.shard.count) + " shards of a sweep of " +
                                        std::to_string(s.points.size()) + " points: some would be empty");

  Provenance& prov = s.provenance;
  prov.tool = "msk-sweep";
  prov.seed = c.experiment.seed;
  nlohmann::json controllers = nlohmann::json::object();
  for (const char* fb : {"high-precision", "low-precision"}) {
    Condition cond;
    cond.name = cond.feedback = fb;
    controllers[fb] = AssemblyOptionsJson(AssemblyOptionsFrom(c.experiment, cond));
  }
  prov.config = {{"experiment", StageConfig(c.experiment, "msk-sweep")},
                 {"controller", controllers},
                 {"points", s.points.size()},
                 {"approach", {{"ik_seed", "the model's insertion posture"}, {"cmc_plant", "rk_merson 1e-6, contact on"}}}};
  if (!read_inputs) return s;

  // --in: synergies.h5 once, and trials/<feedback>.h5 for each feedback kind a learned point uses.
  std::string synergies_path;
  std::map<std::string, std::string> trials_paths;
  for (const std::string& f : r.inputs) {
    const std::string kind = io::DetectArtefactKind(io::LoadHdf5(f), f);
    if (kind == "synergies") {
      if (!synergies_path.empty()) throw InputError(f, "--in", "two msk.synergies inputs given (" + synergies_path + ")");
      synergies_path = f;
    } else if (kind == "trials") {
      const io::ArtefactReader t(f, "trials");
      const std::string condition = t.StringAttribute("/", "condition");
      if (trials_paths.count(condition)) throw InputError(f, "--in", "a second trials file of condition " + condition);
      trials_paths[condition] = f;
    } else {
      throw InputError(f, "/@schema", "msk-sweep reads synergies.h5 and trials/<feedback>.h5, not msk." + kind);
    }
  }
  if (synergies_path.empty()) throw InputError("", "--in", "a synergies.h5 (from msk-synergies) is required");
  const io::ArtefactReader synergies(synergies_path, "synergies");
  io::RequireSameExperimentSections(synergies, r.experiment);
  if (synergies.Strings("/muscle_names") != arm.muscle_names())
    throw InputError(synergies_path, "/muscle_names", "the synergies' muscles differ from the model's");
  c.W_C = synergies.Matrix("/W_C");
  prov.inputs = {DescribeInput("model", r.model), DescribeInput("synergies", synergies_path)};
  const std::set<std::string> needed = LearnedFeedback(s.points);
  for (const auto& [condition, path] : trials_paths)
    if (!needed.count(condition))
      throw InputError(path, "/@condition",
                       "is condition " + condition + ", which no learned point of /sweep uses (expected trials of: " +
                           [&] {
                             std::string k;
                             for (const auto& n : needed) k += (k.empty() ? "" : ", ") + n;
                             return k.empty() ? std::string("none") : k;
                           }() + ")");
  for (const std::string& fb : needed) {
    if (!trials_paths.count(fb))
      throw InputError("", "--in", "trials/" + fb + ".h5 (from msk-trials --condition " + fb +
                                       ") is required: /sweep runs its learned controller");
    const io::ArtefactReader t(trials_paths.at(fb), "trials");
    t.RequireInput("model", r.model);
    t.RequireInput("synergies", synergies_path);
    io::RequireSameExperimentSections(t, r.experiment);
    if (t.StringAttribute("/", "controller") != "synergy-ilc")
      throw InputError(t.path(), "/@controller", "expected the synergy ILC's trials, got " + t.StringAttribute("/", "controller"));
    Condition cond;
    cond.name = cond.feedback = fb;
    c.learned_h_ff[fb] = LearnedFeedforward(t, LearningTicks(AssemblyOptionsFrom(c.experiment, cond)));
    prov.inputs.push_back(DescribeInput("trials-" + fb, t.path()));
  }
  for (auto& f : DescribeExperimentInputs("msk-sweep", r.experiment)) prov.inputs.push_back(f);
  return s;
}

}  // namespace msk::stage
