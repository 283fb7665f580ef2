#include "stages/msk-report/report_inputs.h"

#include <algorithm>
#include <set>

#include "pipeline/core/error.h"
#include "pipeline/core/sha256.h"
#include "pipeline/io/artefact_reader.h"
#include "pipeline/io/hdf5_store.h"

namespace msk::stage::report {

const std::vector<std::string> kBaselineConditions = {"baseline-feedback-only", "baseline-muscle-ilc"};
const char* const kDofs[2] = {"theta_x", "theta_y"};

namespace {

const std::vector<std::string> kMovements = {"approach", "theta_x", "theta_y"};

// The controller each condition must have been run with (trials.schema.json /@controller).
std::string ControllerOf(const std::string& condition) {
  if (condition == "baseline-feedback-only") return "feedback-only";
  if (condition == "baseline-muscle-ilc") return "muscle-ilc";
  return "synergy-ilc";
}

std::string Join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out.empty() ? "(none)" : out;
}

ArtefactInfo Describe(const io::ArtefactReader& r, const std::string& role) {
  ArtefactInfo a;
  a.role = role;
  a.path = r.path();
  a.sha256 = Sha256OfFile(r.path());
  a.schema = r.schema().artefact + " v" + std::to_string(r.schema().version);
  a.created_by = r.created_by();
  a.status = r.status();
  a.seed = r.seed();
  a.config = r.config();
  a.inputs = r.inputs();
  return a;
}

// The artefact must have been made from the files the report is given: the same
// --model, the same version of every experiment section it read, and the same
// upstream artefacts (by digest; the path may differ).
void RequireSameOrigin(const io::ArtefactReader& r, const LoadRequest& request,
                       const std::map<std::string, std::string>& given_by_kind) {
  for (const InputFile& in : r.inputs()) {
    std::string now_path;
    if (in.role == "experiment") now_path = request.experiment;
    else if (in.role == "model") now_path = request.model;
    else if (given_by_kind.count(in.role)) now_path = given_by_kind.at(in.role);
    if (now_path.empty()) continue;
    InputFile now = in;
    now.path = now_path;
    std::string sha;
    try {
      sha = CurrentSha256(now);
    } catch (const InputError& e) {
      throw InputError(r.path(), "/@inputs", "was made from " + in.role + " " + in.path +
                                                 (in.section.empty() ? "" : " " + in.section) + ", but " + now_path +
                                                 ": " + e.detail());
    }
    if (sha == in.sha256) continue;
    const std::string what = in.section.empty() ? "another " + in.role + " (" + in.path + ")"
                                                : "another version of " + in.role + " section " + in.section +
                                                      " (" + in.path + ")";
    throw InputError(r.path(), "/@inputs",
                     "was made from " + what + " than the one given, " + now_path + "; rebuild it or pass the matching file");
  }
}

std::map<std::string, MovementTarget> ReadMovements(const io::ArtefactReader& r) {
  std::map<std::string, MovementTarget> out;
  for (const auto& m : kMovements) {
    const std::string g = "/movements/" + m;
    out[m] = {r.Vector(g + "/t"), r.Matrix(g + "/pose_target")};
  }
  return out;
}

double SumOfUnitWallTimes(const io::ArtefactReader& r, const std::string& parent, const std::string& attribute,
                          bool* recorded) {
  double sum = 0;
  for (const auto& name : r.Instances(parent)) {
    const nlohmann::json j = r.JsonAttribute(parent + "/" + name, attribute);
    if (j.is_object() && j.contains("wall_time_s") && j["wall_time_s"].is_number()) {
      sum += j["wall_time_s"].get<double>();
      *recorded = true;
    }
  }
  return sum;
}

CmcData ReadCmc(const io::ArtefactReader& r) {
  CmcData c;
  c.coordinate_names = r.Strings("/coordinate_names");
  c.muscle_names = r.Strings("/muscle_names");
  for (const auto& m : kMovements) {
    const std::string g = "/movements/" + m;
    CmcMovement x;
    x.t = r.Vector(g + "/t");
    x.q = r.Matrix(g + "/q");
    x.q_d = r.Matrix(g + "/q_d");
    x.tracking_error = r.Matrix(g + "/tracking_error");
    x.reserve = r.Matrix(g + "/reserve_torque");
    x.summary = r.JsonAttribute(g, "summary");
    c.movements[m] = std::move(x);
  }
  return c;
}

SynergyData ReadSynergies(const io::ArtefactReader& r) {
  SynergyData s;
  s.muscle_names = r.Strings("/muscle_names");
  s.W_C = r.Matrix("/W_C");
  s.cos_W_C = r.Scalar("/cos_W_C");
  for (int d = 0; d < 2; ++d) {
    const std::string g = std::string("/dof/") + kDofs[d];
    SynergyDof& x = s.dof[d];
    x.W = r.Matrix(g + "/W");
    x.H = r.Matrix(g + "/H");
    x.acceleration_sign = r.Vector(g + "/acceleration_sign");
    x.sparseness = r.Vector(g + "/sparseness");
    x.ranks = r.Ints(g + "/ranks");
    x.vaf_by_rank = r.Vector(g + "/vaf_by_rank");
    x.vaf = r.Scalar(g + "/vaf");
    if (x.H.cols() != x.acceleration_sign.size())
      throw InputError(r.path(), g + "/acceleration_sign",
                       "expected one entry per column of H (" + std::to_string(x.H.cols()) + "), found " +
                           std::to_string(x.acceleration_sign.size()));
    if (static_cast<Eigen::Index>(x.ranks.size()) != x.vaf_by_rank.size())
      throw InputError(r.path(), g + "/vaf_by_rank", "expected one entry per rank of " + g + "/ranks");
  }
  return s;
}

TrialSignals ReadTrial(const io::ArtefactReader& r, const std::string& name) {
  const std::string g = "/trials/" + name;
  TrialSignals s;
  s.index = std::stoi(name);
  s.t = r.Vector(g + "/t");
  s.stage = r.Ints(g + "/stage");
  s.theta = r.Matrix(g + "/theta");
  s.theta_d = r.Matrix(g + "/theta_d");
  s.theta_seen = r.Matrix(g + "/theta_seen");
  s.pose = r.Matrix(g + "/pose");
  s.contact_force = r.Matrix(g + "/contact_force");
  s.u = r.Matrix(g + "/u");
  s.metrics = r.JsonAttribute(g, "metrics");
  return s;
}

ConditionData ReadCondition(const io::ArtefactReader& r, const Experiment& e,
                            const std::vector<std::string>& expected) {
  ConditionData c;
  const std::string experiment = r.StringAttribute("/", "experiment");
  if (experiment != e.name)
    throw InputError(r.path(), "/@experiment", "is a trials file of experiment \"" + experiment + "\", the report is of \"" +
                                                   e.name + "\" (" + e.file + ")");
  c.name = r.StringAttribute("/", "condition");
  if (std::find(expected.begin(), expected.end(), c.name) == expected.end())
    throw InputError(r.path(), "/@condition", "condition \"" + c.name + "\" is not one of " + e.file +
                                                  "'s conditions or the baselines (" + Join(expected) + ")");
  c.feedback = r.StringAttribute("/", "feedback");
  c.controller = r.StringAttribute("/", "controller");
  c.excitation_law = r.StringAttribute("/", "excitation_law");
  c.dysfunctional_muscles = r.Strings("/dysfunctional_muscles");
  c.muscle_names = r.Strings("/muscle_names");
  if (c.controller != ControllerOf(c.name))
    throw InputError(r.path(), "/@controller", "condition " + c.name + " is run with controller \"" +
                                                   ControllerOf(c.name) + "\", found \"" + c.controller + "\"");
  for (const Condition& def : e.conditions) {
    if (def.name != c.name) continue;
    if (c.feedback != def.feedback)
      throw InputError(r.path(), "/@feedback", "condition " + c.name + " has " + def.feedback + " feedback in " +
                                                   e.file + ", found \"" + c.feedback + "\"");
    std::vector<std::string> want = def.dysfunctional_muscles, got = c.dysfunctional_muscles;
    std::sort(want.begin(), want.end());
    std::sort(got.begin(), got.end());
    if (want != got)
      throw InputError(r.path(), "/dysfunctional_muscles", "condition " + c.name + " holds " + Join(def.dysfunctional_muscles) +
                                                               " at u_L in " + e.file + ", found " + Join(c.dysfunctional_muscles));
  }
  if (c.feedback != "high-precision" && c.feedback != "low-precision")
    throw InputError(r.path(), "/@feedback", "expected high-precision or low-precision, found \"" + c.feedback + "\"");
  c.S = r.Matrix("/sensitivity/S");
  c.condition_number = r.Scalar("/sensitivity/condition_number");

  const std::vector<std::string> trials = r.Instances("/trials");  // sorted "0001", "0002", ...
  c.trials = static_cast<int>(trials.size());
  LearningCurve& lc = c.curve;
  lc.error = r.Vector("/learning_curve/mean_orientation_error");
  lc.error_settle = r.Vector("/learning_curve/mean_orientation_error_settle");
  lc.error_rotate = r.Vector("/learning_curve/mean_orientation_error_rotate");
  lc.insertion_depth = r.Vector("/learning_curve/insertion_depth");
  lc.max_penetration = r.Vector("/learning_curve/max_penetration");
  lc.success = r.Ints("/learning_curve/success");
  const std::pair<const char*, Eigen::Index> lengths[] = {
      {"mean_orientation_error", lc.error.size()}, {"mean_orientation_error_settle", lc.error_settle.size()},
      {"mean_orientation_error_rotate", lc.error_rotate.size()}, {"insertion_depth", lc.insertion_depth.size()},
      {"max_penetration", lc.max_penetration.size()}, {"success", static_cast<Eigen::Index>(lc.success.size())}};
  for (const auto& [name, n] : lengths)
    if (n != c.trials)
      throw InputError(r.path(), std::string("/learning_curve/") + name,
                       "expected one entry per trial (" + std::to_string(c.trials) + " under /trials), found " +
                           std::to_string(n));
  for (size_t k = 0; k < trials.size(); ++k) {
    const nlohmann::json m = r.JsonAttribute("/trials/" + trials[k], "metrics");
    if (m.is_object() && m.contains("wall_time_s") && m["wall_time_s"].is_number()) c.wall_time_s += m["wall_time_s"].get<double>();
  }
  c.last = ReadTrial(r, trials.back());
  if (static_cast<Eigen::Index>(c.last.stage.size()) != c.last.t.size())
    throw InputError(r.path(), "/trials/" + trials.back() + "/stage", "expected one entry per sample of t");
  return c;
}

}  // namespace

