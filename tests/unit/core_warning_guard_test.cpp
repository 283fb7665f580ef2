// The warning guard (tests/common/warning_guard.cpp) must fail a test that prints a warning:
// the planted tests below are disabled, and a test runs this very binary on each of them and
// expects it to fail with the guard's message, and a quiet one to pass.
#include <gtest/gtest.h>

#include <glog/logging.h>
#include <sys/wait.h>

#include <cstdio>
#include <iostream>
#include <string>

#include "tests/common/run_tool.h"
#include "tests/common/temp_dir.h"
#include "tests/common/warnings.h"

namespace msk {
namespace {

TEST(WarningGuard, DISABLED_PlantedStderrWarning) { std::fprintf(stderr, "Warning: planted by the test\n"); }
TEST(WarningGuard, DISABLED_PlantedIostreamWarning) { std::cerr << "WARNING something is off" << std::endl; }
TEST(WarningGuard, DISABLED_PlantedHdf5Stack) { std::fprintf(stderr, "HDF5-DIAG: Error detected in HDF5 (1.10.8)\n"); }
TEST(WarningGuard, DISABLED_PlantedGlogWarning) { LOG(WARNING) << "planted by the test"; }
TEST(WarningGuard, DISABLED_QuietStderr) { std::fprintf(stderr, "msk-cmc: resuming from checkpoint\n"); }

// Runs one disabled test of this binary; exit status and stdout.
testing::ToolResult RunPlanted(const std::string& name) {
  testing::TempDir dir;
  const std::string out = dir / "out", err = dir / "err";
  const std::string cmd = "/proc/" + std::to_string(::getpid()) + "/exe --gtest_also_run_disabled_tests " +
                          "--gtest_filter=WarningGuard.DISABLED_" + name + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  testing::ToolResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  r.out = testing::Slurp(out);
  r.err = testing::Slurp(err);
  return r;
}

TEST(WarningGuard, FailsATestThatPrintsOrLogsAWarning) {
  for (const char* name : {"PlantedStderrWarning", "PlantedIostreamWarning", "PlantedHdf5Stack"}) {
    const auto r = RunPlanted(name);
    EXPECT_NE(r.exit_code, 0) << name << ": " << r.out;
    EXPECT_NE(r.out.find("printed a warning on stderr"), std::string::npos) << name << ": " << r.out;
  }
  const auto glog = RunPlanted("PlantedGlogWarning");
  EXPECT_NE(glog.exit_code, 0) << glog.out;
  EXPECT_NE(glog.out.find("logged a glog warning"), std::string::npos) << glog.out;
}

TEST(WarningGuard, PassesATestWhoseStderrHoldsNoWarningAndKeepsItVisible) {
  const auto r = RunPlanted("QuietStderr");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.err.find("resuming from checkpoint"), std::string::npos) << r.err;
}

TEST(WarningLines, RecognisesTheLibrariesFormats) {
  EXPECT_TRUE(testing::IsWarningLine("Warning: Simbody says"));
  EXPECT_TRUE(testing::IsWarningLine("HDF5-DIAG: Error detected in HDF5 (1.10.8) thread 0:"));
  EXPECT_TRUE(testing::IsWarningLine("W1217 07:56:00.123456 1234 solver.cc:100] bad"));
  EXPECT_TRUE(testing::IsWarningLine("W20261217 07:56:00.123456 1234 solver.cc:100] bad"));
  EXPECT_FALSE(testing::IsWarningLine("Writing out/activations.h5"));
  EXPECT_FALSE(testing::IsWarningLine("W_C synergies"));
  EXPECT_FALSE(testing::IsWarningLine("msk-trials: resuming from checkpoint (2 of 3 trials)"));
}

}  // namespace
}  // namespace msk
