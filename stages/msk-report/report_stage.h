// msk-report: out/report/ = index.html + figures/*.svg (gnuplot) + summary.json
// (docs/design.md §4) + key_table.txt (what `make demo` prints) + provenance.json.
// The report is built in a temporary sibling directory and replaces --out in
// one atomic exchange, so a failed run (bad input: exit 2, gnuplot failure:
// exit 1) leaves the previous report untouched and no half-written one.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "pipeline/core/progress.h"

namespace msk::stage::report {

struct ReportRequest {
  std::string experiment;           // required
  std::string model;                // optional: artefacts must have been made from it
  std::vector<std::string> inputs;  // movements.h5, activations.h5, synergies.h5, trials/*.h5 (any present)
  std::string out;                  // the report directory
  int threads = 1;                  // gnuplot processes at once
  bool force = false;
};

// The effective configuration (--print-config): the experiment sections read.
nlohmann::json ReportConfig(const ReportRequest& request);

struct ReportResult {
  std::string account;    // one line: "wrote out/report/index.html …" or "… is up to date"
  std::string key_table;  // the comparison with the paper, as plain text
};

ReportResult RunReport(const ReportRequest& request, Progress& progress);

}  // namespace msk::stage::report
