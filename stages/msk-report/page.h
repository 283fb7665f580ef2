// index.html: the page template (reports/page.html + reports/report.css, inlined)
// filled with the report's sections — tables built here, figures referenced as
// figures/<id>.svg (relative, so the page opens from disk with no network).
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "pipeline/core/provenance.h"
#include "stages/msk-report/figures.h"
#include "stages/msk-report/summary.h"

namespace msk::stage::report {

struct PageSections {
  std::vector<Figure> synergies, cmc, assembly, learning, robustness, baselines, sweep;
};

// The report's own provenance: what it was made from (artefacts, experiment
// sections, model, templates) and with which code.
struct ReportProvenance {
  std::string created_by;
  std::vector<InputFile> inputs;
  nlohmann::json config;
};

std::string RenderPage(const ReportInputs& in, const PageSections& figures, const std::vector<PaperRow>& paper,
                       const ReportProvenance& provenance, double report_wall_time_s);

// Every figures/… file the page references (for tests and the build's check).
std::vector<std::string> ReferencedFigures(const PageSections& figures);

}  // namespace msk::stage::report
