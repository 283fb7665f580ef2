// Test fixture of the msk-report tests: schema-valid upstream artefacts
// (movements, activations, synergies) and trials files with the shapes of real
// runs — ARIE stages 1-4 over 9 s, the orientation brought to zero by a
// minimum-jerk path in stage 3, an error that falls over the ILC trials, peg
// sliding into the hole, contact forces, excitations W_C h + u0 with the
// dysfunctional muscles held at u_L — so the report's figures show something a
// reader can judge. Numbers are made up; only the layout is real.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pipeline/core/experiment.h"
#include "pipeline/core/units.h"
#include "pipeline/io/artefact_writer.h"
#include "tests/common/run_tool.h"
#include "tests/common/synthetic_artefact.h"
#include "tests/common/temp_dir.h"

namespace msk::testing::report {

inline const std::string kPaper = std::string(MSK_SOURCE_DIR) + "/datasets/experiments/paper.json";
inline const std::vector<std::string> kMuscles = {"SUBSC", "TMIN", "BIClong", "BRA", "TRIlong", "TRIlat", "TRImed", "SUP",
                                                  "PT", "PQ", "ECRL", "ECRB", "ECU", "FCR", "FCU", "PL"};
inline const std::vector<std::string> kCoordinates = {"shoulder_rot", "elbow_flexion", "pro_sup", "deviation", "flexion"};
constexpr double kDt = 0.01;
constexpr int kMovementSamples = 401;  // 4 s at 100 Hz

inline double MinJerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10 - 15 * s + 6 * s * s);
}

// Planted synergies: column 0 = positive direction.
inline Eigen::MatrixXd PlantedW(int dof) {
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(16, 2);
  const int pos[2][4] = {{10, 11, 12, 8}, {13, 14, 15, 9}};
  const int neg[2][4] = {{13, 14, 15, 7}, {10, 11, 12, 3}};
  for (int k = 0; k < 4; ++k) {
    W(pos[dof][k], 0) = 1.0 - 0.2 * k;
    W(neg[dof][k], 1) = 0.9 - 0.17 * k;
  }
  W.col(0).normalize();
  W.col(1).normalize();
  return W;
}

inline Eigen::MatrixXd PlantedWC() {
  Eigen::MatrixXd WC(16, 2);
  for (int d = 0; d < 2; ++d) WC.col(d) = PlantedW(d).col(0) - PlantedW(d).col(1);
  return WC;
}

inline Provenance TestProvenance() {
  Provenance p;
  p.tool = "report-test";
  return p;
}

