#include "stages/msk-report/report_stage.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>

#include "pipeline/core/atomic_file.h"
#include "pipeline/core/error.h"
#include "pipeline/core/experiment.h"
#include "pipeline/core/json_config.h"
#include "pipeline/core/provenance.h"
#include "pipeline/core/require.h"
#include "stages/msk-report/figures.h"
#include "stages/msk-report/html.h"
#include "stages/msk-report/page.h"
#include "stages/msk-report/report_inputs.h"
#include "stages/msk-report/summary.h"
#include "stages/msk-report/sweep_claims.h"

namespace msk::stage::report {
namespace fs = std::filesystem;
namespace {

// Everything the page is made from, templates and scripts included, so an
// edited gnuplot script makes the report stale too.
ReportProvenance MakeProvenance(const ReportRequest& r, const ReportInputs& in) {
  Provenance p;
  p.tool = "msk-report";
  ReportProvenance out;
  out.created_by = p.CreatedBy();
  for (const auto& a : in.artefacts) out.inputs.push_back(DescribeInput(a.role, a.path));
  for (auto& f : DescribeExperimentInputs("msk-report", r.experiment)) out.inputs.push_back(f);
  if (!r.model.empty()) out.inputs.push_back(DescribeInput("model", r.model));
  std::vector<std::string> templates;
  for (const auto& entry : fs::recursive_directory_iterator(ReportsDirectory()))
    if (entry.is_regular_file()) templates.push_back(entry.path().string());
  std::sort(templates.begin(), templates.end());
  for (const auto& t : templates) out.inputs.push_back(DescribeInput("template", t));
  out.config = {{"experiment", StageConfig(in.experiment, "msk-report")}};
  return out;
}

nlohmann::json ProvenanceJson(const ReportProvenance& p) {
  return {{"created_by", p.created_by}, {"inputs", InputsToJson(p.inputs)}, {"config", p.config}};
}

// --out must be a report directory (or absent): never replace another directory.
void CheckOutDirectory(const std::string& out) {
  std::error_code ec;
  if (!fs::exists(out, ec)) return;
  if (!fs::is_directory(out, ec)) throw InputError(out, "--out", "exists and is not a directory");
  if (fs::is_empty(out, ec)) return;
  if (!fs::exists(fs::path(out) / "summary.json", ec) || !fs::exists(fs::path(out) / "provenance.json", ec))
    throw InputError(out, "--out", "exists and is not an msk report directory (no summary.json and provenance.json); "
                                   "refusing to replace it");
}

bool UpToDate(const std::string& out, const nlohmann::json& provenance) {
  std::error_code ec;
  for (const char* f : {"index.html", "summary.json", "key_table.txt", "provenance.json"})
    if (!fs::exists(fs::path(out) / f, ec)) return false;
  try {
    return ReadJsonFile((fs::path(out) / "provenance.json").string()) == provenance;
  } catch (const InputError&) {
    return false;
  }
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  f.close();
  if (!f) throw InternalError("msk-report: cannot write " + path + " (disk full?)");
}

// A directory removed when the scope ends (the build and work directories of a
// run that failed, the work directory of one that succeeded).
struct ScopedDirectory {
  std::string path;
  ~ScopedDirectory() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
};

// The summary with its keys in docs/design.md §4's order and the conditions in the
// experiment's (the JSON is the same; people read it too).
std::string SummaryText(const nlohmann::json& summary, const ReportInputs& in) {
  auto ordered = [](const nlohmann::json& j) { return nlohmann::ordered_json::parse(j.dump()); };
  nlohmann::ordered_json out;
  for (const char* key : {"schema", "schema_version", "experiment", "conditions", "synergies", "cmc", "timing_s"})
    out[key] = key == std::string("conditions") ? nlohmann::ordered_json::object() : ordered(summary.at(key));
  for (const auto& name : in.expected_conditions)
    if (summary.at("conditions").contains(name)) out["conditions"][name] = ordered(summary["conditions"][name]);
  if (summary.contains("sweep")) out["sweep"] = ordered(summary["sweep"]);
  return out.dump(2);
}

}  // namespace

nlohmann::json ReportConfig(const ReportRequest& r) {
  return {{"experiment", StageConfig(LoadExperiment(r.experiment), "msk-report")}, {"threads", r.threads}};
}

ReportResult RunReport(const ReportRequest& r, Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  if (r.out.empty()) throw InputError("", "--out", "a report directory is required");
  const std::string out = fs::absolute(r.out).lexically_normal().string();
  CheckOutDirectory(out);
  RequireWritableOutput(out);

  const ReportInputs in = LoadReportInputs({r.experiment, r.model, r.inputs});
  progress.Advance(1, "inputs");
  const ReportProvenance prov = MakeProvenance(r, in);
  const nlohmann::json prov_json = ProvenanceJson(prov);
  const std::vector<PaperRow> paper = PaperComparison(in);
  ReportResult result;
  result.key_table = KeyTableText(in, paper);
  if (!r.force && UpToDate(out, prov_json)) {
    result.account = r.out + " is up to date (use --force to rebuild)";
    return result;
  }

  RemoveStaleTemporaries(out);
  ScopedDirectory build{TemporarySibling(out)}, work{out + ".tmp.work." + std::to_string(::getpid())};
  fs::create_directories(fs::path(build.path) / "figures");
  fs::create_directories(work.path);

  FigureSet set(build.path, work.path);
  PageSections figures;
  figures.synergies = SynergyFigures(in, set);
  figures.cmc = CmcFigures(in, set);
  figures.assembly = AssemblyFigures(in, set);
  figures.learning = LearningFigures(in, set);
  figures.robustness = RobustnessFigures(in, set);
  figures.baselines = BaselineFigures(in, set);
  figures.sweep = SweepFigures(in, set);
  RunGnuplot({set.jobs().begin(), set.jobs().end()}, work.path, r.threads);
  progress.Advance(1, std::to_string(set.jobs().size()) + " figures");

  const nlohmann::json summary = BuildSummary(in, elapsed());
  WriteText(build.path + "/summary.json", SummaryText(summary, in) + "\n");
  WriteText(build.path + "/index.html", RenderPage(in, figures, paper, prov, elapsed()));
  WriteText(build.path + "/key_table.txt", result.key_table);
  if (in.sweep) WriteText(build.path + "/sweep_table.txt", SweepTableText(SweepComparison(in)));
  WriteText(build.path + "/provenance.json", prov_json.dump(2) + "\n");
  ReplaceDirectoryAtomically(build.path, out);
  build.path.clear();  // published
  progress.Advance(1, "page");

  const size_t drawn = ReferencedFigures(figures).size();
  result.account = "wrote " + r.out + "/index.html (" + std::to_string(drawn) + " figures, " +
                   std::to_string(in.conditions.size()) + " of " + std::to_string(in.expected_conditions.size()) +
                   " conditions) in " + Fixed(elapsed(), 2) + " s";
  return result;
}

}  // namespace msk::stage::report
