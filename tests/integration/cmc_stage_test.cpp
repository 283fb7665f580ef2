// msk-movements and msk-cmc as command-line stages: the pipeline on the ci experiment,
// determinism across --threads, kill + resume, and bad inputs (exit 2 or 3, no artefact).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>

#include <nlohmann/json.hpp>

#include "pipeline/io/artefact_reader.h"
#include "pipeline/io/hdf5_store.h"
#include "tests/common/ci_upstream.h"
#include "tests/common/run_tool.h"
#include "tests/common/same_datasets.h"
#include "tests/common/temp_dir.h"

namespace msk {
namespace {

namespace fs = std::filesystem;

using testing::kModel;
using testing::kCi;

// A copy of ci.json with `edit` applied, written into `dir`.
std::string EditedExperiment(const testing::TempDir& dir, const std::string& name,
                             const std::function<void(nlohmann::json&)>& edit) {
  std::ifstream in(kCi);
  nlohmann::json e = nlohmann::json::parse(in);
  edit(e);
  const std::string path = dir / name;
  std::ofstream(path) << e.dump(2);
  return path;
}

testing::ToolResult Movements(const testing::TempDir& dir, const std::string& experiment, const std::string& out,
                              const std::string& model = kModel) {
  return testing::RunTool("msk-movements", {"--model", model, "--experiment", experiment, "--out", out, "--quiet"},
                          dir.path());
}

testing::ToolResult Cmc(const testing::TempDir& dir, const std::string& experiment, const std::string& movements,
                        const std::string& out, int threads, const std::string& model = kModel) {
  return testing::RunTool("msk-cmc",
                          {"--model", model, "--experiment", experiment, "--in", movements, "--out", out,
                           "--threads", std::to_string(threads)},
                          dir.path());
}

using testing::ExpectSameDatasets;

// ctest runs every test in its own process, so the shared fixture only makes movements.h5
// (0.3 s); the one test that needs activations runs msk-cmc itself.
class CmcStage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    const auto m = Movements(*dir_, kCi, *dir_ / "movements.h5");
    ASSERT_EQ(m.exit_code, 0) << m.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static testing::TempDir* dir_;
};
testing::TempDir* CmcStage::dir_ = nullptr;

TEST_F(CmcStage, PipelineWritesValidArtefactsIndependentOfTheThreadCount) {
  const auto c1 = Cmc(*dir_, kCi, *dir_ / "movements.h5", *dir_ / "activations.h5", 1);
  ASSERT_EQ(c1.exit_code, 0) << c1.err;
  for (const char* f : {"movements.h5", "activations.h5"}) {
    const auto v = testing::RunTool("msk-inspect", {"--validate", *dir_ / f}, dir_->path());
    EXPECT_EQ(v.exit_code, 0) << f << ": " << v.err;
  }
  const io::ArtefactReader a(*dir_ / "activations.h5", "activations");
  a.RequireInput("model", kModel);
  for (const char* m : {"approach", "theta_x", "theta_y"}) {
    const std::string g = std::string("/movements/") + m;
    const Eigen::MatrixXd A = a.Matrix(g + "/A");
    EXPECT_EQ(A.rows(), 16);
    EXPECT_GE(A.minCoeff(), 0.01);
    EXPECT_LE(A.maxCoeff(), 1.0);
    const nlohmann::json s = a.JsonAttribute(g, "summary");
    EXPECT_EQ(s["termination"], "CONVERGENCE") << s["message"];
    EXPECT_EQ(s["contact_samples"], 0) << m;  // the prescribed movements never touch the hole
    EXPECT_EQ(s["solver"]["nonconverged_windows"], 0) << m;
  }
  // Same datasets, bit for bit, with two threads.
  const auto c2 = Cmc(*dir_, kCi, *dir_ / "movements.h5", *dir_ / "activations_t2.h5", 2);
  ASSERT_EQ(c2.exit_code, 0) << c2.err;
  ExpectSameDatasets(*dir_ / "activations.h5", *dir_ / "activations_t2.h5");
}

TEST_F(CmcStage, AKilledRunResumesFromItsCheckpointToTheSameResult) {
  // The longer paper movements (≈ 2 s of work on one thread) leave time to kill the run
  // after its first checkpoint.
  testing::TempDir dir;
  const std::string paper = std::string(MSK_SOURCE_DIR) + "/datasets/experiments/paper.json";
  ASSERT_EQ(Movements(dir, paper, dir / "movements.h5").exit_code, 0);
  const std::string out = dir / "activations.h5", partial = out + ".partial";
  const std::string cmd = testing::ShellQuote(std::string(MSK_BIN_DIR) + "/msk-cmc") + " --model " +
                          testing::ShellQuote(kModel) + " --experiment " + testing::ShellQuote(paper) + " --in " +
                          testing::ShellQuote(dir / "movements.h5") + " --out " + testing::ShellQuote(out) +
                          " --threads 1 --quiet >/dev/null 2>&1 & echo $! > " + testing::ShellQuote(dir / "pid");
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  long pid = 0;
  for (int i = 0; i < 100 && pid == 0; ++i) {
    std::ifstream(dir / "pid") >> pid;
    if (pid == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_GT(pid, 0);
  bool killed = false;
  for (int i = 0; i < 3000 && !killed; ++i) {  // ≤ 30 s
    if (fs::exists(partial)) {
      killed = std::system(("kill -9 " + std::to_string(pid) + " 2>/dev/null").c_str()) == 0;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::system(("while kill -0 " + std::to_string(pid) + " 2>/dev/null; do sleep 0.01; done").c_str());
  ASSERT_TRUE(killed) << "the run finished before its first checkpoint could be interrupted";
  EXPECT_FALSE(fs::exists(out)) << "a killed run must leave no artefact";
  ASSERT_TRUE(fs::exists(partial));
  const auto resumed = testing::RunTool("msk-cmc",
                                        {"--model", kModel, "--experiment", paper, "--in", dir / "movements.h5",
                                         "--out", out, "--threads", "1"},
                                        dir.path());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("from checkpoint"), std::string::npos) << resumed.err;
  EXPECT_FALSE(fs::exists(partial));
  const auto fresh = Cmc(dir, paper, dir / "movements.h5", dir / "fresh.h5", 1);
  ASSERT_EQ(fresh.exit_code, 0) << fresh.err;
  ExpectSameDatasets(out, dir / "fresh.h5");
}

TEST_F(CmcStage, MovementsFromAnotherModelAreRefused) {
  testing::TempDir dir;
  std::ifstream in(kModel);
  nlohmann::json m = nlohmann::json::parse(in);
  m["description"] = std::string(m["description"]) + " (copy)";
  const std::string other = dir / "other_model.json";
  std::ofstream(other) << m.dump(1);
  const auto r = Cmc(dir, kCi, *dir_ / "movements.h5", dir / "activations.h5", 1, other);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("model"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "activations.h5"));
}

TEST_F(CmcStage, NanTargetsAreRefused) {
  testing::TempDir dir;
  io::ArtefactTree t = io::LoadHdf5(*dir_ / "movements.h5");
  io::Dataset q = *t.find("/movements/theta_x/q_d");
  q.f64[7] = std::numeric_limits<double>::quiet_NaN();
  t.put("/movements/theta_x/q_d", q);
  io::SaveHdf5(t, dir / "nan_movements.h5");
  const auto r = Cmc(dir, kCi, dir / "nan_movements.h5", dir / "activations.h5", 1);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("/movements/theta_x/q_d"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "activations.h5"));
}

TEST_F(CmcStage, UnreachableInitialStateIsExit3WithoutArtefact) {
  testing::TempDir dir;
  const std::string e = EditedExperiment(dir, "far.json", [](nlohmann::json& j) {
    j["initial_state"]["position_mm"] = {-22.9, 35.8, 900.0};  // almost a metre above the hole
  });
  const auto r = Movements(dir, e, dir / "movements.h5");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("not reached"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "movements.h5"));
}

TEST_F(CmcStage, InfeasibleWindowIsExit3WithoutArtefact) {
  // Basic movements of 10° in 0.1 s ask wrist accelerations the muscles cannot produce.
  testing::TempDir dir;
  const std::string e = EditedExperiment(dir, "fast.json", [](nlohmann::json& j) {
    j["movements"]["theta_x"]["duration_s"] = 0.1;
    j["movements"]["theta_y"]["duration_s"] = 0.1;
    j["cmc"]["basic_movements_locked"] = nlohmann::json::array();  // the muscles hold every joint
  });
  ASSERT_EQ(Movements(dir, e, dir / "movements.h5").exit_code, 0);
  const auto r = Cmc(dir, e, dir / "movements.h5", dir / "activations.h5", 1);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("infeasible window"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "activations.h5"));
}

}  // namespace
}  // namespace msk
