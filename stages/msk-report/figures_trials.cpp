// Figures of the ILC trials (trials/<condition>.h5): one assembly trial per
// feedback kind, learning curves, robustness to dysfunctional muscles, baselines.
#include <cstdio>

#include "stages/msk-report/figures.h"

namespace msk::stage::report {
namespace {

Eigen::VectorXd Ints(const std::vector<std::int64_t>& v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (size_t k = 0; k < v.size(); ++k) out(static_cast<Eigen::Index>(k)) = static_cast<double>(v[k]);
  return out;
}

Eigen::VectorXd TrialNumbers(int n) { return Eigen::VectorXd::LinSpaced(n, 1, n); }

// Contiguous runs of the ARIE stage: "1 2 3 4", their start and end times.
void SetStages(GnuplotJob& job, const TrialSignals& trial) {
  std::vector<std::string> ids, starts, ends;
  const Eigen::Index n = trial.t.size();
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto s = trial.stage[static_cast<size_t>(k)];
    if (k == 0 || s != trial.stage[static_cast<size_t>(k - 1)]) {
      if (!ids.empty()) ends.push_back(Fixed(trial.t(k), 4));
      ids.push_back(std::to_string(s));
      starts.push_back(Fixed(trial.t(k), 4));
    }
  }
  if (!ids.empty()) ends.push_back(Fixed(trial.t(n - 1), 4));
  job.Set("stage_ids", Words(ids));
  job.Set("stage_starts", Words(starts));
  job.Set("stage_ends", Words(ends));
}

std::string Outcome(const ConditionData& c) {
  const nlohmann::json& m = c.last.metrics;
  const bool ok = !c.curve.success.empty() && c.curve.success.back() != 0;
  std::string s = ok ? "succeeded" : "failed";
  s += " (depth " + Fixed(c.curve.insertion_depth(c.trials - 1) * kMmPerM, 1) + " mm";
  if (m.contains("contact_force_peak_N") && m["contact_force_peak_N"].is_number())
    s += ", contact force peak " + Fixed(m["contact_force_peak_N"].get<double>(), 1) + " N";
  return s + ")";
}

std::string LearningData(FigureSet& set, const std::string& name, const ConditionData& c) {
  const LearningCurve& lc = c.curve;
  return set.Data(name, {{"trial", TrialNumbers(c.trials)},
                         {"error_deg", lc.error * kDegPerRad},
                         {"settle_deg", lc.error_settle * kDegPerRad},
                         {"rotate_deg", lc.error_rotate * kDegPerRad},
                         {"success", Ints(lc.success)},
                         {"depth_mm", lc.insertion_depth * kMmPerM}});
}

}  // namespace

std::vector<Figure> AssemblyFigures(const ReportInputs& in, FigureSet& set) {
  std::vector<Figure> out;
  for (const std::string feedback : {"high-precision", "low-precision"}) {
    const std::string id = "trial_" + feedback;
    const std::string title = "One assembly trial, " + feedback + " feedback";
    const ConditionData* c = in.condition(feedback);
    if (!c) {
      out.push_back(MissingFigure(id, title, "trials/" + feedback + ".h5 was not given (make trials)"));
      continue;
    }
    const TrialSignals& tr = c->last;
    Figure f{id, title,
             "Trial " + std::to_string(tr.index) + " (the last of " + std::to_string(c->trials) +
                 "): the orientation is held in stage 2 and brought to θ<sub>d</sub> = 0 in stage 3 while the hole's walls "
                 "remove the position error; it " + Outcome(*c) + ".",
             "", 0};
    GnuplotJob& job = set.Draw(f, "trial.gp", 1000, 1040);
    job.Set("data", set.Data(id + ".dat", {{"t", tr.t},
                                           {"theta_x", tr.theta.col(0) * kDegPerRad},
                                           {"theta_y", tr.theta.col(1) * kDegPerRad},
                                           {"theta_d_x", tr.theta_d.col(0) * kDegPerRad},
                                           {"theta_d_y", tr.theta_d.col(1) * kDegPerRad},
                                           {"seen_x", tr.theta_seen.col(0) * kDegPerRad},
                                           {"seen_y", tr.theta_seen.col(1) * kDegPerRad},
                                           {"x", tr.pose.col(0) * kMmPerM},
                                           {"y", tr.pose.col(1) * kMmPerM},
                                           {"z", tr.pose.col(2) * kMmPerM},
                                           {"F_x", tr.contact_force.col(0)},
                                           {"F_y", tr.contact_force.col(1)},
                                           {"F_z", tr.contact_force.col(2)},
                                           {"F_norm", tr.contact_force.rowwise().norm()}}));
    SetMuscleImage(set, job, "image", id + "_u.dat", tr, c->muscle_names, c->dysfunctional_muscles);
    SetStages(job, tr);
    job.Set("show_seen", feedback == "low-precision" ? 1.0 : 0.0);
    job.Set("success_depth_mm", in.experiment.success_depth * kMmPerM);
    out.push_back(f);
  }
  return out;
}

