// msk-report's summary.json (docs/design.md §4): valid against schemas/summary.schema.json,
// and its numbers are the artefacts' (last trial, degrees and mm); the key table
// compares with the paper; a report of partial artefacts says what is missing.
#include <gtest/gtest.h>

#include <filesystem>

#include "pipeline/core/json_config.h"
#include "pipeline/io/artefact_reader.h"
#include "tests/integration/report_fixture.h"

namespace msk::testing::report {
namespace {

namespace fs = std::filesystem;

nlohmann::json ReadSummary(const TempDir& dir, const std::string& report = "report") {
  return nlohmann::json::parse(Slurp(dir / (report + "/summary.json")));
}

TEST(ReportSummary, FullRunMatchesTheSchemaAndTheArtefacts) {
  TempDir dir;
  const auto in = WriteInputs(dir, AllConditions());
  const auto r = RunReport(dir, in, dir / "report");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = ReadSummary(dir);
  EXPECT_TRUE(JsonViolations(s, "summary").empty()) << s.dump(2);
  EXPECT_EQ(s["schema"], "msk.summary");
  EXPECT_EQ(s["experiment"], "paper");
  EXPECT_EQ(s["conditions"].size(), AllConditions().size());

  // Each condition's numbers are the trials file's, last trial, in degrees and mm.
  for (const std::string c : {"high-precision", "low-precision", "dysfunction-8", "baseline-feedback-only"}) {
    SCOPED_TRACE(c);
    const io::ArtefactReader t(dir / ("trials/" + c + ".h5"), "trials");
    const Eigen::VectorXd err = t.Vector("/learning_curve/mean_orientation_error");
    const nlohmann::json& j = s["conditions"][c];
    ASSERT_EQ(j["trials"].get<int>(), err.size());
    EXPECT_NEAR(j["mean_orientation_error_deg"].get<double>(), err(err.size() - 1) / kRadPerDeg, 1e-12);
    ASSERT_EQ(j["error_per_trial_deg"].size(), static_cast<size_t>(err.size()));
    for (Eigen::Index k = 0; k < err.size(); ++k)
      EXPECT_NEAR(j["error_per_trial_deg"][static_cast<size_t>(k)].get<double>(), err(k) / kRadPerDeg, 1e-12);
    EXPECT_NEAR(j["insertion_depth_mm"].get<double>(),
                t.Vector("/learning_curve/insertion_depth")(err.size() - 1) * 1e3, 1e-9);
    EXPECT_EQ(j["success"].get<bool>(), t.Ints("/learning_curve/success").back() == 1);
    EXPECT_EQ(j["dysfunctional_muscles"].get<std::vector<std::string>>(), t.Strings("/dysfunctional_muscles"));
    EXPECT_EQ(j["feedback"], t.StringAttribute("/", "feedback"));
  }
  EXPECT_FALSE(s["conditions"]["baseline-feedback-only"]["success"].get<bool>());
  EXPECT_EQ(s["conditions"]["dysfunction-8"]["dysfunctional_muscles"].size(), 8u);

  // Synergies and CMC from their artefacts.
  const io::ArtefactReader syn(dir / "synergies.h5", "synergies");
  EXPECT_DOUBLE_EQ(s["synergies"]["vaf"]["theta_x"].get<double>(), syn.Scalar("/dof/theta_x/vaf"));
  EXPECT_EQ(s["synergies"]["sparseness"]["theta_y"].size(), 2u);
  const io::ArtefactReader act(dir / "activations.h5", "activations");
  const Eigen::MatrixXd e = act.Matrix("/movements/theta_x/tracking_error");
  const double rms = std::sqrt(e.col(3).squaredNorm() / static_cast<double>(e.rows())) / kRadPerDeg;
  EXPECT_NEAR(s["cmc"]["tracking_rms_deg"]["theta_x"]["deviation"].get<double>(), rms, 1e-12);
  const Eigen::MatrixXd reserve = act.Matrix("/movements/approach/reserve_torque");
  EXPECT_NEAR(s["cmc"]["reserve_peak_Nm"]["approach"]["flexion"].get<double>(), reserve.col(4).cwiseAbs().maxCoeff(), 1e-15);

  // Wall times: 12 conditions x 6 trials x 0.5 s recorded; synergies.h5 records none.
  EXPECT_NEAR(s["timing_s"]["msk-trials"].get<double>(), 12 * 6 * 0.5, 1e-9);
  EXPECT_TRUE(s["timing_s"]["msk-synergies"].is_null());
  EXPECT_GT(s["timing_s"]["msk-report"].get<double>(), 0.0);
  EXPECT_FALSE(s.contains("sweep"));  // no sweep.h5 among the inputs

  // The key table: what `make demo` prints.
  const std::string table = Slurp(dir / "report/key_table.txt");
  EXPECT_NE(table.find("mean orientation error, precise feedback"), std::string::npos) << table;
  EXPECT_NE(table.find("0.21°"), std::string::npos);
  EXPECT_NE(table.find("PASS"), std::string::npos);
  EXPECT_NE(table.find("all 12 conditions present"), std::string::npos) << table;
}

TEST(ReportSummary, TheSchemaRefusesWhatDesignSection4DoesNotSay) {
  // The check can fail: a summary with a wrong or missing field is refused.
  TempDir dir;
  const auto in = WriteInputs(dir, {"high-precision"});
  ASSERT_EQ(RunReport(dir, in, dir / "report").exit_code, 0);
  const nlohmann::json good = ReadSummary(dir);
  ASSERT_TRUE(JsonViolations(good, "summary").empty());
  auto broken = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = good;
    edit(j);
    return !JsonViolations(j, "summary").empty();
  };
  EXPECT_TRUE(broken([](nlohmann::json& j) { j.erase("timing_s"); }));
  EXPECT_TRUE(broken([](nlohmann::json& j) { j["schema_version"] = 2; }));
  EXPECT_TRUE(broken([](nlohmann::json& j) { j["extra"] = 1; }));
  EXPECT_TRUE(broken([](nlohmann::json& j) { j["conditions"]["high-precision"]["feedback"] = "medium"; }));
  EXPECT_TRUE(broken([](nlohmann::json& j) { j["conditions"]["high-precision"].erase("error_per_trial_deg"); }));
  EXPECT_TRUE(broken([](nlohmann::json& j) { j["conditions"]["high-precision"]["mean_orientation_error_deg"] = -1; }));
  EXPECT_TRUE(broken([](nlohmann::json& j) { j["synergies"]["vaf"].erase("theta_y"); }));
  EXPECT_TRUE(broken([](nlohmann::json& j) { j["cmc"]["tracking_rms_deg"]["wave"] = nlohmann::json::object(); }));
  const nlohmann::json sweep = {{"points", 7}, {"reached", 5}, {"inserted", 2}, {"claims", nlohmann::json::array()}};
  EXPECT_FALSE(broken([&](nlohmann::json& j) { j["sweep"] = sweep; }));
  EXPECT_TRUE(broken([&](nlohmann::json& j) { j["sweep"] = sweep; j["sweep"].erase("reached"); }));
  EXPECT_TRUE(broken([&](nlohmann::json& j) {
    j["sweep"] = sweep;
    j["sweep"]["claims"].push_back({{"claim", "c"}, {"paper", "p"}, {"msk", "m"}, {"verdict", "maybe"}, {"rule", "r"}});
  }));
}

TEST(ReportSummary, MissingConditionsAndArtefactsAreShownAsMissing) {
  TempDir dir;
  // high-precision and dysfunction-3 only, and no movements.h5.
  auto in = WriteInputs(dir, {"high-precision", "dysfunction-3"});
  in.erase(in.begin());
  const auto r = RunReport(dir, in, dir / "report");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string page = Slurp(dir / "report/index.html");
  EXPECT_NE(page.find("2 of 12 conditions present"), std::string::npos);
  for (const char* c : {"low-precision", "dysfunction-8", "baseline-muscle-ilc"})
    EXPECT_NE(page.find("trials/" + std::string(c) + ".h5 was not given"), std::string::npos) << c;
  EXPECT_NE(page.find("movements.h5 (make movements)"), std::string::npos);
  // The low-precision trial figure is a "missing" box, the high-precision one is drawn.
  EXPECT_NE(page.find("<figure id=\"fig-trial_low-precision\">\n<h3>One assembly trial, low-precision feedback</h3>\n"
                      "<div class=\"missing-box\">"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "report/figures/trial_high-precision.svg"));
  EXPECT_FALSE(fs::exists(dir / "report/figures/trial_low-precision.svg"));
  // Figures that can use part of the data say what is left out.
  EXPECT_NE(page.find("Missing: low-precision."), std::string::npos);
  // The summary holds the given conditions only and stays valid; the key table says missing.
  const nlohmann::json s = ReadSummary(dir);
  EXPECT_TRUE(JsonViolations(s, "summary").empty());
  EXPECT_EQ(s["conditions"].size(), 2u);
  EXPECT_TRUE(s["conditions"].contains("dysfunction-3"));
  const std::string table = Slurp(dir / "report/key_table.txt");
  EXPECT_NE(table.find("missing conditions (10 of 12)"), std::string::npos) << table;
  EXPECT_NE(table.find("0.41°"), std::string::npos);
}

TEST(ReportSummary, AReportOfNothingIsAllMissing) {
  TempDir dir;
  const auto r = RunReport(dir, {}, dir / "report");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = ReadSummary(dir);
  EXPECT_TRUE(JsonViolations(s, "summary").empty());
  EXPECT_TRUE(s["synergies"].is_null());
  EXPECT_TRUE(s["cmc"].is_null());
  EXPECT_TRUE(s["conditions"].empty());
  const std::string page = Slurp(dir / "report/index.html");
  EXPECT_NE(page.find("0 of 12 conditions present"), std::string::npos);
  EXPECT_EQ(page.find("<img"), std::string::npos);
  EXPECT_TRUE(fs::is_empty(dir / "report/figures"));
}

}  // namespace
}  // namespace msk::testing::report
