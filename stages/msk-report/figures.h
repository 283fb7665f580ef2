// The report's figures: which data each one draws, its caption (one line: what
// to read from it) and the gnuplot job that draws it (reports/gnuplot/*.gp).
// A figure whose data is missing is kept, with `missing` saying what is absent,
// so the page shows the gap instead of dropping it.
#pragma once

#include <deque>
#include <string>
#include <vector>

#include "pipeline/core/units.h"
#include "stages/msk-report/gnuplot.h"
#include "stages/msk-report/report_inputs.h"

namespace msk::stage::report {

constexpr double kMmPerM = 1000.0;

struct Figure {
  std::string id;       // figures/<id>.svg
  std::string title;    // HTML (made by msk-report, may hold <sub>/<sup>)
  std::string caption;  // HTML, one line: what to read from the figure
  std::string missing;  // plain text: not drawn, and why
  int width = 0;        // px of the SVG (the page scales it down, never up)

  std::string file() const { return "figures/" + id + ".svg"; }
  bool drawn() const { return missing.empty(); }
};

// Collects the gnuplot jobs of a report being built in `build_dir`
// (figures go to build_dir/figures, data and logs to work_dir).
class FigureSet {
 public:
  FigureSet(std::string build_dir, std::string work_dir);

  // A figure drawn by `script` at width × height px; set its variables on the job.
  GnuplotJob& Draw(Figure& figure, const std::string& script, int width, int height);
  // Writes a data file into the work directory and returns its bare name (gnuplot
  // runs there). `labels`, when given, become the last column (one per row).
  std::string Data(const std::string& name, const std::vector<std::pair<std::string, Eigen::VectorXd>>& columns,
                   const std::vector<std::string>& labels = {});
  std::string Image(const std::string& name, const Eigen::VectorXd& x, const Eigen::MatrixXd& values_by_row);

  const std::deque<GnuplotJob>& jobs() const { return jobs_; }
  const std::string& work_dir() const { return work_dir_; }

 private:
  std::string build_dir_, work_dir_;
  std::deque<GnuplotJob> jobs_;
};

// Section by section, in page order.
std::vector<Figure> SynergyFigures(const ReportInputs& in, FigureSet& set);
std::vector<Figure> CmcFigures(const ReportInputs& in, FigureSet& set);
std::vector<Figure> AssemblyFigures(const ReportInputs& in, FigureSet& set);
std::vector<Figure> LearningFigures(const ReportInputs& in, FigureSet& set);
std::vector<Figure> RobustnessFigures(const ReportInputs& in, FigureSet& set);
std::vector<Figure> BaselineFigures(const ReportInputs& in, FigureSet& set);
std::vector<Figure> SweepFigures(const ReportInputs& in, FigureSet& set);  // none without a sweep

// Shared by the figure files: "%.*f"; words joined by blanks; a figure not drawn.
std::string Fixed(double value, int decimals);
std::string Words(const std::vector<std::string>& words);
Figure MissingFigure(const std::string& id, const std::string& title, const std::string& why);

// Also shared: the condition standing for "k dysfunctional
// muscles" (0 = high-precision), and the name a missing condition's file would have.
std::string DysfunctionCondition(int k);
std::string MissingConditions(const ReportInputs& in, const std::vector<std::string>& names);

// The controller's excitations as an image: u [16 × n] averaged into at most
// `max_columns` time bins; sets <variable> (the data file), <variable>_tics
// (muscle names, dysfunctional ones marked), _t0/_t1 (time range) and _max.
void SetMuscleImage(FigureSet& set, GnuplotJob& job, const std::string& variable, const std::string& name,
                    const TrialSignals& trial, const std::vector<std::string>& muscles,
                    const std::vector<std::string>& dysfunctional, int max_columns = 400);

}  // namespace msk::stage::report
