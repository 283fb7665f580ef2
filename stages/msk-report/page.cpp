#include "stages/msk-report/page.h"

#include <algorithm>
#include <map>

#include "stages/msk-report/gnuplot.h"
#include "stages/msk-report/html.h"

namespace msk::stage::report {
namespace {

std::string Deg(double rad, int decimals = 3) { return Fixed(rad * kDegPerRad, decimals); }
std::string Mm(double m, int decimals = 1) { return Fixed(m * kMmPerM, decimals); }
std::string Code(const std::string& text) { return "<code>" + Escape(text) + "</code>"; }
std::string Path(const std::string& text) { return "<code class=\"path\">" + Escape(text) + "</code>"; }

// Text of an HTML fragment (for alt attributes).
std::string PlainText(const std::string& html) {
  std::string out;
  bool in_tag = false;
  for (char c : html) {
    if (c == '<') in_tag = true;
    else if (c == '>') in_tag = false;
    else if (!in_tag) out += c;
  }
  return out;
}

std::string FigureHtml(const Figure& f) {
  std::string out = "<figure id=\"fig-" + f.id + "\">\n<h3>" + f.title + "</h3>\n";
  if (f.drawn()) {
    out += "<img src=\"" + f.file() + "\" alt=\"" + Escape(PlainText(f.title)) + "\" style=\"max-width:" +
           std::to_string(f.width) + "px\">\n<figcaption>" + f.caption + "</figcaption>\n";
  } else {
    out += "<div class=\"missing-box\">" + Badge("missing") + " " + Escape(f.missing) + "</div>\n";
  }
  return out + "</figure>\n";
}

std::string Figures(const std::vector<Figure>& figures) {
  std::string out;
  for (const auto& f : figures) out += FigureHtml(f);
  return out;
}

std::string Section(const std::string& id, const std::string& title, const std::string& lead, const std::string& body) {
  return "<section id=\"" + id + "\">\n<h2>" + Escape(title) + "</h2>\n" + (lead.empty() ? "" : "<p class=\"lead\">" + lead + "</p>\n") +
         body + "</section>\n";
}

std::string MissingList(const ReportInputs& in) {
  std::vector<std::string> missing;
  for (const auto& c : in.expected_conditions)
    if (!in.condition(c)) missing.push_back(c);
  std::string artefacts;
  if (!in.movements) artefacts += "<li>" + Badge("missing") + " movements.h5 (make movements)</li>";
  if (!in.cmc) artefacts += "<li>" + Badge("missing") + " activations.h5 (make cmc)</li>";
  if (!in.synergies) artefacts += "<li>" + Badge("missing") + " synergies.h5 (make synergies)</li>";
  std::string out = "<div class=\"status\">\n<p><strong>" + std::to_string(in.conditions.size()) + " of " +
                    std::to_string(in.expected_conditions.size()) + " conditions present.</strong>";
  if (!missing.empty()) {
    out += " Missing conditions (no trials file given): ";
    for (size_t i = 0; i < missing.size(); ++i) out += (i ? ", " : "") + Code(missing[i]);
    out += ".";
  }
  out += "</p>\n";
  if (!artefacts.empty()) out += "<ul class=\"plain\">" + artefacts + "</ul>\n";
  return out + "</div>\n";
}

std::string PaperTable(const std::vector<PaperRow>& rows) {
  HtmlTable t({"claim", "paper", "msk", "verdict", "rule"}, "key");
  for (const auto& r : rows)
    t.Row({Escape(r.claim), Escape(r.paper), Escape(r.ours), Badge(r.verdict), "<span class=\"rule\">" + Escape(r.rule) + "</span>"});
  return t.str();
}

std::string ConditionsTable(const ReportInputs& in) {
  HtmlTable t({"condition", "controller", "feedback", "dysfunctional muscles", "trials", "last trial", "depth (mm)",
               "max penetration (mm)", "orientation error, first → last trial (°)"},
              "conditions");
  for (const auto& name : in.expected_conditions) {
    const ConditionData* c = in.condition(name);
    if (!c) {
      t.SpanningRow(Code(name), Badge("missing") + " trials/" + Escape(name) + ".h5 was not given", "missing-row");
      continue;
    }
    const bool ok = !c->curve.success.empty() && c->curve.success.back() != 0;
    const std::string muscles = c->dysfunctional_muscles.empty() ? "none" : std::to_string(c->dysfunctional_muscles.size()) + ": " +
                                                                               Escape(Words(c->dysfunctional_muscles));
    t.Row({Code(name), Escape(c->controller), Escape(c->feedback), muscles, std::to_string(c->trials),
           Badge(ok ? "success" : "failure"), Mm(c->curve.insertion_depth(c->trials - 1)),
           Mm(c->curve.max_penetration(c->trials - 1), 3),
           Deg(c->curve.error(0)) + " → " + Deg(c->curve.error(c->trials - 1))});
  }
  return t.str();
}

std::string SynergyTables(const ReportInputs& in) {
  if (!in.synergies) return "";
  const SynergyData& s = *in.synergies;
  HtmlTable vaf({"DoF", "VAF (%)", "achieved sparseness of each synergy (+, −)"}, "narrow");
  for (int d = 0; d < 2; ++d) {
    std::string sp;
    for (Eigen::Index k = 0; k < s.dof[d].sparseness.size(); ++k) sp += (k ? ", " : "") + Fixed(s.dof[d].sparseness(k), 3);
    vaf.Row({Code(kDofs[d]), Fixed(100 * s.dof[d].vaf, 2), sp});
  }
  std::string out = "<h3>VAF and sparseness per DoF</h3>\n" + vaf.str();
  out += "<p>cos(W<sup>C</sup><sub>θx</sub>, W<sup>C</sup><sub>θy</sub>) = <strong>" + Fixed(s.cos_W_C, 3) +
         "</strong> (1 = the two control channels excite the same muscle pattern).</p>\n";
  return out;
}

std::string SensitivityTable(const ReportInputs& in) {
  std::string out = "<h3>The controller's 2×2 sensitivity at the start of stage 2</h3>\n"
                    "<p class=\"note\">S<sub>ij</sub> = ∂θ<sub>i</sub>/∂h<sub>j</sub> (degrees per unit synergy intensity, "
                    "measured by msk-trials); a large condition number means one orientation direction is hard to reach "
                    "through the synergies.</p>\n";
  HtmlTable t({"condition", "∂θx/∂hx", "∂θx/∂hy", "∂θy/∂hx", "∂θy/∂hy", "condition number"}, "narrow");
  int rows = 0;
  for (const auto& name : in.expected_conditions) {
    const ConditionData* c = in.condition(name);
    if (!c) continue;
    t.Row({Code(name), Deg(c->S(0, 0), 4), Deg(c->S(0, 1), 4), Deg(c->S(1, 0), 4), Deg(c->S(1, 1), 4),
           Fixed(c->condition_number, 2)});
    ++rows;
  }
  if (rows == 0) return out + "<div class=\"missing-box\">" + Badge("missing") + " no trials file was given</div>\n";
  return out + t.str();
}

std::string CmcTable(const ReportInputs& in) {
  if (!in.cmc) return "";
  std::vector<std::string> header = {"coordinate"};
  std::vector<CmcStats> stats;
  for (const auto& [movement, m] : in.cmc->movements) {
    header.push_back("tracking RMS, " + Escape(movement) + " (°)");
    stats.push_back(StatsOf(m, in.cmc->coordinate_names));
  }
  for (const auto& [movement, m] : in.cmc->movements) header.push_back("reserve peak, " + Escape(movement) + " (N·m)");
  HtmlTable t(header, "narrow");
  for (size_t j = 0; j < in.cmc->coordinate_names.size(); ++j) {
    std::vector<std::string> row = {Code(in.cmc->coordinate_names[j])};
    for (const auto& s : stats) row.push_back(Fixed(s.tracking_rms_deg[j], 4));
    for (const auto& s : stats) row.push_back(Fixed(s.reserve_peak_Nm[j], 5));
    t.Row(row);
  }
  return "<h3>Tracking and reserves per coordinate</h3>\n" + t.str();
}

std::string BaselineTable(const ReportInputs& in) {
  HtmlTable t({"controller", "condition", "trials", "last trial", "depth (mm)", "orientation error, last trial (°)"}, "narrow");
  const std::vector<std::pair<std::string, std::string>> runs = {{"high-precision", "synergy ILC"},
                                                                 {"baseline-feedback-only", "feedback only"},
                                                                 {"baseline-muscle-ilc", "muscle-space ILC"}};
  for (const auto& [name, label] : runs) {
    const ConditionData* c = in.condition(name);
    if (!c) {
      t.SpanningRow(Escape(label), Code(name) + " " + Badge("missing") + " trials/" + Escape(name) + ".h5 was not given",
                    "missing-row");
      continue;
    }
    const bool ok = c->curve.success.back() != 0;
    t.Row({Escape(label), Code(name), std::to_string(c->trials), Badge(ok ? "success" : "failure"),
           Mm(c->curve.insertion_depth(c->trials - 1)), Deg(c->curve.error(c->trials - 1))});
  }
  return t.str();
}

std::string ProvenanceHtml(const ReportInputs& in, const ReportProvenance& p) {
  std::string out = "<p>Made by " + Code(p.created_by) + " from experiment " + Path(in.experiment.file) + ".</p>\n";
  HtmlTable a({"artefact", "file", "sha256", "made by", "status", "seed"}, "provenance");
  for (const auto& x : in.artefacts)
    a.Row({Escape(x.role), Path(x.path), "<code class=\"hash\">" + x.sha256 + "</code>", Escape(x.created_by),
           Escape(x.status), std::to_string(x.seed)});
  out += "<h3>Input artefacts</h3>\n" + a.str();
  HtmlTable f({"role", "file", "section", "sha256"}, "provenance");
  for (const auto& i : p.inputs)
    f.Row({Escape(i.role), Path(i.path), i.section.empty() ? "" : Code(i.section), "<code class=\"hash\">" + i.sha256 + "</code>"});
  out += "<details><summary>Every file this report was made from (" + std::to_string(p.inputs.size()) +
         ", with sha256)</summary>\n" + f.str() + "</details>\n";
  out += "<h3>Configurations</h3>\n<details><summary>msk-report</summary><pre>" + Escape(p.config.dump(2)) + "</pre></details>\n";
  for (const auto& x : in.artefacts) {
    out += "<details><summary>" + Escape(x.role) + " — " + Escape(x.schema) + ", config and inputs</summary><pre>" +
           Escape(x.config.dump(2)) + "</pre>\n<pre>" + Escape(InputsToJson(x.inputs).dump(2)) + "</pre></details>\n";
  }
  return out;
}

std::string TimingTable(const ReportInputs& in, double report_wall_time_s) {
  HtmlTable t({"stage", "wall time (s)", "what is summed"}, "narrow");
  const std::map<std::string, std::string> what = {
      {"msk-movements", "IK of each movement (movements.h5 ik_summary)"},
      {"msk-cmc", "CMC of each movement (activations.h5 summary)"},
      {"msk-synergies", "synergies.h5 records no wall time"},
      {"msk-trials", "every ILC trial of every condition given (metrics)"}};
  for (const auto& [stage, time] : in.stage_wall_time_s)
    t.Row({Code(stage), time ? Fixed(*time, 2) : Badge("not recorded"), Escape(what.count(stage) ? what.at(stage) : "")});
  t.Row({Code("msk-report"), Fixed(report_wall_time_s, 2), "this page: reading, figures, HTML"});
  return t.str();
}

std::string Nav() {
  const std::pair<const char*, const char*> items[] = {
      {"key", "Key results"},      {"conditions", "Conditions"}, {"synergies", "Synergies"},
      {"cmc", "CMC"},              {"assembly", "Assembly"},     {"learning", "Learning"},
      {"robustness", "Robustness"}, {"baselines", "Baselines"},  {"provenance", "Provenance"}};
  std::string out = "<nav>";
  for (const auto& [id, label] : items) out += "<a href=\"#" + std::string(id) + "\">" + label + "</a>";
  return out + "</nav>";
}

}  // namespace

std::vector<std::string> ReferencedFigures(const PageSections& s) {
  std::vector<std::string> out;
  for (const auto* list : {&s.synergies, &s.cmc, &s.assembly, &s.learning, &s.robustness, &s.baselines})
    for (const auto& f : *list)
      if (f.drawn()) out.push_back(f.file());
  return out;
}

std::string RenderPage(const ReportInputs& in, const PageSections& figs, const std::vector<PaperRow>& paper,
                       const ReportProvenance& provenance, double report_wall_time_s) {
  const Experiment& e = in.experiment;
  std::string body;
  body += Section("key", "Our figures next to the paper's", "", PaperTable(paper));
  body += Section("conditions", "Conditions",
                  "The experiment's conditions and the two baselines; values are those of each condition's last ILC trial "
                  "(success: the peg's bottom-face centre ends ≥ " + Fixed(e.success_depth * kMmPerM, 0) +
                      " mm below the hole's top surface).",
                  ConditionsTable(in));
  body += Section("synergies", "Muscle synergies",
                  "Sparse NNMF of the CMC activations of the two basic movements (docs/method.md §4): two synergies per DoF, one "
                  "per direction, combined into the signed synergies the ILC drives.",
                  Figures({figs.synergies.begin(), figs.synergies.begin() + std::min<size_t>(2, figs.synergies.size())}) +
                      SynergyTables(in) +
                      Figures({figs.synergies.begin() + std::min<size_t>(2, figs.synergies.size()), figs.synergies.end()}) +
                      SensitivityTable(in));
  body += Section("cmc", "Computed muscle control",
                  "How well the musculoskeletal arm tracks the prescribed movements whose activations the synergies come "
                  "from (docs/method.md §3).",
                  CmcTable(in) + Figures(figs.cmc));
  body += Section("assembly", "Assembly trials",
                  "The four ARIE stages are shaded: 1 approach, 2 settle, 3 rotate, 4 insert (docs/method.md §2).",
                  Figures(figs.assembly));
  body += Section("learning", "Iterative learning", "", Figures(figs.learning));
  body += Section("robustness", "Robustness to dysfunctional muscles",
                  "Muscles made dysfunctional by holding their excitation at u<sub>L</sub> from the moment the synergy controller "
                  "takes over (stage 2).",
                  Figures(figs.robustness));
  body += Section("baselines", "Baselines", "", Figures(figs.baselines) + BaselineTable(in));
  body += Section("provenance", "Provenance and wall time", "",
                  ProvenanceHtml(in, provenance) + "<h3>Wall time per stage</h3>\n" + TimingTable(in, report_wall_time_s));

  const std::string dir = ReportsDirectory();
  const std::string header = "<header><h1>msk report — experiment <code>" + Escape(e.name) + "</code></h1>\n<p>" +
                             Escape(e.description) + "</p>\n" + MissingList(in) + "</header>";
  return FillTemplate(ReadTextFile(dir + "/page.html"),
                      {{"title", "msk report — " + Escape(e.name)},
                       {"css", ReadTextFile(dir + "/report.css")},
                       {"header", header},
                       {"nav", Nav()},
                       {"body", body},
                       {"footer", "<footer>" + Escape(provenance.created_by) + " · summary.json next to this page holds the "
                                  "numbers (schemas/summary.schema.json)</footer>"}},
                      dir + "/page.html");
}

}  // namespace msk::stage::report