std::vector<Figure> LearningFigures(const ReportInputs& in, FigureSet& set) {
  std::vector<Figure> out;
  const ConditionData* hp = in.condition("high-precision");
  const ConditionData* lp = in.condition("low-precision");
  Figure f{"learning", "ILC learning curves: high vs low precision feedback",
           "How fast the learned feed-forward removes the orientation error, trial by trial, for precise and 0.5° "
           "feedback (dashed: the paper's 0.21° and 0.41°; open marks: failed insertion).",
           "", 0};
  if (!hp && !lp) {
    f.missing = "neither trials/high-precision.h5 nor trials/low-precision.h5 was given (make trials)";
    out.push_back(f);
    return out;
  }
  const std::string missing = MissingConditions(in, {"high-precision", "low-precision"});
  if (!missing.empty()) f.caption += " Missing: " + missing + ".";
  GnuplotJob& job = set.Draw(f, "learning.gp", 1000, 420);
  job.Set("data_hp", hp ? LearningData(set, "learning_hp.dat", *hp) : "");
  job.Set("data_lp", lp ? LearningData(set, "learning_lp.dat", *lp) : "");
  out.push_back(f);
  return out;
}

std::vector<Figure> RobustnessFigures(const ReportInputs& in, FigureSet& set) {
  std::vector<Figure> out;
  std::vector<std::string> names;
  for (int k = 0; k <= 8; ++k) names.push_back(DysfunctionCondition(k));
  const std::string missing = MissingConditions(in, names);
  std::vector<std::string> files, labels;
  Eigen::VectorXd ks(9), depth(9), error(9), success(9), present(9);
  for (int k = 0; k <= 8; ++k) {
    const ConditionData* c = in.condition(names[static_cast<size_t>(k)]);
    ks(k) = k;
    present(k) = c ? 1 : 0;
    depth(k) = c ? c->curve.insertion_depth(c->trials - 1) * kMmPerM : 0;
    error(k) = c ? c->curve.error(c->trials - 1) * kDegPerRad : 0;
    success(k) = c && c->curve.success.back() ? 1 : 0;
    if (!c) continue;
    files.push_back(set.Data("robust_" + std::to_string(k) + ".dat",
                             {{"t", c->last.t}, {"theta_x", c->last.theta.col(0) * kDegPerRad},
                              {"theta_y", c->last.theta.col(1) * kDegPerRad}}));
    labels.push_back(std::to_string(k));
  }
  const std::string none = "no trials file of high-precision or dysfunction-1 … 8 was given (make trials)";
  {
    Figure f{"robustness_traces", "Robustness: orientation with 0 … 8 dysfunctional muscles",
             "Whether the orientation still reaches zero when k muscles are held at u<sub>L</sub> from stage 2 on (last trial of "
             "each condition; k = 0 is high-precision).",
             "", 0};
    if (files.empty()) {
      f.missing = none;
    } else {
      if (!missing.empty()) f.caption += " Missing: " + missing + ".";
      GnuplotJob& job = set.Draw(f, "robustness_traces.gp", 1000, 560);
      job.Set("files", Words(files));
      job.Set("labels", Words(labels));
    }
    out.push_back(f);
  }
  {
    Figure f{"robustness_success", "Robustness: success and error against the number of dysfunctional muscles",
             "Up to how many dysfunctional muscles the peg still goes in: final depth (bar green = success, red = failure, "
             "dashed = the " + Fixed(in.experiment.success_depth * kMmPerM, 0) + " mm success depth) and the last trial's "
             "orientation error.",
             "", 0};
    if (files.empty()) {
      f.missing = none;
    } else {
      if (!missing.empty()) f.caption += " Missing (marked ×): " + missing + ".";
      GnuplotJob& job = set.Draw(f, "robustness_success.gp", 1000, 520);
      job.Set("data", set.Data("robust_success.dat", {{"k", ks}, {"depth_mm", depth}, {"error_deg", error},
                                                      {"success", success}, {"present", present}}));
      job.Set("success_depth_mm", in.experiment.success_depth * kMmPerM);
      job.Set("any_failed", (present.array() > 0 && success.array() == 0).any() ? 1.0 : 0.0);
    }
    out.push_back(f);
  }
  {
    Figure f{"robustness_excitations", "Excitations with none and with 8 dysfunctional muscles",
             "How the remaining muscles compensate: the controller's excitations u (last trial) with all muscles and with 8 "
             "held at u<sub>L</sub> (marked “off”).",
             "", 0};
    const ConditionData* c0 = in.condition("high-precision");
    const ConditionData* c8 = in.condition("dysfunction-8");
    if (!c0 || !c8) {
      f.missing = "needs trials/high-precision.h5 and trials/dysfunction-8.h5; missing: " +
                  MissingConditions(in, {"high-precision", "dysfunction-8"});
    } else {
      GnuplotJob& job = set.Draw(f, "robustness_excitations.gp", 1000, 760);
      SetMuscleImage(set, job, "image0", "robust_u0.dat", c0->last, c0->muscle_names, c0->dysfunctional_muscles);
      SetMuscleImage(set, job, "image8", "robust_u8.dat", c8->last, c8->muscle_names, c8->dysfunctional_muscles);
    }
    out.push_back(f);
  }
  return out;
}