// movements.h5, activations.h5 and synergies.h5 in `dir`.
inline void WriteUpstream(const TempDir& dir) {
  const int n = kMovementSamples;
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 0, (n - 1) * kDt);
  io::ArtefactWriter mv("movements", dir / "movements.h5", TestProvenance());
  io::ArtefactWriter act("activations", dir / "activations.h5", TestProvenance());
  io::ArtefactWriter syn("synergies", dir / "synergies.h5", TestProvenance());
  FillArtefact(mv, n);
  FillArtefact(act, n);
  act.PutStrings("/muscle_names", kMuscles);
  act.PutStrings("/coordinate_names", kCoordinates);
  syn.PutStrings("/muscle_names", kMuscles);
  const char* movements[3] = {"approach", "theta_x", "theta_y"};
  for (int m = 0; m < 3; ++m) {
    const std::string g = std::string("/movements/") + movements[m];
    Eigen::MatrixXd pose = Eigen::MatrixXd::Zero(n, 6), q_d(n, 5), q(n, 5), reserve(n, 5), A(16, n);
    for (int k = 0; k < n; ++k) {
      const double s = std::sin(2 * M_PI * t(k) / t(n - 1));
      pose(k, 0) = -0.0229;
      pose(k, 1) = 0.0358;
      pose(k, 2) = m == 0 ? 0.0227 - 0.0222 * t(k) / t(n - 1) : 0.0005;
      pose(k, 3) = 17.3 * kRadPerDeg + (m == 1 ? 10 * kRadPerDeg * s : 0);
      pose(k, 4) = 0.3 * kRadPerDeg + (m == 2 ? 10 * kRadPerDeg * s : 0);
      for (int j = 0; j < 5; ++j) {
        q_d(k, j) = (10.0 * j - 20) * kRadPerDeg + (j >= 2 ? (m == 1 ? 8 : m == 2 ? 6 : 1) * kRadPerDeg * s * (j == 3 ? 1.0 : 0.6) : 0);
        q(k, j) = q_d(k, j) - (0.05 + 0.03 * j) * kRadPerDeg * std::sin(4 * M_PI * t(k) / t(n - 1) + j);
        reserve(k, j) = 1e-3 * (j + 1) * std::cos(2 * M_PI * t(k) / t(n - 1) + j);
      }
    }
    mv.PutVector(g + "/t", t);
    mv.PutMatrix(g + "/pose_target", pose);
    mv.PutMatrix(g + "/q_d", q_d);
    act.PutVector(g + "/t", t);
    act.PutMatrix(g + "/q_d", q_d);
    act.PutMatrix(g + "/q", q);
    act.PutMatrix(g + "/tracking_error", q_d - q);
    act.PutMatrix(g + "/reserve_torque", reserve);
    if (m == 0) continue;
    const int d = m - 1;
    Eigen::MatrixXd H(2, n);
    Eigen::VectorXd sign(n);
    for (int k = 0; k < n; ++k) {
      const double acc = -std::sin(2 * M_PI * t(k) / t(n - 1));
      sign(k) = acc >= 0 ? 1 : -1;
      H(0, k) = 0.02 + 0.45 * std::max(0.0, acc);
      H(1, k) = 0.02 + 0.4 * std::max(0.0, -acc);
    }
    A = (PlantedW(d) * H).cwiseMin(1.0).array() + 0.02;
    act.PutMatrix(g + "/A", A.cwiseMin(1.0));
    act.PutMatrix(g + "/U", A.cwiseMin(1.0));
    const std::string sg = std::string("/dof/") + (d == 0 ? "theta_x" : "theta_y");
    syn.PutMatrix(sg + "/W", PlantedW(d));
    syn.PutMatrix(sg + "/H", H);
    syn.PutVector(sg + "/acceleration_sign", sign);
    syn.PutScalar(sg + "/vaf", d == 0 ? 0.9905 : 0.9847);
    syn.PutVector(sg + "/sparseness", Eigen::Vector2d(0.5, 0.5));
    syn.PutVector(sg + "/objective_history", Eigen::VectorXd::LinSpaced(20, 3.0, 1.0));
    syn.PutVector(sg + "/restart_objective", Eigen::VectorXd::LinSpaced(4, 1.0, 1.3));
    syn.PutVector(sg + "/vaf_per_muscle", Eigen::VectorXd::Constant(16, 0.98));
    syn.PutJsonAttribute(sg, "summary", {{"algorithm", "hoyer-pg+mu"}});
    syn.PutInts(sg + "/ranks", {1, 2, 3, 4, 5, 6});
    Eigen::VectorXd vaf(6);
    vaf << (d == 0 ? 0.72 : 0.92), 0.985 - 0.005 * d, 0.997, 0.998, 0.9988, 0.9995;
    syn.PutVector(sg + "/vaf_by_rank", vaf);
  }
  syn.PutStrings("/dof_names", {"theta_x", "theta_y"});
  syn.PutMatrix("/W_theta_x", PlantedW(0));
  syn.PutMatrix("/W_theta_y", PlantedW(1));
  const Eigen::MatrixXd WC = PlantedWC();
  syn.PutMatrix("/W_C", WC);
  syn.PutVector("/vaf", Eigen::Vector2d(0.9905, 0.9847));
  syn.PutScalar("/cos_W_C", WC.col(0).dot(WC.col(1)) / (WC.col(0).norm() * WC.col(1).norm()));
  mv.Commit();
  act.Commit();
  syn.Commit();
}

