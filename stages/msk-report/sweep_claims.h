// The paper's two claims the sweep tests, next to what msk-sweep measured (docs/sweep.md §4):
//   1. "assembly succeeds when the projection of the peg's lowest point lies inside the hole
//      mouth at the start" — per feedback kind, over the start grid: how many reached starts
//      inside / outside the mouth went in;
//   2. "assembly still succeeds with 8 of 16 dysfunctional muscles" (one set in the paper) —
//      per k over the random sets.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "stages/msk-report/report_inputs.h"
#include "stages/msk-report/summary.h"

namespace msk::stage::report {

// Empty without a sweep.
std::vector<PaperRow> SweepComparison(const ReportInputs& in);

// summary.json's /sweep (schemas/summary.schema.json): point counts and the rows above.
// Only called with a sweep.
nlohmann::json SweepSummaryJson(const ReportInputs& in);

// The same as plain text (make sweep prints it); "" without a sweep.
std::string SweepTableText(const std::vector<PaperRow>& rows);

}  // namespace msk::stage::report
