// Determinism across --threads (docs/design.md §5: "results do not depend on it") for the
// stages whose own tests do not check it: msk-movements (its IK runs on one thread, but the
// flag is accepted) and msk-report (--threads gnuplot processes at once). msk-cmc, msk-synergies,
// msk-trials and msk-sweep are checked in their own tests (cmc_stage_test, synergies_stage_test,
// trials_stage_test, sweep_stage_test).
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "tests/common/ci_upstream.h"
#include "tests/common/run_tool.h"
#include "tests/common/same_datasets.h"
#include "tests/common/temp_dir.h"
#include "tests/integration/report_fixture.h"

namespace msk {
namespace {

namespace fs = std::filesystem;

TEST(StageThreads, MovementsSameDatasetsAtOneAndTwoThreads) {
  testing::TempDir dir;
  for (const char* threads : {"1", "2"}) {
    const auto r = testing::RunTool("msk-movements", {"--model", testing::CiModel(), "--experiment", testing::CiExperiment(),
                                                      "--threads", threads, "--quiet", "--out", dir / (std::string(threads) + ".h5")},
                                    dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  testing::ExpectSameDatasets(dir / "1.h5", dir / "2.h5");
}

// summary.json without the wall times it records (/timing_s, the wall time per stage, and any
// *wall_time* key): the only part that may differ.
nlohmann::json WithoutWallTimes(nlohmann::json j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      if (it.key() == "timing_s" || it.key().find("wall_time") != std::string::npos) {
        it = j.erase(it);
      } else {
        *it = WithoutWallTimes(*it);
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& e : j) e = WithoutWallTimes(e);
  }
  return j;
}

TEST(StageThreads, ReportSameFiguresAndSummaryAtOneAndTwoThreads) {
  testing::TempDir dir;
  const auto in = testing::report::WriteInputs(dir, {"high-precision", "dysfunction-2"});
  for (const char* threads : {"1", "2"}) {
    std::vector<std::string> args = {"--experiment", testing::report::kPaper, "--out", dir / threads, "--quiet",
                                     "--threads", threads, "--in"};
    args.insert(args.end(), in.begin(), in.end());
    const auto r = testing::RunTool("msk-report", args, dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  int figures = 0;
  for (const auto& f : fs::directory_iterator(dir / "1/figures")) {
    const fs::path other = fs::path(dir / "2/figures") / f.path().filename();
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_EQ(testing::Slurp(f.path().string()), testing::Slurp(other.string())) << f.path().filename();
    ++figures;
  }
  EXPECT_GT(figures, 0);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "2/figures"), fs::directory_iterator{}), figures);
  EXPECT_EQ(testing::Slurp(dir / "1/key_table.txt"), testing::Slurp(dir / "2/key_table.txt"));
  const auto summary = [&](const char* threads) {
    return WithoutWallTimes(nlohmann::json::parse(testing::Slurp(dir / (std::string(threads) + "/summary.json"))));
  };
  EXPECT_EQ(summary("1"), summary("2"));
}

}  // namespace
}  // namespace msk
