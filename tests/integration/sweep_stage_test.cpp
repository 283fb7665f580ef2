// msk-sweep as a command-line stage on ci.json's small sweep (the shipped start, 5 lattice
// points, one random set of 8 dysfunctional muscles): the artefact, the shipped start
// reproducing msk-trials' final trial, determinism (--threads 1 and 2), shards + merge equal
// to the unsharded run with a killed shard resumed, bad inputs (exit 2 naming the file and
// field, no output), and the same sweep as a Slurm job array on a single-node cluster
// started here (or a printed skip when Slurm cannot start).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "pipeline/core/units.h"
#include "pipeline/io/artefact_reader.h"
#include "tests/common/ci_upstream.h"
#include "tests/common/edited_experiment.h"
#include "tests/common/kill_at_checkpoint.h"
#include "tests/common/run_tool.h"
#include "tests/common/same_datasets.h"
#include "tests/common/temp_dir.h"

namespace msk {
namespace {

namespace fs = std::filesystem;
using testing::ExpectSameDatasets;
using testing::ShellQuote;

using testing::kModel;
using testing::kCi;
const std::string kSlurm = std::string(MSK_SOURCE_DIR) + "/runners/slurm";

class SweepStage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir;
    const std::string d = dir_->path();
    testing::RunUpstreamStages(kModel, kCi, d);
    if (HasFatalFailure()) return;
    auto tr = testing::RunTool("msk-trials", {"--model", kModel, "--experiment", kCi, "--condition", "high-precision",
                                              "--in", File("synergies.h5"), File("activations.h5"), "--out",
                                              File("high-precision.h5"), "--quiet"}, d);
    ASSERT_EQ(tr.exit_code, 0) << tr.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string File(const std::string& name) { return dir_->path() + "/" + name; }
  // --model, --experiment and --in of a run.
  static std::vector<std::string> Inputs(const std::string& experiment = kCi, std::vector<std::string> in = {}) {
    if (in.empty()) in = {File("synergies.h5"), File("high-precision.h5")};
    std::vector<std::string> a = {"--model", kModel, "--experiment", experiment, "--in"};
    a.insert(a.end(), in.begin(), in.end());
    return a;
  }
  static std::vector<std::string> Args(const std::string& out, const std::vector<std::string>& extra = {},
                                       const std::string& experiment = kCi, std::vector<std::string> in = {}) {
    std::vector<std::string> a = Inputs(experiment, std::move(in));
    a.push_back("--out");
    a.push_back(out);
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  static testing::ToolResult Sweep(const std::vector<std::string>& args) {
    return testing::RunTool("msk-sweep", args, dir_->path());
  }
  // The unsharded run at two threads, made once per process.
  static const std::string& Unsharded() {
    static const std::string out = [] {
      const std::string path = File("sweep.h5");
      const auto r = Sweep(Args(path, {"--threads", "2", "--quiet"}));
      EXPECT_EQ(r.exit_code, 0) << r.err;
      return path;
    }();
    return out;
  }
  static testing::TempDir* dir_;
};
testing::TempDir* SweepStage::dir_ = nullptr;

TEST_F(SweepStage, WritesEveryPointAndTheShippedStartReproducesTheTrialsFinalTrial) {
  const std::string& out = Unsharded();
  const auto v = testing::RunTool("msk-inspect", {"--validate", out}, dir_->path());
  EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
  const io::ArtefactReader s(out, "sweep");
  const std::vector<std::int64_t> part = s.Ints("/grid/part"), inside = s.Ints("/grid/inside_mouth");
  // ci.json: the shipped start, the 40 mm lattice within 37.65 + 5 mm (the centre inside,
  // four points 40 mm out) and one set of 8 dysfunctional muscles.
  ASSERT_EQ(part, (std::vector<std::int64_t>{0, 1, 1, 1, 1, 1, 2}));
  EXPECT_EQ(inside, (std::vector<std::int64_t>{1, 0, 0, 1, 0, 0, 1}));
  EXPECT_EQ(s.Instances("/points").size(), part.size());
  EXPECT_EQ(s.Matrix("/grid/dysfunctional").row(6).sum(), 8.0);
  EXPECT_EQ(s.Matrix("/grid/dysfunctional").topRows(6).sum(), 0.0);
  for (const std::string& p : s.Instances("/points")) {
    const std::string status = s.Strings("/points/" + p + "/status").at(0);
    EXPECT_NE(status, "approach-failed") << p;
    if (status == "completed") {
      EXPECT_TRUE(std::isfinite(s.Vector("/points/" + p + "/insertion_depth")[0])) << p;
    }
  }
  // The learned controller from the shipped start is msk-trials' final trial, replayed: the
  // approach re-solved by the sweep (IK, CMC) is the shipped one, bit for bit.
  // Compared with the final trial's metrics in their own units, each sweep value converted by
  // the product msk-trials used to make them: /learning_curve is rebuilt from those mm and deg
  // (a resumed run has only them), and mm -> m is not exact in the last bit.
  const io::ArtefactReader t(File("high-precision.h5"), "trials");
  const Eigen::Index last = t.Vector("/learning_curve/insertion_depth").size() - 1;
  const std::vector<std::string> trials = t.Instances("/trials");
  const nlohmann::json m = t.JsonAttribute("/trials/" + trials.back(), "metrics");
  EXPECT_EQ(s.Vector("/points/000000/insertion_depth")[0] * 1e3, m.at("insertion_depth_mm").get<double>());
  EXPECT_EQ(s.Vector("/points/000000/orientation_error")[0] * kDegPerRad,
            m.at("mean_orientation_error_deg").get<double>());
  EXPECT_EQ(s.Vector("/points/000000/max_penetration")[0] * 1e3, m.at("max_penetration_mm").get<double>());
  EXPECT_EQ(s.Ints("/points/000000/success")[0], t.Ints("/learning_curve/success")[last]);
  // The final pose itself, bit for bit.
  const Eigen::MatrixXd pose = t.Matrix("/trials/" + trials.back() + "/pose");
  EXPECT_EQ(Eigen::VectorXd(s.Vector("/points/000000/final_pose")), Eigen::VectorXd(pose.row(pose.rows() - 1).transpose()));
  EXPECT_EQ(s.Vector("/points/000000/start_q"), t.Vector("/initial_q"));

  // The report's sweep section: one map (one feedback kind, tilt and direction), the
  // robustness figure, and the claims table with what this sweep measured.
  const auto rep = testing::RunTool("msk-report", {"--model", kModel, "--experiment", kCi, "--in", File("movements.h5"),
                                                   File("activations.h5"), File("synergies.h5"), File("high-precision.h5"),
                                                   out, "--out", File("report"), "--quiet"}, dir_->path());
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  const std::string page = testing::Slurp(File("report/index.html"));
  EXPECT_NE(page.find("<section id=\"sweep\">"), std::string::npos);
  EXPECT_NE(page.find("figures/sweep_map_0.svg"), std::string::npos);
  EXPECT_EQ(page.find("figures/sweep_map_1.svg"), std::string::npos);
  EXPECT_NE(page.find("figures/sweep_robustness.svg"), std::string::npos);
  const std::string claims = testing::Slurp(File("report/sweep_table.txt"));
  int in_n = 0, in_ok = 0, out_n = 0, out_ok = 0;  // reached starts of the grid, inside / outside the mouth
  for (int i = 1; i <= 5; ++i) {
    const std::string g = "/points/00000" + std::to_string(i);
    const std::string status = s.Strings(g + "/status").at(0);
    if (status == "start-unreachable" || status == "approach-failed") continue;
    (inside[static_cast<size_t>(i)] ? in_n : out_n) += 1;
    (inside[static_cast<size_t>(i)] ? in_ok : out_ok) += static_cast<int>(s.Ints(g + "/success").back());
  }
  EXPECT_NE(claims.find("inside: " + std::to_string(in_ok) + "/" + std::to_string(in_n) + " inserted; outside: " +
                        std::to_string(out_ok) + "/" + std::to_string(out_n)),
            std::string::npos) << claims;
  EXPECT_NE(claims.find("inserts with 8 dysfunctional muscles"), std::string::npos) << claims;

  // summary.json carries the same: its counts are recounted here from the points.
  const nlohmann::json summary = nlohmann::json::parse(testing::Slurp(File("report/summary.json")));
  ASSERT_TRUE(summary.contains("sweep")) << summary.dump(2);
  int reached = 0, inserted = 0;
  for (const std::string& p : s.Instances("/points")) {
    const std::string status = s.Strings("/points/" + p + "/status").at(0);
    reached += status != "start-unreachable" && status != "approach-failed";
    inserted += static_cast<int>(s.Ints("/points/" + p + "/success").back());
  }
  EXPECT_EQ(summary["sweep"]["points"], part.size());
  EXPECT_EQ(summary["sweep"]["reached"], reached);
  EXPECT_EQ(summary["sweep"]["inserted"], inserted);
  ASSERT_EQ(summary["sweep"]["claims"].size(), 2u);  // one feedback kind, one k
  EXPECT_NE(summary["sweep"]["claims"][0]["msk"].get<std::string>().find("inside: " + std::to_string(in_ok) + "/"),
            std::string::npos);
  EXPECT_NE(claims.find(summary["sweep"]["claims"][1]["msk"].get<std::string>()), std::string::npos);
}

TEST_F(SweepStage, SameDatasetsAtOneThread) {
  const std::string one = File("one-thread.h5");
  const auto r = Sweep(Args(one, {"--threads", "1", "--quiet"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ExpectSameDatasets(Unsharded(), one);
}

TEST_F(SweepStage, ShardsWithAKilledOneResumedMergeToTheUnshardedDatasets) {
  const std::string s0 = File("shard-0-of-2.h5"), s1 = File("shard-1-of-2.h5");
  std::string cmd = ShellQuote(std::string(MSK_BIN_DIR) + "/msk-sweep");
  for (const std::string& a : Args(s0, {"--shard", "0/2", "--threads", "1", "--quiet"})) cmd += " " + ShellQuote(a);
  ASSERT_TRUE(testing::KillWhenCheckpointHolds(cmd, s0 + ".partial", "/points/000000", File("pid")))
      << "the shard finished before its first point's checkpoint could be interrupted";
  EXPECT_FALSE(fs::exists(s0)) << "a killed run must leave no artefact";
  const auto resumed = Sweep(Args(s0, {"--shard", "0/2", "--threads", "1"}));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming"), std::string::npos) << resumed.err;
  const auto other = Sweep(Args(s1, {"--shard", "1/2", "--threads", "1", "--quiet"}));
  ASSERT_EQ(other.exit_code, 0) << other.err;
  const io::ArtefactReader shard(s1, "sweep");
  EXPECT_EQ(shard.Instances("/points"), (std::vector<std::string>{"000001", "000003", "000005"}));

  const std::string merged = File("merged.h5");
  const auto m = testing::RunTool("msk-sweep", {"merge", "--in", s1, s0, "--out", merged, "--quiet"}, dir_->path());
  ASSERT_EQ(m.exit_code, 0) << m.err;
  ExpectSameDatasets(Unsharded(), merged);
  EXPECT_EQ(io::ArtefactReader(merged, "sweep").config(), io::ArtefactReader(Unsharded(), "sweep").config());

  // Merges that must be refused: a shard missing, one given twice, shards of different splits.
  struct Case {
    std::string what;
    std::vector<std::string> in;
    std::string expect;
  };
  for (const Case& c : std::vector<Case>{{"a shard missing", {s0}, "shard 1/2 is missing"},
                                         {"a shard twice", {s0, s0, s1}, "twice"},
                                         {"another split", {s0, Unsharded()}, "/@shard"},
                                         {"a merged file", {merged}, "/@shard"}}) {
    std::vector<std::string> args = {"merge", "--in"};
    args.insert(args.end(), c.in.begin(), c.in.end());
    for (const char* a : {"--out", "", "--quiet"}) args.push_back(a);
    args[args.size() - 2] = File("bad-merge.h5");
    const auto r = testing::RunTool("msk-sweep", args, dir_->path());
    EXPECT_EQ(r.exit_code, 2) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.what << ": " << r.err;
    EXPECT_FALSE(fs::exists(File("bad-merge.h5"))) << c.what;
  }
}


TEST_F(SweepStage, BadInputIsExit2NamingTheProblemWithoutOutput) {
  const std::string d = dir_->path();
  struct Case {
    std::string what;
    std::vector<std::string> args;
    std::string expect;
  };
  const std::string out = d + "/bad.h5";
  const std::string unknown = testing::EditedExperiment(kCi, d, "unknown.json", [](nlohmann::json& j) { j["sweep"]["start_grid"]["tilts"] = {1}; });
  const std::string range = testing::EditedExperiment(kCi, d, "range.json", [](nlohmann::json& j) { j["sweep"]["start_grid"]["tilt_deg"] = {50.0}; });
  const std::string none = testing::EditedExperiment(kCi, d, "none.json", [](nlohmann::json& j) { j.erase("sweep"); });
  const std::string too_many = testing::EditedExperiment(kCi, d, "many.json", [](nlohmann::json& j) {
    j["sweep"]["robustness"]["dysfunctional_counts"] = {15};
    j["sweep"]["robustness"]["sets_per_count"] = 17;
  });
  const std::string low = testing::EditedExperiment(kCi, d, "low.json", [](nlohmann::json& j) { j["sweep"]["start_grid"]["feedback"] = {"low-precision"}; });
  std::ofstream(d + "/garbage.h5") << "not an HDF5 file";
  const std::vector<Case> cases = {
      {"unknown key", Args(out, {}, unknown), "tilts"},
      {"tilt out of range", Args(out, {}, range), "tilt_deg"},
      {"no sweep section", Args(out, {}, none), "/sweep"},
      {"more sets than exist", Args(out, {}, too_many), "sets_per_count"},
      {"shard index out of range", Args(out, {"--shard", "2/2"}), "--shard"},
      {"shard not i/N", Args(out, {"--shard", "a/b"}), "--shard"},
      {"zero shards", Args(out, {"--shard", "0/0"}), "--shard"},
      {"more shards than points", Args(out, {"--shard", "0/8"}), "--shard"},
      {"learned trials missing", Args(out, {}, kCi, {File("synergies.h5")}), "high-precision"},
      {"trials of another feedback", Args(out, {}, low), "low-precision"},
      {"synergies missing", Args(out, {}, kCi, {File("high-precision.h5")}), "synergies.h5"},
      {"corrupt file", Args(out, {}, kCi, {File("synergies.h5"), File("high-precision.h5"), d + "/garbage.h5"}), "garbage.h5"},
      {"wrong kind", Args(out, {}, kCi, {File("synergies.h5"), File("high-precision.h5"), File("movements.h5")}), "movements"},
  };
  for (const Case& c : cases) {
    const auto r = Sweep(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.what << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.what;
    EXPECT_FALSE(fs::exists(out + ".partial")) << c.what;
  }
}

// A single-node Slurm on this machine (runners/slurm/local_cluster.sh: munged, slurmctld,
// slurmd with a generated slurm.conf), the sweep submitted as a 4-task job array plus a
// dependent merge job (runners/slurm/submit_sweep.sh), the merged file compared with the
// local unsharded run; the daemons it started are stopped by their pids.
TEST_F(SweepStage, SlurmJobArrayMergesToTheLocalUnshardedRun) {
  const std::string cluster = File("slurm");
  const auto started = std::chrono::steady_clock::now();
  const std::string start = ShellQuote(kSlurm + "/local_cluster.sh") + " start " + ShellQuote(cluster) + " > " +
                            ShellQuote(File("cluster.out")) + " 2> " + ShellQuote(File("cluster.err"));
  if (std::system(start.c_str()) != 0) {
    // Printed, and reported as skipped by ctest (gtest_discover_tests sets SKIP_REGULAR_EXPRESSION): never a silent pass.
    GTEST_SKIP() << "Slurm could not start on this machine: " << testing::Slurp(File("cluster.err"));
  }
  struct Stop {
    std::string cluster;
    ~Stop() { std::system((ShellQuote(kSlurm + "/local_cluster.sh") + " stop " + ShellQuote(cluster)).c_str()); }
  } stop{cluster};
  const std::string merged = File("slurm-out/sweep.h5");
  std::string cmd = "SLURM_CONF=" + ShellQuote(cluster + "/slurm.conf") + " " + ShellQuote(kSlurm + "/submit_sweep.sh") +
                    " --shards 4 --wait --bin " + ShellQuote(std::string(MSK_BIN_DIR) + "/msk-sweep") + " --out " +
                    ShellQuote(merged) + " --";
  for (const std::string& a : Inputs()) cmd += " " + ShellQuote(a);  // submit_sweep.sh adds --out, --shard
  cmd += " > " + ShellQuote(File("submit.out")) + " 2>&1";
  const int submitted = std::system(cmd.c_str());
  ASSERT_EQ(submitted, 0) << testing::Slurp(File("submit.out")) << testing::Slurp(File("slurm-out/logs/merge.log"));
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(fs::exists(File("slurm-out/sweep.shard-" + std::to_string(i) + "-of-4.h5")));
  ExpectSameDatasets(Unsharded(), merged);
  std::cout << "[ slurm    ] 4-shard job array + merge, with cluster start: "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() << " s\n";
}

}  // namespace
}  // namespace msk
