// Figures of the synergies (synergies.h5, with movements.h5 for the targets'
// accelerations) and of CMC (activations.h5).
#include <algorithm>

#include "pipeline/kinematics/trajectory_derivatives.h"
#include "stages/msk-report/figures.h"
#include "stages/msk-report/summary.h"

namespace msk::stage::report {
namespace {

constexpr int kPoseColumn[2] = {3, 4};  // θx, θy columns of pose_target
const char* const kDofLabel[2] = {"θ_x", "θ_y"};

Eigen::VectorXd Indices(Eigen::Index n) { return Eigen::VectorXd::LinSpaced(n, 0, static_cast<double>(n - 1)); }

// The DoF's target acceleration (deg/s²) at the H samples, when movements.h5 holds
// the same samples; empty otherwise.
Eigen::VectorXd TargetAcceleration(const ReportInputs& in, int d, Eigen::Index n) {
  if (!in.movements) return {};
  const MovementTarget& m = in.movements->at(kDofs[d]);
  if (m.t.size() != n || n < 4) return {};
  const double h = (m.t(n - 1) - m.t(0)) / static_cast<double>(n - 1);
  Eigen::MatrixXd qdot, qddot;
  DifferentiateSamples(m.pose_target.col(kPoseColumn[d]), h, &qdot, &qddot);
  return qddot.col(0) * kDegPerRad;
}

}  // namespace

std::vector<Figure> SynergyFigures(const ReportInputs& in, FigureSet& set) {
  std::vector<Figure> out;
  if (!in.synergies) {
    const std::string why = "synergies.h5 was not given (make synergies)";
    out.push_back(MissingFigure("synergies", "Synergies per DoF", why));
    out.push_back(MissingFigure("w_c", "Combined signed synergies W<sup>C</sup>", why));
    out.push_back(MissingFigure("vaf_rank", "VAF against the number of synergies", why));
    out.push_back(MissingFigure("intensity", "Synergy intensity against the movement's acceleration", why));
    return out;
  }
  const SynergyData& s = *in.synergies;
  const auto& muscles = s.muscle_names;
  const Eigen::Index l = s.dof[0].W.cols();
  {
    Figure f{"synergies", "Synergies per DoF (W<sub>θx</sub>, W<sub>θy</sub>)",
             "Which muscles each synergy recruits: per DoF, the positive-direction synergy (+) and the negative one (−); "
             "columns have unit length, so bars compare muscles within a synergy.",
             "", 0};
    GnuplotJob& job = set.Draw(f, "synergies.gp", 1000, 640);
    std::vector<std::pair<std::string, Eigen::VectorXd>> cols = {{"index", Indices(s.W_C.rows())}};
    for (int d = 0; d < 2; ++d)
      for (Eigen::Index k = 0; k < l; ++k) cols.push_back({std::string(kDofs[d]) + "_" + std::to_string(k + 1), s.dof[d].W.col(k)});
    job.Set("data", set.Data("synergies.dat", cols, muscles));
    job.Set("per_dof", static_cast<double>(l));
    job.Set("label_col", static_cast<double>(cols.size() + 1));
    out.push_back(f);
  }
  {
    Figure f{"w_c", "Combined signed synergies W<sup>C</sup> (Eq. 27–29)",
             "The excitation direction each controller channel drives: a muscle above zero is excited by a positive "
             "intensity h, below zero by a negative one; cos(W<sup>C</sup><sub>θx</sub>, W<sup>C</sup><sub>θy</sub>) = " + Fixed(s.cos_W_C, 3) +
                 " (near ±1: the two channels are nearly collinear).",
             "", 0};
    GnuplotJob& job = set.Draw(f, "w_c.gp", 1000, 380);
    job.Set("data", set.Data("w_c.dat", {{"index", Indices(s.W_C.rows())}, {"theta_x", s.W_C.col(0)}, {"theta_y", s.W_C.col(1)}},
                             muscles));
    out.push_back(f);
  }
  {
    Figure f{"vaf_rank", "VAF against the number of synergies",
             "How much of each basic movement's activation matrix a given number of sparse synergies explains; "
             "the dashed line marks the " + std::to_string(l) + " per DoF the controller uses (VAF θx " +
                 Fixed(100 * s.dof[0].vaf, 1) + " %, θy " + Fixed(100 * s.dof[1].vaf, 1) + " %).",
             "", 0};
    if (s.dof[0].ranks != s.dof[1].ranks) {
      f.missing = "synergies.h5 holds different rank sweeps for theta_x and theta_y";
    } else {
      GnuplotJob& job = set.Draw(f, "vaf_rank.gp", 640, 380);
      Eigen::VectorXd ranks(static_cast<Eigen::Index>(s.dof[0].ranks.size()));
      for (Eigen::Index k = 0; k < ranks.size(); ++k) ranks(k) = static_cast<double>(s.dof[0].ranks[static_cast<size_t>(k)]);
      job.Set("data", set.Data("vaf_rank.dat", {{"rank", ranks}, {"theta_x", 100 * s.dof[0].vaf_by_rank},
                                                {"theta_y", 100 * s.dof[1].vaf_by_rank}}));
      job.Set("chosen", static_cast<double>(l));
    }
    out.push_back(f);
  }
  {
    Figure f{"intensity", "Synergy intensity H against the movement's acceleration",
             "", "", 0};
    GnuplotJob& job = set.Draw(f, "intensity.gp", 1000, 620);
    bool have_acceleration = true, have_time = true;
    double acc_max = 0;
    for (int d = 0; d < 2; ++d) {
      const SynergyDof& x = s.dof[d];
      const Eigen::Index n = x.H.cols();
      Eigen::VectorXd t;
      if (in.cmc && in.cmc->movements.at(kDofs[d]).t.size() == n) t = in.cmc->movements.at(kDofs[d]).t;
      else if (in.movements && in.movements->at(kDofs[d]).t.size() == n) t = in.movements->at(kDofs[d]).t;
      else { t = Indices(n); have_time = false; }
      Eigen::VectorXd acc = TargetAcceleration(in, d, n);
      if (acc.size() == 0) { acc = x.acceleration_sign; have_acceleration = false; }
      acc_max = std::max(acc_max, acc.cwiseAbs().maxCoeff());
      std::vector<std::pair<std::string, Eigen::VectorXd>> cols = {{"t", t}, {"acceleration", acc}};
      for (Eigen::Index k = 0; k < x.H.rows(); ++k) cols.push_back({"H" + std::to_string(k + 1), x.H.row(k).transpose()});
      job.Set(std::string("data_") + kDofs[d], set.Data(std::string("intensity_") + kDofs[d] + ".dat", cols));
    }
    job.Set("per_dof", static_cast<double>(l));
    job.Set("acc_max", std::max(acc_max, 1e-9));
    job.Set("xlabel", have_time ? "time (s)" : "sample (no activations.h5 or movements.h5 with these samples)");
    job.Set("acc_label", have_acceleration ? "target acceleration (deg/s²)" : "sign of the target acceleration (1)");
    f.caption = std::string("Whether each synergy's intensity follows one sign of the movement's acceleration: H<sub>1</sub> (+) "
                            "should rise while the target accelerates positively, H<sub>2</sub> (−) while it decelerates") +
                (have_acceleration ? "." : " (movements.h5 not given: the sign recorded in synergies.h5 is drawn).");
    out.push_back(f);
  }
  return out;
}

std::vector<Figure> CmcFigures(const ReportInputs& in, FigureSet& set) {
  std::vector<Figure> out;
  const char* const movements[] = {"approach", "theta_x", "theta_y"};
  const char* const titles[] = {"approach (stage 1, down along −z)", "basic movement θ<sub>x</sub>", "basic movement θ<sub>y</sub>"};
  for (int m = 0; m < 3; ++m) {
    const std::string id = std::string("cmc_") + movements[m];
    const std::string title = std::string("CMC tracking: ") + titles[m];
    if (!in.cmc) {
      out.push_back(MissingFigure(id, title, "activations.h5 was not given (make cmc)"));
      continue;
    }
    const CmcMovement& c = in.cmc->movements.at(movements[m]);
    const CmcStats stats = StatsOf(c, in.cmc->coordinate_names);
    const double worst_rms = *std::max_element(stats.tracking_rms_deg.begin(), stats.tracking_rms_deg.end());
    // The worst reserve of the coordinates the muscles drive; a locked one's is its lock's torque.
    double worst_reserve = 0;
    std::vector<std::string> locked;
    for (size_t j = 0; j < in.cmc->coordinate_names.size(); ++j) {
      if (c.IsLocked(in.cmc->coordinate_names[j])) {
        locked.push_back(in.cmc->coordinate_names[j]);
      } else {
        worst_reserve = std::max(worst_reserve, stats.reserve_peak_Nm[j]);
      }
    }
    Figure f{id, title,
             "How closely the arm follows the prescribed joint angles (solid achieved, dashed desired), the tracking "
             "error and how much the penalised reserve actuators had to help; worst RMS error " +
                 Fixed(worst_rms, 3) + "°, worst reserve peak " + Fixed(worst_reserve, 4) + " N·m" +
                 (locked.empty() ? std::string(".")
                                 : " (" + Words(locked) + " locked: their reserve curves are the locks' torques)."),
             "", 0};
    GnuplotJob& job = set.Draw(f, "cmc.gp", 1000, 760);
    std::vector<std::pair<std::string, Eigen::VectorXd>> cols = {{"t", c.t}};
    const Eigen::Index n_dof = c.q.cols();
    for (Eigen::Index j = 0; j < n_dof; ++j) cols.push_back({"q" + std::to_string(j), c.q.col(j) * kDegPerRad});
    for (Eigen::Index j = 0; j < n_dof; ++j) cols.push_back({"q_d" + std::to_string(j), c.q_d.col(j) * kDegPerRad});
    for (Eigen::Index j = 0; j < n_dof; ++j) cols.push_back({"e" + std::to_string(j), c.tracking_error.col(j) * kDegPerRad});
    for (Eigen::Index j = 0; j < n_dof; ++j) cols.push_back({"reserve" + std::to_string(j), c.reserve.col(j)});
    job.Set("data", set.Data(id + ".dat", cols));
    std::string names;
    for (const auto& name : in.cmc->coordinate_names) names += (names.empty() ? "" : " ") + name;
    job.Set("names", names);
    job.Set("n_dof", static_cast<double>(n_dof));
    out.push_back(f);
  }
  return out;
}

}  // namespace msk::stage::report
