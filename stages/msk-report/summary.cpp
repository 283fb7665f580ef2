#include "stages/msk-report/summary.h"

#include <algorithm>
#include <cmath>

#include "pipeline/core/error.h"
#include "pipeline/core/json_config.h"
#include "stages/msk-report/figures.h"
#include "stages/msk-report/sweep_claims.h"

namespace msk::stage::report {
namespace {

// docs/method.md §6: the paper's results.
constexpr double kPaperErrorPreciseDeg = 0.21;
constexpr double kPaperErrorCoarseDeg = 0.41;
constexpr int kPaperDysfunctional = 8;

nlohmann::json Finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

bool Succeeded(const ConditionData& c) { return !c.curve.success.empty() && c.curve.success.back() != 0; }
double LastErrorDeg(const ConditionData& c) { return c.curve.error(c.trials - 1) * kDegPerRad; }

nlohmann::json ConditionJson(const ConditionData& c) {
  std::vector<double> per_trial;
  for (Eigen::Index k = 0; k < c.curve.error.size(); ++k) per_trial.push_back(c.curve.error(k) * kDegPerRad);
  return {{"feedback", c.feedback},
          {"dysfunctional_muscles", c.dysfunctional_muscles},
          {"trials", c.trials},
          {"success", Succeeded(c)},
          {"insertion_depth_mm", c.curve.insertion_depth(c.trials - 1) * kMmPerM},
          {"max_penetration_mm", c.curve.max_penetration(c.trials - 1) * kMmPerM},
          {"mean_orientation_error_deg", LastErrorDeg(c)},
          {"error_per_trial_deg", per_trial}};
}

PaperRow ErrorRow(const ReportInputs& in, const std::string& condition, const std::string& claim, double paper_deg) {
  PaperRow r{claim, Fixed(paper_deg, 2) + "°", "missing", "missing",
             "pass if our last trial's error ≤ the paper's (" + condition + ")"};
  if (const ConditionData* c = in.condition(condition)) {
    r.ours = Fixed(LastErrorDeg(*c), 3) + "° (trial " + std::to_string(c->trials) + ")";
    r.verdict = LastErrorDeg(*c) <= paper_deg ? "pass" : "miss";
  }
  return r;
}

PaperRow SuccessRow(const ReportInputs& in, const std::string& condition, const std::string& claim) {
  PaperRow r{claim, "succeeds", "missing", "missing", "pass if the last trial reaches the success depth (" + condition + ")"};
  if (const ConditionData* c = in.condition(condition)) {
    r.ours = std::string(Succeeded(*c) ? "succeeds" : "fails") + ", depth " +
             Fixed(c->curve.insertion_depth(c->trials - 1) * kMmPerM, 1) + " mm";
    r.verdict = Succeeded(*c) ? "pass" : "miss";
  }
  return r;
}

}  // namespace

CmcStats StatsOf(const CmcMovement& m, const std::vector<std::string>& coordinates) {
  CmcStats s;
  s.coordinates = coordinates;
  for (Eigen::Index j = 0; j < m.tracking_error.cols(); ++j) {
    const double rms = std::sqrt(m.tracking_error.col(j).squaredNorm() / static_cast<double>(std::max<Eigen::Index>(1, m.tracking_error.rows())));
    s.tracking_rms_deg.push_back(rms * kDegPerRad);
    s.reserve_peak_Nm.push_back(m.reserve.rows() ? m.reserve.col(j).cwiseAbs().maxCoeff() : 0.0);
  }
  return s;
}

nlohmann::json BuildSummary(const ReportInputs& in, double report_wall_time_s) {
  nlohmann::json s = {{"schema", "msk.summary"}, {"schema_version", 1}, {"experiment", in.experiment.name}};
  s["conditions"] = nlohmann::json::object();
  for (const auto& [name, c] : in.conditions) s["conditions"][name] = ConditionJson(c);
  if (in.synergies) {
    const SynergyData& y = *in.synergies;
    nlohmann::json vaf, sparseness;
    for (int d = 0; d < 2; ++d) {
      vaf[kDofs[d]] = y.dof[d].vaf;
      sparseness[kDofs[d]] = std::vector<double>(y.dof[d].sparseness.data(), y.dof[d].sparseness.data() + y.dof[d].sparseness.size());
    }
    s["synergies"] = {{"vaf", vaf}, {"sparseness", sparseness}};
  } else {
    s["synergies"] = nullptr;
  }
  if (in.cmc) {
    nlohmann::json rms = nlohmann::json::object(), reserve = nlohmann::json::object();
    for (const auto& [movement, m] : in.cmc->movements) {
      const CmcStats st = StatsOf(m, in.cmc->coordinate_names);
      for (size_t j = 0; j < st.coordinates.size(); ++j) {
        rms[movement][st.coordinates[j]] = st.tracking_rms_deg[j];
        reserve[movement][st.coordinates[j]] = st.reserve_peak_Nm[j];
      }
    }
    s["cmc"] = {{"tracking_rms_deg", rms}, {"reserve_peak_Nm", reserve}};
  } else {
    s["cmc"] = nullptr;
  }
  nlohmann::json timing = nlohmann::json::object();
  for (const auto& [stage, t] : in.stage_wall_time_s) timing[stage] = t ? Finite(*t) : nlohmann::json(nullptr);
  timing["msk-report"] = report_wall_time_s;
  s["timing_s"] = timing;
  if (in.sweep) s["sweep"] = SweepSummaryJson(in);
  const auto problems = JsonViolations(s, "summary");
  if (!problems.empty()) {
    std::string all;
    for (const auto& p : problems) all += "\n  " + p;
    throw InternalError("msk-report: summary.json does not satisfy schemas/summary.schema.json:" + all);
  }
  return s;
}

std::vector<PaperRow> PaperComparison(const ReportInputs& in) {
  std::vector<PaperRow> rows;
  rows.push_back(ErrorRow(in, "high-precision", "mean orientation error, precise feedback", kPaperErrorPreciseDeg));
  rows.push_back(ErrorRow(in, "low-precision", "mean orientation error, 0.5° feedback", kPaperErrorCoarseDeg));
  rows.push_back(SuccessRow(in, "high-precision", "assembly, precise feedback"));
  rows.push_back(SuccessRow(in, "low-precision", "assembly, 0.5° feedback"));
  rows.push_back(SuccessRow(in, DysfunctionCondition(kPaperDysfunctional),
                            "assembly with " + std::to_string(kPaperDysfunctional) + " of 16 muscles dysfunctional"));
  PaperRow learn{"errors fall over the ILC trials", "yes, slower with 0.5° feedback", "missing", "missing",
                 "pass if the last trial's error is below the first's for both feedback kinds"};
  const ConditionData* hp = in.condition("high-precision");
  const ConditionData* lp = in.condition("low-precision");
  if (hp && lp) {
    auto span = [](const ConditionData& c) {
      return Fixed(c.curve.error(0) * kDegPerRad, 2) + "° → " + Fixed(LastErrorDeg(c), 2) + "°";
    };
    learn.ours = "precise " + span(*hp) + ", 0.5° " + span(*lp);
    const bool falls = hp->curve.error(hp->trials - 1) < hp->curve.error(0) && lp->curve.error(lp->trials - 1) < lp->curve.error(0);
    learn.verdict = falls ? "pass" : "miss";
  }
  rows.push_back(learn);
  return rows;
}

std::string KeyTableText(const ReportInputs& in, const std::vector<PaperRow>& rows) {
  // Widths in code points: the degree sign and the arrow are several bytes each.
  auto points = [](const std::string& s) {
    size_t n = 0;
    for (unsigned char ch : s) n += (ch & 0xC0) != 0x80;
    return n;
  };
  auto cell = [&](const std::string& s, size_t width) { return s + std::string(width - std::min(width, points(s)), ' '); };
  size_t pw[3] = {5, 5, 4};
  for (const auto& r : rows) {
    pw[0] = std::max(pw[0], points(r.claim));
    pw[1] = std::max(pw[1], points(r.paper));
    pw[2] = std::max(pw[2], points(r.ours));
  }
  std::string out = "msk vs the paper (" + in.experiment.name + "):\n";
  out += "  " + cell("claim", pw[0]) + "  " + cell("paper", pw[1]) + "  " + cell("msk", pw[2]) + "  verdict\n";
  for (const auto& r : rows)
    out += "  " + cell(r.claim, pw[0]) + "  " + cell(r.paper, pw[1]) + "  " + cell(r.ours, pw[2]) + "  " +
           (r.verdict == "pass" ? "PASS" : r.verdict == "miss" ? "MISS" : "missing") + "\n";
  std::vector<std::string> missing;
  for (const auto& c : in.expected_conditions)
    if (!in.condition(c)) missing.push_back(c);
  out += missing.empty() ? "  all " + std::to_string(in.expected_conditions.size()) + " conditions present\n"
                         : "  missing conditions (" + std::to_string(missing.size()) + " of " +
                               std::to_string(in.expected_conditions.size()) + "): " + Words(missing) + "\n";
  return out;
}

}  // namespace msk::stage::report
