// msk-model end to end: JSON on stdout, exit codes (DESIGN.md §5).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "pipeline/model/arm_integrator.h"

namespace {

int RunTool(const std::string& args, std::string* out) {
  const std::string cmd = std::string(MSK_BIN_DIR) + "/msk-model " + args + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  out->clear();
  while (size_t n = fread(buf, 1, sizeof buf, p)) out->append(buf, n);
  const int status = pclose(p);
  return WEXITSTATUS(status);
}

TEST(MskModel, MomentArmsVirtualWorkMatchesFiniteDifferences) {
  std::string out;
  ASSERT_EQ(RunTool("moment-arms --q-deg -30,90,20,5,-15", &out), 0);
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["muscles"].size(), 16u);
  EXPECT_LT(j["max_abs_difference"].get<double>(), 1e-6);
  EXPECT_NEAR(j["q_deg"][1].get<double>(), 90.0, 1e-9);
}

TEST(MskModel, SimulateReportsRealTimeFactor) {
  std::string out;
  ASSERT_EQ(RunTool("simulate --duration 0.05 --settle 0 --excitation 0.1", &out), 0);
  const auto j = nlohmann::json::parse(out);
  EXPECT_NEAR(j["simulated_time_s"].get<double>(), 0.05, 1e-12);
  EXPECT_EQ(j["settle"]["simulated_time_s"].get<double>(), 0.0);
  EXPECT_GT(j["real_time_factor"].get<double>(), 0.0);
  EXPECT_LT(j["max_penetration_mm"].get<double>(), 0.15);
  // The default integrator is the library's (IntegratorOptions{}), not a CLI choice.
  EXPECT_EQ(j["integrator"].get<std::string>(), msk::ToString(msk::IntegratorOptions{}.method));
  EXPECT_EQ(j["esdirk_order"].get<int>(), msk::IntegratorOptions{}.esdirk_order);
}

// The settle interval is simulated but not timed, and the timed run continues from
// its end state: settle 0.03 s + 0.02 s timed ends where 0.05 s timed ends, to the
// integrator's accuracy (the restart changes the steps: 0.004 µm measured; 0.1 µm asked),
// where a restart from the initial state would be tens of µm off.
TEST(MskModel, SimulateSettleContinuesTheSameTrajectory) {
  std::string a, b;
  ASSERT_EQ(RunTool("simulate --duration 0.05 --settle 0 --excitation 0.1", &a), 0);
  ASSERT_EQ(RunTool("simulate --duration 0.02 --settle 0.03 --excitation 0.1", &b), 0);
  const auto ja = nlohmann::json::parse(a), jb = nlohmann::json::parse(b);
  EXPECT_NEAR(jb["settle"]["simulated_time_s"].get<double>(), 0.03, 1e-12);
  EXPECT_NEAR(jb["simulated_time_s"].get<double>(), 0.02, 1e-12);
  // The impact happens in the settle part: its penetration is reported there and
  // in the run's maximum.
  EXPECT_GT(jb["settle"]["steps"].get<int>(), 0);
  EXPECT_GT(jb["settle"]["max_penetration_mm"].get<double>(), 0.0);
  EXPECT_GE(jb["max_penetration_mm"].get<double>(), jb["settle"]["max_penetration_mm"].get<double>());
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(ja["final_peg_position_mm"][k].get<double>(), jb["final_peg_position_mm"][k].get<double>(), 1e-4);
}

TEST(MskModel, BadInputExitsWithTwo) {
  std::string out;
  EXPECT_EQ(RunTool("moment-arms --q-deg 1,2,3", &out), 2);
  EXPECT_EQ(RunTool("--model /nonexistent.json moment-arms", &out), 2);
  EXPECT_EQ(RunTool("simulate --excitation 2", &out), 2);
  EXPECT_EQ(RunTool("simulate --settle -1", &out), 2);
  EXPECT_EQ(RunTool("simulate --esdirk-order 5", &out), 2);
  EXPECT_EQ(RunTool("simulate --accuracy 0", &out), 2);
  EXPECT_EQ(RunTool("simulate --integrator euler", &out), 2);
  EXPECT_EQ(RunTool("simulate --settle 0.015", &out), 2);   // not a whole number of 10 ms ticks
  EXPECT_EQ(RunTool("simulate --duration 0.001", &out), 2);  // less than one tick
}

}  // namespace