struct TrialsSpec {
  std::string experiment = "paper";
  std::string condition = "high-precision";
  std::string feedback = "high-precision";
  std::string controller = "synergy-ilc";
  std::vector<std::string> dysfunctional;
  int trials = 6;
  double first_error_deg = 1.6, last_error_deg = 0.18;  // stages 2-3 error of trial 1 and of the last
  bool success = true;
};

// One trials file (schemas/trials.schema.json) at `path`.
inline void WriteTrials(const std::string& path, const TrialsSpec& spec) {
  const int n = 900;  // 9 s: approach 0-1, settle 1-3, rotate 3-7, insert 7-9
  const int channels = spec.controller == "muscle-ilc" ? 16 : 2;
  const Eigen::MatrixXd WC = PlantedWC();
  io::ArtefactWriter w("trials", path, TestProvenance());
  w.PutAttribute("/", "experiment", spec.experiment);
  w.PutAttribute("/", "condition", spec.condition);
  w.PutAttribute("/", "feedback", spec.feedback);
  w.PutAttribute("/", "controller", spec.controller);
  w.PutAttribute("/", "excitation_law", std::string("tonic"));
  w.PutStrings("/muscle_names", kMuscles);
  w.PutStrings("/dysfunctional_muscles", spec.dysfunctional);
  w.PutMatrix("/W_C", WC);
  w.PutVector("/u0", Eigen::VectorXd::Constant(16, 0.08));
  w.PutVector("/initial_q", Eigen::VectorXd::LinSpaced(5, -0.3, 0.4));
  Eigen::Matrix2d S;
  S << 0.012, 0.004, -0.003, 0.009;
  w.PutMatrix("/sensitivity/S", S);
  w.PutScalar("/sensitivity/condition_number", 1.9);
  w.PutJsonAttribute("/sensitivity", "summary", {{"horizon_s", 0.1}});
  w.Checkpoint("/sensitivity");

  std::vector<bool> off(16, false);
  for (const auto& m : spec.dysfunctional)
    off[static_cast<size_t>(std::find(kMuscles.begin(), kMuscles.end(), m) - kMuscles.begin())] = true;
  Eigen::VectorXd lc_err(spec.trials), lc_settle(spec.trials), lc_rotate(spec.trials), lc_depth(spec.trials),
      lc_pen(spec.trials);
  std::vector<std::int64_t> lc_success;
  for (int k = 1; k <= spec.trials; ++k) {
    const double frac = spec.trials > 1 ? (k - 1.0) / (spec.trials - 1.0) : 1.0;
    const double err = spec.first_error_deg * std::pow(spec.last_error_deg / spec.first_error_deg, frac) * kRadPerDeg;
    const bool ok = spec.success || k < spec.trials / 2;
    Eigen::VectorXd t(n), pen(n);
    std::vector<std::int64_t> stage(n), touching(n);
    Eigen::MatrixXd theta(n, 2), theta_d(n, 2), seen(n, 2), e = Eigen::MatrixXd::Zero(n, 2), pose(n, 6), force(n, 3),
        h_fb(n, channels), h_ff(n, channels), u(16, n), a(16, n), q(n, 5);
    const double theta0[2] = {17.3 * kRadPerDeg, 0.3 * kRadPerDeg};
    double sum[3] = {0, 0, 0};
    int count[3] = {0, 0, 0};
    for (int i = 0; i < n; ++i) {
      const double ti = i * kDt;
      t(i) = ti;
      stage[i] = ti < 1 ? 1 : ti < 3 ? 2 : ti < 7 ? 3 : 4;
      touching[i] = stage[i] >= 2;
      const double s3 = MinJerk((ti - 3) / 4);
      for (int d = 0; d < 2; ++d) {
        theta_d(i, d) = stage[i] <= 2 ? theta0[d] : theta0[d] * (1 - s3);
        const double wobble = err * (d == 0 ? 1.3 : 0.7) * std::sin(2.1 * ti + d) * (stage[i] == 1 ? 0.2 : 1.0);
        theta(i, d) = stage[i] == 4 ? theta_d(i, d) + wobble * std::exp(-(ti - 7) * 3) : theta_d(i, d) + wobble;
        seen(i, d) = spec.feedback == "low-precision" ? std::round(theta(i, d) / (0.5 * kRadPerDeg)) * 0.5 * kRadPerDeg : theta(i, d);
        if (stage[i] == 2 || stage[i] == 3) e(i, d) = seen(i, d) - theta_d(i, d);
      }
      const double abs_err = (std::abs(theta(i, 0) - theta_d(i, 0)) + std::abs(theta(i, 1) - theta_d(i, 1))) / 2;
      if (stage[i] == 2 || stage[i] == 3) {
        sum[0] += abs_err;
        ++count[0];
        sum[stage[i] - 1] += abs_err;
        ++count[stage[i] - 1];
      }
      const double slide = MinJerk((ti - 1) / 5.5);
      pose(i, 0) = -0.0229 * (1 - slide);
      pose(i, 1) = 0.0358 * (1 - 0.97 * slide);
      const double depth_end = ok ? 0.0252 : 0.0031;
      pose(i, 2) = stage[i] == 1 ? 0.0227 - 0.0226 * ti : stage[i] <= 3 ? 0.0001 - 0.004 * MinJerk((ti - 4.5) / 2.5)
                                                                        : -0.004 - (depth_end - 0.004) * MinJerk((ti - 7) / 1.5);
      pose(i, 3) = theta(i, 0);
      pose(i, 4) = theta(i, 1);
      pose(i, 5) = 0;
      const double fn = touching[i] ? 6 + 2.5 * std::sin(3 * ti) + (std::abs(ti - 1.02) < 0.03 ? 25 : 0) : 0;
      force(i, 0) = 0.3 * fn * std::sin(ti);
      force(i, 1) = -0.25 * fn * std::cos(ti);
      force(i, 2) = fn;
      pen(i) = touching[i] ? 2e-6 + (std::abs(ti - 1.02) < 0.03 ? 1.2e-4 : 0) : 0;
      for (int c = 0; c < channels; ++c) {
        h_fb(i, c) = -e(i, c % 2) / kRadPerDeg * 0.4;
        h_ff(i, c) = (1 - std::exp(-0.5 * k)) * 0.3 * std::sin(0.8 * ti + c);
      }
      const Eigen::Vector2d h(h_fb(i, 0) + h_ff(i, 0) + (stage[i] == 3 ? -0.25 * (1 - s3) : 0.15),
                              h_fb(i, 1) + h_ff(i, 1) + 0.05 * std::sin(ti));
      for (int m = 0; m < 16; ++m) {
        const double relax = stage[i] == 4 ? 0.4 : 1.0;
        u(m, i) = off[m] && stage[i] >= 2 ? 0.02 : std::clamp(relax * (0.08 + WC.row(m).dot(h) * 0.35), 0.02, 1.0);
        a(m, i) = i == 0 ? u(m, i) : a(m, i - 1) + (u(m, i) - a(m, i - 1)) * 0.3;
      }
      for (int j = 0; j < 5; ++j) q(i, j) = -0.3 + 0.17 * j + 0.05 * std::sin(ti + j);
    }
    char name[16];
    std::snprintf(name, sizeof name, "%04d", k);
    const std::string g = std::string("/trials/") + name;
    w.PutVector(g + "/t", t);
    w.PutInts(g + "/stage", stage);
    w.PutMatrix(g + "/q", q);
    w.PutMatrix(g + "/theta", theta);
    w.PutMatrix(g + "/theta_seen", seen);
    w.PutMatrix(g + "/theta_d", theta_d);
    w.PutMatrix(g + "/e", e);
    w.PutInts(g + "/touching", touching);
    w.PutMatrix(g + "/pose", pose);
    w.PutMatrix(g + "/contact_force", force);
    w.PutVector(g + "/penetration", pen);
    w.PutMatrix(g + "/h_fb", h_fb);
    w.PutMatrix(g + "/h_ff", h_ff);
    w.PutMatrix(g + "/u", u);
    w.PutMatrix(g + "/a", a);
    w.PutMatrix(g + "/muscle_force", a * 120.0);
    const double depth = -pose(n - 1, 2);
    const int kk = k - 1;
    lc_err(kk) = sum[0] / count[0];
    lc_settle(kk) = sum[1] / count[1];
    lc_rotate(kk) = sum[2] / count[2];
    lc_depth(kk) = depth;
    lc_pen(kk) = pen.maxCoeff();
    lc_success.push_back(depth >= 0.020);
    w.PutJsonAttribute(g, "metrics",
                       {{"success", depth >= 0.020},
                        {"insertion_depth_mm", depth * 1e3},
                        {"max_penetration_mm", pen.maxCoeff() * 1e3},
                        {"contact_force_peak_N", force.col(2).maxCoeff()},
                        {"mean_orientation_error_deg", lc_err(kk) / kRadPerDeg},
                        {"mean_orientation_error_settle_deg", lc_settle(kk) / kRadPerDeg},
                        {"mean_orientation_error_rotate_deg", lc_rotate(kk) / kRadPerDeg},
                        {"stage_start_s", {0.0, 1.0, 3.0, 7.0}},
                        {"wall_time_s", 0.5},
                        {"status", "complete"}});
    w.Checkpoint(g);
  }
  w.PutVector("/learning_curve/mean_orientation_error", lc_err);
  w.PutVector("/learning_curve/mean_orientation_error_settle", lc_settle);
  w.PutVector("/learning_curve/mean_orientation_error_rotate", lc_rotate);
  w.PutVector("/learning_curve/insertion_depth", lc_depth);
  w.PutVector("/learning_curve/max_penetration", lc_pen);
  w.PutInts("/learning_curve/success", lc_success);
  w.Commit();
}

