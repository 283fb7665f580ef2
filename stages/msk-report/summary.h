// summary.json (docs/design.md §4, schemas/summary.schema.json) and the comparison
// of our figures with the paper's (docs/method.md §6), shared by the page, the
// summary and the terminal table `make demo` prints.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "stages/msk-report/report_inputs.h"

namespace msk::stage::report {

// Per coordinate of one CMC movement: RMS of q_d − q (deg) and peak |reserve| (N m).
struct CmcStats {
  std::vector<std::string> coordinates;
  std::vector<double> tracking_rms_deg, reserve_peak_Nm;
};
CmcStats StatsOf(const CmcMovement& movement, const std::vector<std::string>& coordinates);

// The summary document; `report_wall_time_s` is msk-report's own time so far.
// Validated against schemas/summary.schema.json (a violation is a defect of
// msk-report: InternalError naming the field).
nlohmann::json BuildSummary(const ReportInputs& in, double report_wall_time_s);

struct PaperRow {
  std::string claim;    // "mean orientation error, precise feedback"
  std::string paper;    // "0.21°"
  std::string ours;     // "0.18° (trial 30)" or "missing"
  std::string verdict;  // "pass" | "miss" | "missing"
  std::string rule;     // how the verdict is decided
};
std::vector<PaperRow> PaperComparison(const ReportInputs& in);

// The comparison as a plain-text table (for the terminal), with a line naming
// the missing conditions.
std::string KeyTableText(const ReportInputs& in, const std::vector<PaperRow>& rows);

}  // namespace msk::stage::report