std::vector<Figure> BaselineFigures(const ReportInputs& in, FigureSet& set) {
  std::vector<Figure> out;
  const std::vector<std::pair<std::string, std::string>> runs = {{"high-precision", "synergy ILC (high-precision)"},
                                                                 {"baseline-feedback-only", "feedback only"},
                                                                 {"baseline-muscle-ilc", "muscle-space ILC"}};
  Figure f{"baselines", "Baselines against the synergy ILC",
           "Whether learning in synergy space pays: orientation error per trial of the synergy ILC, feedback alone (no "
           "learning: its one trial is what every trial would be, drawn dashed across) and ILC on the 16 excitations "
           "directly (open marks: failed insertion).",
           "", 0};
  std::vector<std::string> files, labels, missing, flat, flat_lt;
  int most_trials = 1;
  for (const auto& [name, label] : runs)
    if (const ConditionData* c = in.condition(name)) most_trials = std::max(most_trials, c->trials);
  for (const auto& [name, label] : runs) {
    const ConditionData* c = in.condition(name);
    if (!c) {
      missing.push_back(name);
      continue;
    }
    files.push_back(LearningData(set, "baseline_" + name + ".dat", *c));
    // A single trial (feedback only: every trial is the same) gets a dashed level across.
    const double level = c->curve.error.size() ? c->curve.error[0] * kDegPerRad : 0;
    if (c->trials == 1) {
      flat.push_back(set.Data("baseline_" + name + "_level.dat", {{"trial", (Eigen::VectorXd(2) << 1, most_trials).finished()},
                                                                  {"error_deg", Eigen::VectorXd::Constant(2, level)}}));
      flat_lt.push_back(std::to_string(files.size()));  // the line type of its curve
    }
    labels.push_back("\"" + label + "\"");  // one word of gnuplot's word(), blanks and all
  }
  if (files.empty()) {
    f.missing = "no trials file of high-precision, baseline-feedback-only or baseline-muscle-ilc was given";
  } else {
    if (!missing.empty()) f.caption += " Missing: " + Words(missing) + ".";
    GnuplotJob& job = set.Draw(f, "baselines.gp", 1000, 420);
    job.Set("files", Words(files));
    job.Set("labels", Words(labels));
    job.Set("levels", Words(flat));
    job.Set("level_lts", Words(flat_lt));
  }
  out.push_back(f);
  return out;
}

}  // namespace msk::stage::report