// The spec of each condition of paper.json and of the baselines.
inline TrialsSpec SpecOf(const std::string& condition) {
  TrialsSpec s;
  s.condition = condition;
  if (condition == "low-precision") {
    s.feedback = "low-precision";
    s.first_error_deg = 1.9;
    s.last_error_deg = 0.37;
  } else if (condition.rfind("dysfunction-", 0) == 0) {
    const int k = std::stoi(condition.substr(12));
    const Experiment e = LoadExperiment(kPaper);
    s.dysfunctional = e.dysfunction_sets.at(k);
    s.last_error_deg = 0.18 + 0.035 * k;
  } else if (condition == "baseline-feedback-only") {
    s.controller = "feedback-only";
    s.first_error_deg = 1.2;
    s.last_error_deg = 1.15;
    s.success = false;
  } else if (condition == "baseline-muscle-ilc") {
    s.controller = "muscle-ilc";
    s.first_error_deg = 1.6;
    s.last_error_deg = 0.6;
  }
  return s;
}

inline std::vector<std::string> AllConditions() {
  std::vector<std::string> out = LoadExperiment(kPaper).json.at("conditions").get<std::vector<std::string>>();
  for (const char* b : {"baseline-feedback-only", "baseline-muscle-ilc"})  // the report shows them even if unlisted
    if (std::find(out.begin(), out.end(), b) == out.end()) out.push_back(b);
  return out;
}

// Upstream artefacts plus trials/<c>.h5 for `conditions`; returns the --in list.
inline std::vector<std::string> WriteInputs(const TempDir& dir, const std::vector<std::string>& conditions) {
  WriteUpstream(dir);
  std::vector<std::string> in = {dir / "movements.h5", dir / "activations.h5", dir / "synergies.h5"};
  std::filesystem::create_directories(dir / "trials");
  for (const auto& c : conditions) {
    WriteTrials(dir / ("trials/" + c + ".h5"), SpecOf(c));
    in.push_back(dir / ("trials/" + c + ".h5"));
  }
  return in;
}

inline ToolResult RunReport(const TempDir& dir, const std::vector<std::string>& in, const std::string& out,
                            std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"--experiment", kPaper, "--out", out, "--quiet", "--threads", "2"};
  if (!in.empty()) {
    args.push_back("--in");
    args.insert(args.end(), in.begin(), in.end());
  }
  args.insert(args.end(), extra.begin(), extra.end());
  return RunTool("msk-report", args, dir.path());
}

}  // namespace msk::testing::report