const ConditionData* ReportInputs::condition(const std::string& name) const {
  auto it = conditions.find(name);
  return it == conditions.end() ? nullptr : &it->second;
}

bool CmcMovement::IsLocked(const std::string& coordinate) const {
  const auto it = summary.find("locked_coordinates");
  if (it == summary.end() || !it->is_array()) return false;
  for (const auto& c : *it)
    if (c.is_string() && c.get<std::string>() == coordinate) return true;
  return false;
}

ReportInputs LoadReportInputs(const LoadRequest& request) {
  ReportInputs in;
  in.experiment = LoadExperiment(request.experiment);
  for (const auto& c : in.experiment.conditions) in.expected_conditions.push_back(c.name);
  for (const auto& b : kBaselineConditions)
    if (std::find(in.expected_conditions.begin(), in.expected_conditions.end(), b) == in.expected_conditions.end())
      in.expected_conditions.push_back(b);

  // Kinds first (root attributes only), so each file is read once and upstream
  // artefacts are known before the ones made from them are checked.
  std::vector<std::pair<std::string, std::string>> files;  // kind, path
  std::map<std::string, std::string> given_by_kind;         // upstream kinds only
  for (const auto& f : request.inputs) {
    const std::string kind = io::DetectArtefactKind(io::LoadHdf5RootAttributes(f), f);
    if (kind != "movements" && kind != "activations" && kind != "synergies" && kind != "trials" && kind != "sweep")
      throw InputError(f, "/@schema",
                       "msk-report reads movements, activations, synergies, trials and sweep artefacts, not msk." + kind);
    if (kind != "trials") {
      if (given_by_kind.count(kind))
        throw InputError(f, "--in", "two msk." + kind + " inputs given (" + given_by_kind[kind] + " and " + f + ")");
      given_by_kind[kind] = f;
    }
    files.emplace_back(kind, f);
  }

  double trials_wall = 0;
  bool trials_timed = false, movements_timed = false, cmc_timed = false;
  std::optional<double> movements_wall, cmc_wall, synergies_wall;
  std::map<std::string, std::string> condition_files;
  for (const auto& [kind, f] : files) {
    const io::ArtefactReader r(f, kind);
    RequireSameOrigin(r, request, given_by_kind);
    if (kind == "movements") {
      in.movements = ReadMovements(r);
      const double s = SumOfUnitWallTimes(r, "/movements", "ik_summary", &movements_timed);
      if (movements_timed) movements_wall = s;
      in.artefacts.push_back(Describe(r, kind));
    } else if (kind == "activations") {
      in.cmc = ReadCmc(r);
      const double s = SumOfUnitWallTimes(r, "/movements", "summary", &cmc_timed);
      if (cmc_timed) cmc_wall = s;
      in.artefacts.push_back(Describe(r, kind));
    } else if (kind == "synergies") {
      in.synergies = ReadSynergies(r);
      bool synergies_timed = false;
      const double s = SumOfUnitWallTimes(r, "/dof", "summary", &synergies_timed);
      if (synergies_timed) synergies_wall = s;
      in.artefacts.push_back(Describe(r, kind));
    } else if (kind == "sweep") {
      in.sweep = ReadSweep(r);
      in.artefacts.push_back(Describe(r, kind));
    } else {
      ConditionData c = ReadCondition(r, in.experiment, in.expected_conditions);
      if (condition_files.count(c.name))
        throw InputError(f, "/@condition", "condition " + c.name + " given twice (" + condition_files[c.name] + " and " + f + ")");
      condition_files[c.name] = f;
      trials_wall += c.wall_time_s;
      trials_timed = true;
      in.artefacts.push_back(Describe(r, "trials " + c.name));
      in.conditions[c.name] = std::move(c);
    }
  }
  // Muscle order must agree wherever muscles are indexed.
  if (in.synergies && in.cmc && in.synergies->muscle_names != in.cmc->muscle_names)
    throw InputError(given_by_kind["synergies"], "/muscle_names", "differs from " + given_by_kind["activations"] + "'s");
  for (const auto& [name, c] : in.conditions)
    if (in.synergies && c.muscle_names != in.synergies->muscle_names)
      throw InputError(condition_files[name], "/muscle_names", "differs from " + given_by_kind["synergies"] + "'s");

  // Pipeline order on the page: upstream artefacts, then the conditions as the experiment lists them.
  auto rank = [&](const ArtefactInfo& a) {
    const std::vector<std::string> upstream = {"movements", "activations", "synergies"};
    const auto u = std::find(upstream.begin(), upstream.end(), a.role);
    if (u != upstream.end()) return static_cast<long>(u - upstream.begin());
    if (a.role == "sweep") return 3 + static_cast<long>(in.expected_conditions.size());  // made from the trials
    const auto c = std::find(in.expected_conditions.begin(), in.expected_conditions.end(), a.role.substr(a.role.find(' ') + 1));
    return 3 + static_cast<long>(c - in.expected_conditions.begin());
  };
  std::stable_sort(in.artefacts.begin(), in.artefacts.end(),
                   [&](const ArtefactInfo& a, const ArtefactInfo& b) { return rank(a) < rank(b); });

  in.stage_wall_time_s["msk-movements"] = movements_wall;
  in.stage_wall_time_s["msk-cmc"] = cmc_wall;
  in.stage_wall_time_s["msk-synergies"] = synergies_wall;
  in.stage_wall_time_s["msk-trials"] = trials_timed ? std::optional<double>(trials_wall) : std::nullopt;
  return in;
}

}  // namespace msk::stage::report
