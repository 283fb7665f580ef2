// Strict configuration loading (schemas/experiment.schema.json via valijson)
// and the cross-field rules of LoadExperiment.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>

#include "pipeline/core/error.h"
#include "pipeline/core/experiment.h"
#include "pipeline/core/json_config.h"
#include "tests/common/temp_dir.h"

namespace msk {
namespace {

const std::string kPaper = std::string(MSK_SOURCE_DIR) + "/datasets/experiments/paper.json";
const std::string kCi = std::string(MSK_SOURCE_DIR) + "/datasets/experiments/ci.json";

TEST(Experiment, ShippedConfigsLoad) {
  const Experiment paper = LoadExperiment(kPaper);
  EXPECT_EQ(paper.name, "paper");
  EXPECT_NEAR(paper.initial_position[0], -22.9e-3, 1e-15);
  EXPECT_NEAR(paper.initial_orientation[0], 17.3 * M_PI / 180, 1e-15);
  EXPECT_NEAR(paper.clearance, 0.15e-3, 1e-15);
  EXPECT_DOUBLE_EQ(paper.mu_static, 0.15);
  EXPECT_DOUBLE_EQ(paper.mu_dynamic, 0.1);
  // The paper's tables verbatim are the named variant paper-gains.json (paper.json is tuned).
  const Experiment tables = LoadExperiment(std::string(MSK_SOURCE_DIR) + "/datasets/experiments/paper-gains.json");
  EXPECT_DOUBLE_EQ(tables.gains.at("high-precision").settle.K_ff, 0.025);
  EXPECT_DOUBLE_EQ(tables.gains.at("high-precision").rotate.D_ff, 0.025);
  EXPECT_DOUBLE_EQ(tables.gains.at("low-precision").rotate.D_ff, 0.0006);
  EXPECT_DOUBLE_EQ(tables.gains.at("low-precision").settle.alpha, 0.2);
  EXPECT_EQ(tables.json.at("movements"), paper.json.at("movements"));
  EXPECT_EQ(tables.json.at("trial_controller"), paper.json.at("trial_controller"));
  EXPECT_NEAR(paper.quantisation_step, 0.5 * M_PI / 180, 1e-15);
  EXPECT_EQ(paper.conditions.size(), 12u);
  EXPECT_EQ(paper.condition("baseline-feedback-only").controller, "feedback-only");
  EXPECT_EQ(paper.condition("baseline-muscle-ilc").controller, "muscle-ilc");
  EXPECT_EQ(paper.condition("baseline-muscle-ilc").feedback, "high-precision");
  EXPECT_EQ(paper.condition("dysfunction-2").controller, "synergy-ilc");
  EXPECT_EQ(paper.trial_controller.excitation_law, "posture");
  EXPECT_EQ(paper.condition("dysfunction-8").dysfunctional_muscles.size(), 8u);
  EXPECT_EQ(paper.condition("low-precision").feedback, "low-precision");
  EXPECT_EQ(paper.condition("dysfunction-3").feedback, "high-precision");
  EXPECT_NEAR(paper.success_depth, 0.020, 1e-15);
  EXPECT_DOUBLE_EQ(paper.cmc.window, 0.010);
  const Experiment ci = LoadExperiment(kCi);
  EXPECT_EQ(ci.name, "ci");
  EXPECT_LT(ci.ilc_trials, paper.ilc_trials);
}

struct BadCase {
  std::string name;
  std::function<void(nlohmann::json&)> edit;
  std::string field;    // JSON pointer the error must name
  std::string message;  // substring of the message
};
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class ExperimentRejects : public ::testing::TestWithParam<BadCase> {};

TEST_P(ExperimentRejects, NamingFileAndField) {
  testing::TempDir dir;
  nlohmann::json doc = ReadJsonFile(kPaper);
  GetParam().edit(doc);
  const std::string file = dir / "bad.json";
  std::ofstream(file) << doc.dump(2);
  try {
    LoadExperiment(file);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.exit_code(), ExitCode::kBadInput);
    EXPECT_EQ(e.file(), file);
    EXPECT_EQ(e.field(), GetParam().field) << e.what();
    EXPECT_NE(std::string(e.what()).find(GetParam().message), std::string::npos) << e.what();
  }
}

const BadCase kBad[] = {
    {"UnknownTopLevelKey", [](nlohmann::json& d) { d["extra"] = 1; }, "/extra", "unknown key"},
    {"UnknownNestedKey", [](nlohmann::json& d) { d["cmc"]["kd"] = 1; }, "/cmc/kd", "unknown key"},
    {"MissingKey", [](nlohmann::json& d) { d["cmc"].erase("kp"); }, "/cmc/kp", "missing required key"},
    {"MissingSection", [](nlohmann::json& d) { d.erase("gains"); }, "/gains", "missing required key"},
    {"WrongType", [](nlohmann::json& d) { d["ilc"]["trials"] = "thirty"; }, "/ilc/trials", "wrong type string"},
    {"IntegerExpected", [](nlohmann::json& d) { d["ilc"]["trials"] = 2.5; }, "/ilc/trials", "wrong type"},
    {"OutOfRangeNegative", [](nlohmann::json& d) { d["cmc"]["kp"] = -1; }, "/cmc/kp", "minimum 0"},
    {"OutOfRangeSparseness", [](nlohmann::json& d) { d["synergies"]["sparseness"] = 1.0; },
     "/synergies/sparseness", "exclusiveMaximum 1"},
    {"WrongLength", [](nlohmann::json& d) { d["initial_state"]["position_mm"] = {1, 2}; },
     "/initial_state/position_mm", "minItems 3"},
    {"BadConditionName", [](nlohmann::json& d) { d["conditions"][0] = "precise"; }, "/conditions/0", "pattern"},
    {"BadExcitationOrder", [](nlohmann::json& d) { d["excitation_limits"] = {{"u_L", 0.5}, {"u_U", 0.2}}; },
     "/excitation_limits", "u_L < u_U"},
    {"FrictionOrder", [](nlohmann::json& d) { d["task"]["friction"]["dynamic"] = 0.3; },
     "/task/friction/dynamic", "dynamic friction <= static"},
    {"DysfunctionSetSize", [](nlohmann::json& d) { d["dysfunction_sets"]["3"] = {"ECRB"}; },
     "/dysfunction_sets/3", "expected 3 muscles"},
    {"ConditionWithoutSet",
     [](nlohmann::json& d) {
       d["dysfunction_sets"].erase("8");
     },
     "/conditions/9", "needs /dysfunction_sets/8"},
};

INSTANTIATE_TEST_SUITE_P(Cases, ExperimentRejects, ::testing::ValuesIn(kBad),
                         [](const auto& info) { return info.param.name; });

// The robustness-by-ILC variant (docs/sweep.md §5) is paper.json but for its name, its
// description and its /sweep: every stage upstream of msk-sweep reads the same sections.
TEST(Experiment, TheRobustnessIlcVariantIsPaperJsonButForItsSweep) {
  const Experiment paper = LoadExperiment(kPaper);
  const Experiment v = LoadExperiment(std::string(MSK_SOURCE_DIR) + "/datasets/experiments/paper-robustness-ilc.json");
  nlohmann::json a = paper.json, b = v.json;
  for (const char* key : {"name", "description", "sweep"}) {
    a.erase(key);
    b.erase(key);
  }
  EXPECT_EQ(a, b);
  EXPECT_EQ(v.json["sweep"]["robustness"]["controller"]["kind"], "ilc");
  EXPECT_EQ(v.json["sweep"]["robustness"]["controller"]["ilc_trials"], 8);
  EXPECT_EQ(v.json["sweep"]["robustness"]["dysfunctional_counts"], paper.json["sweep"]["robustness"]["dysfunctional_counts"]);
  EXPECT_EQ(v.json["sweep"]["robustness"]["sets_per_count"], paper.json["sweep"]["robustness"]["sets_per_count"]);
}

TEST(JsonConfig, MissingAndMalformedFiles) {
  testing::TempDir dir;
  try {
    LoadExperiment(dir / "none.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open file"), std::string::npos);
  }
  std::ofstream(dir / "broken.json") << "{\"name\": ";
  try {
    LoadExperiment(dir / "broken.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos);
  }
}

TEST(JsonConfig, EveryShippedSchemaCompiles) {
  for (const auto& entry : std::filesystem::directory_iterator(SchemaDirectory())) {
    const std::string name = entry.path().filename().string();
    const std::string stem = name.substr(0, name.size() - std::string(".schema.json").size());
    EXPECT_NO_THROW(JsonViolations(nlohmann::json::object(), stem)) << name;
  }
}

}  // namespace
}  // namespace msk
