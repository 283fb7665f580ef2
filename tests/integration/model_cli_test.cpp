// msk-model end to end: JSON on stdout, exit codes (docs/design.md §5).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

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

// Issue 11: moment-arms --sweep writes the curves (JSON and CSV), sample for
// sample the moment arms that a single moment-arms call gives at that posture.
TEST(MskModel, MomentArmSweepWritesTheCurves) {
  std::string out;
  ASSERT_EQ(RunTool("moment-arms --sweep elbow_flexion:0:130:10 --q-deg -43,35,28,-3,50", &out), 0);
  const auto j = nlohmann::json::parse(out);
  ASSERT_EQ(j["q_deg"].size(), 14u);
  EXPECT_DOUBLE_EQ(j["q_deg"][3].get<double>(), 30.0);
  EXPECT_EQ(j["sweep"]["coordinate"], "elbow_flexion");
  EXPECT_DOUBLE_EQ(j["base_q_deg"][2].get<double>(), 28.0);
  ASSERT_EQ(j["muscles"].size(), 16u);
  for (const auto& [name, m] : j["muscles"].items()) {
    EXPECT_EQ(m["length_m"].size(), 14u) << name;
    ASSERT_EQ(m["moment_arm_m"].size(), 5u) << name;
    for (const auto& [c, curve] : m["moment_arm_m"].items()) EXPECT_EQ(curve.size(), 14u) << name << " " << c;
  }
  // The jump measure reported is the largest step of the curves.
  double worst = 0;
  for (const auto& [name, m] : j["muscles"].items())
    for (const auto& [c, curve] : m["moment_arm_m"].items())
      for (size_t k = 0; k + 1 < curve.size(); ++k)
        worst = std::max(worst, std::abs(curve[k + 1].get<double>() - curve[k].get<double>()));
  EXPECT_DOUBLE_EQ(j["max_step_change_m"].get<double>(), worst);
  // Sample 3 (30°) is the single-posture answer.
  std::string one;
  ASSERT_EQ(RunTool("moment-arms --q-deg -43,30,28,-3,50", &one), 0);
  const auto s = nlohmann::json::parse(one);
  const std::vector<std::string> coords = {"shoulder_rot", "elbow_flexion", "pro_sup", "deviation", "flexion"};
  for (const auto& m : s["muscles"]) {
    const auto& curves = j["muscles"][m["name"].get<std::string>()]["moment_arm_m"];
    for (int c = 0; c < 5; ++c)
      EXPECT_NEAR(curves[coords[c]][3].get<double>(), m["virtual_work"][c].get<double>(), 1e-12) << m["name"];
  }
  // CSV: a header and one row per sample and muscle, the same numbers.
  std::string csv;
  ASSERT_EQ(RunTool("moment-arms --sweep elbow_flexion:0:130:10 --q-deg -43,35,28,-3,50 --format csv", &csv), 0);
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line,
            "elbow_flexion_deg,muscle,length_m,r_shoulder_rot_m,r_elbow_flexion_m,r_pro_sup_m,r_deviation_m,r_flexion_m");
  int rows = 0, checked = 0;
  while (std::getline(lines, line)) {
    ++rows;
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) f.push_back(cell);
    ASSERT_EQ(f.size(), 8u) << line;
    const auto& m = j["muscles"][f[1]];
    const int k = static_cast<int>(std::lround(std::stod(f[0]) / 10));
    EXPECT_NEAR(std::stod(f[2]), m["length_m"][k].get<double>(), 1e-9 * m["length_m"][k].get<double>()) << line;
    EXPECT_NEAR(std::stod(f[4]), m["moment_arm_m"]["elbow_flexion"][k].get<double>(), 1e-11) << line;
    ++checked;
  }
  EXPECT_EQ(rows, 14 * 16);
  EXPECT_EQ(checked, rows);
}

TEST(MskModel, BadSweepExitsWithTwo) {
  std::string out;
  EXPECT_EQ(RunTool("moment-arms --sweep elbow:0:10:1", &out), 2);            // unknown coordinate
  EXPECT_EQ(RunTool("moment-arms --sweep elbow_flexion:0:10", &out), 2);      // three fields
  EXPECT_EQ(RunTool("moment-arms --sweep elbow_flexion:10:0:1", &out), 2);    // from > to
  EXPECT_EQ(RunTool("moment-arms --sweep elbow_flexion:0:10:0", &out), 2);    // step 0
  EXPECT_EQ(RunTool("moment-arms --sweep elbow_flexion:0:1x:1", &out), 2);    // not a number
  EXPECT_EQ(RunTool("moment-arms --sweep pro_sup:0:10:5 --format xml", &out), 2);
  EXPECT_EQ(RunTool("moment-arms --format csv", &out), 2);                    // --format only with --sweep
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
