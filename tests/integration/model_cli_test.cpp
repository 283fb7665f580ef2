// msk-model end to end: JSON on stdout, exit codes (DESIGN.md §5).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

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
  ASSERT_EQ(RunTool("simulate --duration 0.05 --excitation 0.1", &out), 0);
  const auto j = nlohmann::json::parse(out);
  EXPECT_NEAR(j["simulated_time_s"].get<double>(), 0.05, 1e-12);
  EXPECT_GT(j["real_time_factor"].get<double>(), 0.0);
  EXPECT_LT(j["max_penetration_mm"].get<double>(), 0.15);
}

TEST(MskModel, BadInputExitsWithTwo) {
  std::string out;
  EXPECT_EQ(RunTool("moment-arms --q-deg 1,2,3", &out), 2);
  EXPECT_EQ(RunTool("--model /nonexistent.json moment-arms", &out), 2);
  EXPECT_EQ(RunTool("simulate --excitation 2", &out), 2);
}

}  // namespace
