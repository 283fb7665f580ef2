// msk-trials as a command-line stage on the ci experiment (3 short ILC trials): the artefact
// and its invariants, determinism (same seed, --threads 1 and 2), kill + resume, and bad
// inputs (exit 2 naming file and field, no artefact).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "pipeline/io/artefact_reader.h"
#include "pipeline/io/hdf5_store.h"
#include "tests/common/ci_upstream.h"
#include "tests/common/edited_experiment.h"
#include "tests/common/run_tool.h"
#include "tests/common/same_datasets.h"
#include "tests/common/temp_dir.h"

namespace msk {
namespace {

namespace fs = std::filesystem;

using testing::kModel;
using testing::kCi;

std::string EditedCi(const std::string& dir, const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
  return testing::EditedJson(kCi, dir + "/" + name, edit);
}

using testing::ExpectSameDatasets;

// max |h_fb + K e + D ė| on row r, ė = (e_r − e_{r−1})/T: the PD law h_fb = −G (K e + D ė)
// with G = I (the ci synergies' channels are one intensity per DoF).
double PdResidual(const Eigen::MatrixXd& h_fb, const Eigen::MatrixXd& e, Eigen::Index r, double K, double D, double T) {
  return (h_fb.row(r) + K * e.row(r) + D * (e.row(r) - e.row(r - 1)) / T).cwiseAbs().maxCoeff();
}

class TrialsStage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir;
    const std::string d = dir_->path();
    testing::RunUpstreamStages(kModel, kCi, d);
    if (HasFatalFailure()) return;
    auto tr = Trials("high-precision", d + "/hp.h5", 1);
    ASSERT_EQ(tr.exit_code, 0) << tr.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string File(const std::string& name) { return dir_->path() + "/" + name; }
  static testing::ToolResult Trials(const std::string& condition, const std::string& out, int threads,
                                    const std::string& experiment = kCi, std::vector<std::string> in = {}) {
    if (in.empty()) in = {File("synergies.h5"), File("activations.h5")};
    std::vector<std::string> args = {"--model", kModel, "--experiment", experiment, "--condition", condition, "--in"};
    args.insert(args.end(), in.begin(), in.end());
    for (const std::string& a : {std::string("--out"), out, std::string("--threads"), std::to_string(threads)}) args.push_back(a);
    return testing::RunTool("msk-trials", args, dir_->path());
  }
  static testing::TempDir* dir_;
};
testing::TempDir* TrialsStage::dir_ = nullptr;

TEST_F(TrialsStage, WritesAValidArtefactWithEveryTrialAndItsMetrics) {
  const auto v = testing::RunTool("msk-inspect", {"--validate", File("hp.h5")}, dir_->path());
  EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
  io::ArtefactReader t(File("hp.h5"), "trials");
  EXPECT_EQ(t.StringAttribute("/", "condition"), "high-precision");
  EXPECT_EQ(t.StringAttribute("/", "controller"), "synergy-ilc");
  const nlohmann::json ci = nlohmann::json::parse(testing::Slurp(kCi));
  const int trials = ci["ilc"]["trials"];
  const nlohmann::json insert = ci["gains"]["high-precision"]["insert"];
  const double K4 = insert["K_fb"], D4 = insert["D_fb"];
  const double T = 1.0 / ci["controller"]["rate_hz"].get<double>();
  ASSERT_GT(K4, 0.0);
  EXPECT_EQ(static_cast<int>(t.Instances("/trials").size()), trials);
  const Eigen::Matrix2d S = t.Matrix("/sensitivity/S");
  EXPECT_TRUE(S.allFinite());
  EXPECT_GT(t.Scalar("/sensitivity/condition_number"), 1.0 - 1e-12);
  // The posture it was measured at: five finite angles (it once held eleven, read past a temporary).
  const nlohmann::json q_rad = t.JsonAttribute("/sensitivity", "summary").at("q_rad");
  ASSERT_EQ(q_rad.size(), 5u) << q_rad.dump();
  for (const auto& q : q_rad) EXPECT_TRUE(q.is_number() && std::isfinite(q.get<double>())) << q_rad.dump();
  const Eigen::VectorXd curve = t.Vector("/learning_curve/mean_orientation_error");
  ASSERT_EQ(curve.size(), trials);
  for (int k = 1; k <= trials; ++k) {
    char name[16];
    std::snprintf(name, sizeof name, "%04d", k);
    const std::string g = std::string("/trials/") + name;
    const nlohmann::json m = t.JsonAttribute(g, "metrics");
    EXPECT_EQ(m["status"], "completed") << g << ": " << m["message"];
    EXPECT_TRUE(m["all_finite"].get<bool>()) << g;
    EXPECT_NEAR(m["mean_orientation_error_deg"].get<double>(), curve[k - 1] * 180 / M_PI, 1e-9) << g;
    // Penetration stays far below the clearance (issue: < 0.02 mm throughout).
    EXPECT_LT(m["max_penetration_mm"].get<double>(), 0.02) << g;
    const std::vector<std::int64_t> stage = t.Ints(g + "/stage");
    // The four ARIE stages, in order, each present.
    for (int s = 1; s <= 4; ++s) EXPECT_NE(std::find(stage.begin(), stage.end(), s), stage.end()) << g << " stage " << s;
    EXPECT_TRUE(std::is_sorted(stage.begin(), stage.end())) << g;
    // e = θ_seen − θd in stages 2–4 (high precision: θ_seen = θ; ci.json has stage-4
    // feedback), 0 in stage 1. In stage 4 the command is the PD part alone, on the insert gains,
    // while the peg is more than 1 mm down the bore: h_fb = −(K_fb e + D_fb ė) (G = I), else 0;
    // h_ff = 0.
    const Eigen::MatrixXd e = t.Matrix(g + "/e"), th = t.Matrix(g + "/theta"), td = t.Matrix(g + "/theta_d");
    const Eigen::MatrixXd h_fb = t.Matrix(g + "/h_fb"), h_ff4 = t.Matrix(g + "/h_ff");
    const Eigen::MatrixXd pose = t.Matrix(g + "/pose");
    int stage4_rows = 0, stage4_in_bore = 0;
    for (size_t i = 0; i < stage.size(); ++i) {
      const Eigen::Index r = static_cast<Eigen::Index>(i);
      if (stage[i] >= 2 && i + 1 == stage.size()) continue;  // the final state: it repeats the last call
      if (stage[i] >= 2)
        EXPECT_LT((e.row(r) - (th.row(r) - td.row(r))).cwiseAbs().maxCoeff(), 1e-15) << g << " row " << i;
      else
        EXPECT_EQ(e.row(r).cwiseAbs().maxCoeff(), 0.0) << g << " row " << i;
      if (stage[i] == 4) {
        ++stage4_rows;
        EXPECT_EQ(td.row(r).cwiseAbs().maxCoeff(), 0.0) << g << " row " << i;
        // The command of row i was chosen at row i's state (pose z of the hole frame).
        const bool in_bore = pose(r, 2) < -1e-3;
        stage4_in_bore += in_bore;
        if (in_bore)
          // ė = (e − e_prev)/T, one row per controller tick, continuing from stage 3.
          EXPECT_LT(PdResidual(h_fb, e, r, K4, D4, T), 1e-12) << g << " row " << i;
        else
          EXPECT_EQ(h_fb.row(r).cwiseAbs().maxCoeff(), 0.0) << g << " row " << i;
        EXPECT_EQ(h_ff4.row(r).cwiseAbs().maxCoeff(), 0.0) << g << " row " << i;
      }
    }
    EXPECT_GT(stage4_rows, 10) << g;
    EXPECT_GT(stage4_in_bore, 0) << g << ": the peg never entered the bore, the stage-4 law went untested";
    // Stage 4 ends at θd = 0 (Eq. 13–14 with θF = 0).
    EXPECT_EQ(td.bottomRows(1).cwiseAbs().maxCoeff(), 0.0) << g;
    // The first trial has no feed-forward (h_ff^1 = 0).
    if (k == 1) EXPECT_EQ(t.Matrix(g + "/h_ff").cwiseAbs().maxCoeff(), 0.0);
    else EXPECT_GT(t.Matrix(g + "/h_ff").cwiseAbs().maxCoeff(), 0.0) << g;
    // Excitations within [u_L, u_U].
    const Eigen::MatrixXd u = t.Matrix(g + "/u");
    EXPECT_GE(u.minCoeff(), 0.02 - 1e-15);
    EXPECT_LE(u.maxCoeff(), 1.0);
  }
}

// Without /gains/<feedback>/insert, stage 4 has no orientation control (the paper's stage 4):
// e = h = 0 there, and stages 1–3 of the first trial are those of the run with it (stage-4
// feedback cannot reach back into the learning window).
TEST_F(TrialsStage, WithoutInsertGainsStageFourHasNoOrientationControlAndStagesOneToThreeAreUnchanged) {
  const std::string exp = EditedCi(dir_->path(), "no_insert_fb.json", [](nlohmann::json& j) {
    for (const char* fb : {"high-precision", "low-precision"}) j["gains"][fb].erase("insert");
    j["ilc"]["trials"] = 1;
  });
  const auto r = Trials("high-precision", File("hp_no4.h5"), 1, exp);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  io::ArtefactReader with(File("hp.h5"), "trials"), without(File("hp_no4.h5"), "trials");
  const std::vector<std::int64_t> stage = without.Ints("/trials/0001/stage");
  ASSERT_EQ(stage, with.Ints("/trials/0001/stage"));
  int first4 = -1;
  for (size_t i = 0; i < stage.size(); ++i)
    if (stage[i] == 4 && first4 < 0) first4 = static_cast<int>(i);
  ASSERT_GT(first4, 0);
  for (const char* name : {"e", "h_fb", "h_ff"}) {
    const Eigen::MatrixXd a = without.Matrix(std::string("/trials/0001/") + name);
    EXPECT_EQ(a.bottomRows(a.rows() - first4).cwiseAbs().maxCoeff(), 0.0) << name;
  }
  // Every row before the first stage-4 tick: there the two commands part.
  for (const char* name : {"q", "pose", "theta_d", "e", "h_fb"}) {
    const Eigen::MatrixXd a = without.Matrix(std::string("/trials/0001/") + name),
                          b = with.Matrix(std::string("/trials/0001/") + name);
    EXPECT_EQ((a.topRows(first4) - b.topRows(first4)).cwiseAbs().maxCoeff(), 0.0) << name;
  }
  const Eigen::MatrixXd ua = without.Matrix("/trials/0001/u"), ub = with.Matrix("/trials/0001/u");  // muscles × ticks
  EXPECT_EQ((ua.leftCols(first4) - ub.leftCols(first4)).cwiseAbs().maxCoeff(), 0.0);
}

// /gains/<feedback>/insert/in_rotate_below_mm: a stage-3 tick whose peg is deeper than that
// takes the insert K_fb, D_fb, every other stage-3 tick the rotate ones, and the plan's θd
// is the same. The ci run goes 1.8–2.3 mm deep in stage 3, so a 1.5 mm depth reaches both
// branches; every row before the first deep stage-3 tick equals hp.h5's.
TEST_F(TrialsStage, DeepInTheBoreStageThreeTakesTheInsertGains) {
  constexpr double kDepth = 1.5e-3;  // [m]
  const std::string exp = EditedCi(dir_->path(), "rotate_in_bore.json", [&](nlohmann::json& j) {
    j["gains"]["high-precision"]["insert"]["in_rotate_below_mm"] = kDepth * 1e3;
    j["ilc"]["trials"] = 1;
  });
  const auto r = Trials("high-precision", File("hp_bore3.h5"), 1, exp);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json ci = nlohmann::json::parse(testing::Slurp(kCi));
  const nlohmann::json& g = ci["gains"]["high-precision"];
  const double K3 = g["rotate"]["K_fb"], D3 = g["rotate"]["D_fb"], K4 = g["insert"]["K_fb"], D4 = g["insert"]["D_fb"];
  ASSERT_NE(K3, K4);
  const double T = 1.0 / ci["controller"]["rate_hz"].get<double>();
  io::ArtefactReader t(File("hp_bore3.h5"), "trials"), ref(File("hp.h5"), "trials");
  const std::vector<std::int64_t> stage = t.Ints("/trials/0001/stage");
  const Eigen::MatrixXd e = t.Matrix("/trials/0001/e"), h_fb = t.Matrix("/trials/0001/h_fb");
  const Eigen::MatrixXd pose = t.Matrix("/trials/0001/pose");
  int deep = 0, shallow = 0, first_deep = -1;
  for (size_t i = 0; i + 1 < stage.size(); ++i) {
    if (stage[i] != 3) continue;
    const Eigen::Index k = static_cast<Eigen::Index>(i);
    const bool in_bore = pose(k, 2) < -kDepth;
    const double K = in_bore ? K4 : K3, D = in_bore ? D4 : D3;
    (in_bore ? deep : shallow)++;
    if (in_bore && first_deep < 0) first_deep = static_cast<int>(i);
    EXPECT_LT(PdResidual(h_fb, e, k, K, D, T), 1e-12) << "row " << i << (in_bore ? " (deep)" : " (shallow)");
  }
  EXPECT_GT(deep, 0) << "the peg never went " << kDepth * 1e3 << " mm deep in stage 3: the insert branch went untested";
  EXPECT_GT(shallow, 0);
  ASSERT_GT(first_deep, 0);
  const Eigen::MatrixXd td = t.Matrix("/trials/0001/theta_d"), td_ref = ref.Matrix("/trials/0001/theta_d");
  ASSERT_EQ(td.rows(), td_ref.rows());  // both trials ran to the end (stage 4 included)
  EXPECT_EQ((td - td_ref).cwiseAbs().maxCoeff(), 0.0);
  for (const char* name : {"q", "pose", "e", "h_fb"}) {
    const Eigen::MatrixXd a = t.Matrix(std::string("/trials/0001/") + name), b = ref.Matrix(std::string("/trials/0001/") + name);
    EXPECT_EQ((a.topRows(first_deep) - b.topRows(first_deep)).cwiseAbs().maxCoeff(), 0.0) << name;
  }
}

TEST_F(TrialsStage, SameSeedSameDatasetsAtOneAndTwoThreads) {
  const auto r = Trials("high-precision", File("hp_t2.h5"), 2);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ExpectSameDatasets(File("hp.h5"), File("hp_t2.h5"));
}

TEST_F(TrialsStage, DysfunctionalMusclesStayAtTheirMinimumFromStageTwoOn) {
  const auto r = Trials("dysfunction-2", File("d2.h5"), 1);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  io::ArtefactReader t(File("d2.h5"), "trials");
  const std::vector<std::string> names = t.Strings("/muscle_names"), off = t.Strings("/dysfunctional_muscles");
  ASSERT_EQ(off.size(), 2u);
  const Eigen::MatrixXd u = t.Matrix("/trials/0001/u");
  const std::vector<std::int64_t> stage = t.Ints("/trials/0001/stage");
  for (const std::string& m : off) {
    const Eigen::Index i = std::find(names.begin(), names.end(), m) - names.begin();
    for (size_t k = 0; k < stage.size(); ++k) {
      if (stage[k] < 2) continue;
      EXPECT_EQ(u(i, static_cast<Eigen::Index>(k)), 0.02) << m << " tick " << k;
    }
  }
}

TEST_F(TrialsStage, AKilledRunResumesToTheSameDatasets) {
  const std::string out = File("resumed.h5"), partial = out + ".partial";
  const std::string cmd = testing::ShellQuote(std::string(MSK_BIN_DIR) + "/msk-trials") + " --model " +
                          testing::ShellQuote(kModel) + " --experiment " + testing::ShellQuote(kCi) +
                          " --condition high-precision --in " + testing::ShellQuote(File("synergies.h5")) + " " +
                          testing::ShellQuote(File("activations.h5")) + " --out " + testing::ShellQuote(out) +
                          " --threads 1 --quiet >/dev/null 2>&1 & echo $! > " + testing::ShellQuote(File("pid"));
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  long pid = 0;
  for (int i = 0; i < 100 && pid == 0; ++i) {
    std::ifstream(File("pid")) >> pid;
    if (pid == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_GT(pid, 0);
  // Kill once the checkpoint holds the first trial (the sensitivity unit comes before it).
  bool killed = false;
  for (int i = 0; i < 6000 && !killed; ++i) {  // ≤ 60 s
    if (fs::exists(partial)) {
      try {
        const io::ArtefactTree p = io::LoadHdf5(partial);
        if (p.has_group("/trials/0001")) {
          killed = std::system(("kill -9 " + std::to_string(pid) + " 2>/dev/null").c_str()) == 0;
          break;
        }
      } catch (...) {  // being replaced right now: try again
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::system(("while kill -0 " + std::to_string(pid) + " 2>/dev/null; do sleep 0.01; done").c_str());
  ASSERT_TRUE(killed) << "the run finished before its first trial's checkpoint could be interrupted";
  EXPECT_FALSE(fs::exists(out)) << "a killed run must leave no artefact";
  const auto resumed = Trials("high-precision", out, 1);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming"), std::string::npos) << resumed.err;
  ExpectSameDatasets(File("hp.h5"), out);
}

TEST_F(TrialsStage, BadInputIsExit2NamingTheProblemWithoutOutput) {
  const std::string d = dir_->path();
  struct Case {
    std::string what, condition, experiment;
    std::vector<std::string> in;
    std::string expect;
  };
  const std::string other_synergy_rules = EditedCi(d, "other.json", [](nlohmann::json& j) { j["synergies"]["sparseness"] = 0.6; });
  const std::string unknown_muscle = EditedCi(d, "muscle.json", [](nlohmann::json& j) { j["dysfunction_sets"]["2"] = {"ECRB", "DELT1"}; });
  std::ofstream(d + "/garbage.h5") << "not an HDF5 file";
  const std::vector<Case> cases = {
      {"unknown condition", "dysfunction-9", kCi, {}, "dysfunction-9"},
      {"synergies from another experiment", "high-precision", other_synergy_rules, {}, "/synergies"},
      {"unknown muscle in a dysfunction set", "dysfunction-2", unknown_muscle, {}, "DELT1"},
      {"synergies missing", "high-precision", kCi, {File("activations.h5")}, "synergies.h5"},
      {"not an artefact", "high-precision", kCi, {File("synergies.h5"), d + "/garbage.h5"}, "garbage.h5"},
      {"a movements file instead", "high-precision", kCi, {File("synergies.h5"), File("movements.h5")}, "movements"},
  };
  for (const Case& c : cases) {
    const std::string out = d + "/bad.h5";
    const auto r = Trials(c.condition, out, 1, c.experiment, c.in);
    EXPECT_EQ(r.exit_code, 2) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.what << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.what;
    EXPECT_FALSE(fs::exists(out + ".partial")) << c.what;
  }
}

}  // namespace
}  // namespace msk
