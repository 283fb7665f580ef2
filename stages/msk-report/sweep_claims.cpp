#include "stages/msk-report/sweep_claims.h"

#include <cmath>
#include <map>
#include <sstream>

#include "stages/msk-report/figures.h"

namespace msk::stage::report {
namespace {

std::string Of(int part, int whole) { return std::to_string(part) + "/" + std::to_string(whole); }

}  // namespace

std::vector<PaperRow> SweepComparison(const ReportInputs& in) {
  std::vector<PaperRow> rows;
  if (!in.sweep) return rows;
  const SweepData& s = *in.sweep;
  // 1. The boundary, per feedback kind of the start grid.
  struct Counts {
    int inside = 0, inside_ok = 0, outside = 0, outside_ok = 0, unreached = 0;
  };
  std::map<std::string, Counts> by_feedback;
  for (int i = 0; i < s.size(); ++i) {
    if (s.part[static_cast<size_t>(i)] != 1) continue;
    Counts& c = by_feedback[s.feedback[static_cast<size_t>(i)]];
    if (!s.reached(i)) {
      ++c.unreached;
      continue;
    }
    const bool ok = s.success[static_cast<size_t>(i)] != 0;
    if (s.inside_mouth[static_cast<size_t>(i)]) {
      ++c.inside;
      c.inside_ok += ok;
    } else {
      ++c.outside;
      c.outside_ok += ok;
    }
  }
  for (const auto& [feedback, c] : by_feedback) {
    const int agree = c.inside_ok + (c.outside - c.outside_ok), reached = c.inside + c.outside;
    PaperRow r;
    r.claim = "success iff the lowest point projects inside the mouth (" + feedback + ", learned start grid)";
    r.paper = "observed for one start";
    r.ours = "inside: " + Of(c.inside_ok, c.inside) + " inserted; outside: " + Of(c.outside_ok, c.outside) + " inserted" +
             (c.unreached ? "; " + std::to_string(c.unreached) + " starts not reached" : "");
    r.verdict = reached == 0 ? "missing" : agree >= 0.9 * reached ? "pass" : "miss";
    r.rule = "pass when the boundary predicts >= 90 % of the reached starts (" + Of(agree, reached) + ")";
    rows.push_back(r);
  }
  // 2. Robustness per k.
  std::map<int, std::pair<int, int>> by_k;
  for (int i = 0; i < s.size(); ++i) {
    if (s.part[static_cast<size_t>(i)] != 2) continue;
    auto& [ok, sets] = by_k[static_cast<int>(std::lround(s.dysfunctional_count[i]))];
    ok += s.success[static_cast<size_t>(i)] != 0;
    ++sets;
  }
  for (const auto& [k, v] : by_k) {
    PaperRow r;
    r.claim = "inserts with " + std::to_string(k) + " dysfunctional muscles (random sets, shipped start)";
    r.paper = k == 8 ? "yes, one set of 8" : (k < 8 ? "yes (implied by 8)" : "not tested");
    r.ours = Of(v.first, v.second) + " sets inserted";
    r.verdict = v.first == v.second ? "pass" : "miss";
    r.rule = "pass when every random set inserts";
    rows.push_back(r);
  }
  return rows;
}

nlohmann::json SweepSummaryJson(const ReportInputs& in) {
  const SweepData& s = *in.sweep;
  int reached = 0, inserted = 0;
  for (int i = 0; i < s.size(); ++i) {
    reached += s.reached(i);
    inserted += s.success[static_cast<size_t>(i)] != 0;
  }
  nlohmann::json claims = nlohmann::json::array();
  for (const PaperRow& r : SweepComparison(in))
    claims.push_back({{"claim", r.claim}, {"paper", r.paper}, {"msk", r.ours}, {"verdict", r.verdict}, {"rule", r.rule}});
  return {{"points", s.size()}, {"reached", reached}, {"inserted", inserted}, {"claims", claims}};
}

std::string SweepTableText(const std::vector<PaperRow>& rows) {
  if (rows.empty()) return "";
  std::ostringstream out;
  out << "sweep: the paper's claims next to msk-sweep's measurement\n";
  for (const PaperRow& r : rows)
    out << "  [" << r.verdict << "] " << r.claim << "\n      paper: " << r.paper << "; msk: " << r.ours << " (" << r.rule << ")\n";
  return out.str();
}

}  // namespace msk::stage::report
