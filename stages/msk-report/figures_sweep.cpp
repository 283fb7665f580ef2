// The sweep's figures (msk-sweep, docs/sweep.md): one success map per feedback kind, tilt and
// tilt direction of the start grid, with the hole's mouth and the paper's boundary (the
// lowest rim point projecting onto the mouth's edge); and the success rate per number of
// random dysfunctional muscles.
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "stages/msk-report/figures.h"

namespace msk::stage::report {
namespace {

// Maps are keyed by feedback, tilt and direction (rounded to 0.01°, as configured).
using MapKey = std::tuple<std::string, long, long>;

long Centideg(double rad) { return std::lround(rad * kDegPerRad * 100); }

}  // namespace

std::vector<Figure> SweepFigures(const ReportInputs& in, FigureSet& set) {
  std::vector<Figure> out;
  if (!in.sweep) return out;
  const SweepData& s = *in.sweep;
  const double R = s.hole_radius * kMmPerM, r = s.peg_radius * kMmPerM;
  std::map<MapKey, std::vector<int>> maps;
  int reference = -1;
  for (int i = 0; i < s.size(); ++i) {
    if (s.part[static_cast<size_t>(i)] == 0 && reference < 0) reference = i;
    if (s.part[static_cast<size_t>(i)] == 1)
      maps[{s.feedback[static_cast<size_t>(i)], Centideg(s.tilt[i]), Centideg(s.direction[i])}].push_back(i);
  }
  int n = 0;
  for (const auto& [key, points] : maps) {
    const auto& [feedback, tilt_cd, dir_cd] = key;
    const double tilt = tilt_cd / 100.0 / kDegPerRad, dir = dir_cd / 100.0 / kDegPerRad;
    const Eigen::Index m = static_cast<Eigen::Index>(points.size());
    Eigen::VectorXd x(m), y(m), half(m), outcome(m);
    double step = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < m; ++j) {
      const int i = points[static_cast<size_t>(j)];
      x[j] = s.start_pose(i, 0) * kMmPerM;
      y[j] = s.start_pose(i, 1) * kMmPerM;
      outcome[j] = !s.reached(i) ? 2 : s.success[static_cast<size_t>(i)] ? 1 : 0;
      for (Eigen::Index k = 0; k < j; ++k) {
        const double d = std::max(std::abs(x[j] - x[k]), std::abs(y[j] - y[k]));
        if (d > 1e-6) step = std::min(step, d);
      }
    }
    half.setConstant(std::isfinite(step) ? 0.45 * step : 5.0);  // squares of 90 % of the lattice step
    // The boundary: |c + r cos θ d| = R, a circle of radius R about −r cos θ d.
    const double bx = -r * std::cos(tilt) * std::cos(dir), by = -r * std::cos(tilt) * std::sin(dir);
    const double pad = half[0] + 4;
    const double xmin = std::min({x.minCoeff(), -R, bx - R}) - pad, xmax = std::max({x.maxCoeff(), R, bx + R}) + pad;
    const double ymin = std::min({y.minCoeff(), -R, by - R}) - pad, ymax = std::max({y.maxCoeff(), R, by + R}) + pad;
    int inserted = 0;
    for (Eigen::Index j = 0; j < m; ++j) inserted += outcome[j] == 1;
    Figure f{"sweep_map_" + std::to_string(n++),
             "Success map: " + feedback + ", tilt " + Fixed(tilt_cd / 100.0, 1) + "°, lowest point towards " +
                 Fixed(dir_cd / 100.0, 0) + "°",
             "Each square is one start (its bottom-face centre; lowest rim point at the shipped start's height): " +
                 std::to_string(inserted) + " of " + std::to_string(m) +
                 " inserted. Inside the dashed circle the lowest rim point projects inside the mouth (the paper's "
                 "condition); the solid circle is the mouth.",
             "", 0};
    GnuplotJob& job = set.Draw(f, "sweep_map.gp", 820, 560);
    job.Set("data", set.Data(f.id + ".dat", {{"x_mm", x}, {"y_mm", y}, {"half_mm", half}, {"outcome", outcome}}));
    job.Set("title_text", feedback + ", tilt " + Fixed(tilt_cd / 100.0, 1) + " deg, direction " + Fixed(dir_cd / 100.0, 0) + " deg");
    job.Set("R", R);
    job.Set("bx", bx);
    job.Set("by", by);
    for (const auto& [name, v] : {std::make_pair("xmin", xmin), {"xmax", xmax}, {"ymin", ymin}, {"ymax", ymax}}) job.Set(name, v);
    // The shipped start on the map of its tilt and direction.
    const bool has_ref = reference >= 0 && std::abs(Centideg(s.tilt[reference]) - tilt_cd) <= 50 &&
                         std::abs(Centideg(s.direction[reference]) - dir_cd) <= 100;  // within 0.5° and 1°
    job.Set("has_ref", has_ref ? 1.0 : 0.0);
    job.Set("ref_x", reference >= 0 ? s.start_pose(reference, 0) * kMmPerM : 0.0);
    job.Set("ref_y", reference >= 0 ? s.start_pose(reference, 1) * kMmPerM : 0.0);
    out.push_back(f);
  }
  std::map<int, std::pair<int, int>> by_k;  // k → (inserted, sets)
  for (int i = 0; i < s.size(); ++i) {
    if (s.part[static_cast<size_t>(i)] != 2) continue;
    auto& [ok, sets] = by_k[static_cast<int>(std::lround(s.dysfunctional_count[i]))];
    ok += s.success[static_cast<size_t>(i)] ? 1 : 0;
    ++sets;
  }
  if (!by_k.empty()) {
    Eigen::VectorXd k(static_cast<Eigen::Index>(by_k.size())), rate(k.size()), ok(k.size()), sets(k.size());
    Eigen::Index j = 0;
    for (const auto& [count, v] : by_k) {
      k[j] = count;
      ok[j] = v.first;
      sets[j] = v.second;
      rate[j] = static_cast<double>(v.first) / v.second;
      ++j;
    }
    Figure f{"sweep_robustness", "Robustness over random dysfunction sets",
             "From the shipped start: the fraction of random sets of k muscles, held at u<sub>L</sub> from stage 2 on, with "
             "which the peg still went in (labels: inserted / sets).",
             "", 0};
    GnuplotJob& job = set.Draw(f, "sweep_robustness.gp", 720, 420);
    job.Set("data", set.Data("sweep_robustness.dat", {{"k", k}, {"rate", rate}, {"inserted", ok}, {"sets", sets}}));
    job.Set("title_text", "success rate per k");
    out.push_back(f);
  }
  return out;
}

}  // namespace msk::stage::report
