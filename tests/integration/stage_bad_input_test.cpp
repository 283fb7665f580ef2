// The bad-input contract (docs/design.md §3, §5) for every stage (msk-movements, msk-cmc,
// msk-synergies, msk-trials, msk-report, msk-sweep), table-driven. From one valid run of the ci
// pipeline (per test process; msk-sweep also needs the trials of high-precision), each case makes one bad input and runs one stage on it; every case
// must end with exit 2, a message on stderr that names the problem (the file, the field or the
// key), and neither the output nor its .partial. The cases, for every stage:
//   the model or experiment file missing, random bytes, an unknown key, a value out of range;
//   each artefact input missing, truncated, random bytes, of another kind, of another schema
//   version, with a NaN, with wrong dimensions, changed after the downstream artefact that
//   recorded it was made;
//   the output in a missing directory or in a read-only one.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <functional>
#include <map>
#include <vector>

#include "tests/common/bad_inputs.h"
#include "tests/common/ci_upstream.h"
#include "tests/common/run_tool.h"
#include "tests/common/temp_dir.h"

namespace msk {
namespace {

namespace fs = std::filesystem;
using testing::EditedArtefact;
using testing::EditedJson;

using testing::kModel;
using testing::kCi;

// One bad invocation of a stage.
struct Case {
  std::string what;
  std::string model, experiment;
  std::map<std::string, std::string> in;  // role → file (the valid ones unless replaced)
  std::string out;
  std::string expect;  // a substring of stderr that names the problem
};

class StageBadInput : public testing::CiUpstreamSuite {
 protected:

  // The artefact inputs of each stage, in command-line order, and the file each role is.
  static std::vector<std::string> Roles(const std::string& stage) {
    if (stage == "msk-cmc") return {"movements"};
    if (stage == "msk-synergies") return {"activations", "movements"};
    if (stage == "msk-trials") return {"synergies", "activations"};
    if (stage == "msk-report") return {"movements", "activations", "synergies"};
    if (stage == "msk-sweep") return {"synergies", "trials"};  // trials: of high-precision (ci.json's /sweep)
    return {};
  }
  static std::string Valid(const std::string& role) { return File(role + ".h5"); }

  // A dataset of each kind to put a NaN into and to cut a column from.
  static std::string KeyMatrix(const std::string& role) {
    if (role == "movements") return "/movements/theta_x/q_d";
    if (role == "activations") return "/movements/theta_x/A";
    return "/W_C";  // synergies.h5 and trials.h5 both hold it
  }

  static testing::ToolResult Run(const std::string& stage, const Case& c) {
    std::vector<std::string> args = {"--model", c.model, "--experiment", c.experiment, "--quiet"};
    if (stage == "msk-trials") args.insert(args.end(), {"--condition", "high-precision"});
    const std::vector<std::string> roles = Roles(stage);
    if (!roles.empty()) {
      args.push_back("--in");
      for (const std::string& role : roles) args.push_back(c.in.count(role) ? c.in.at(role) : Valid(role));
    }
    args.insert(args.end(), {"--out", c.out});
    return testing::RunTool(stage, args, dir_->path());
  }

  // The table for one stage.
  static std::vector<Case> Cases(const std::string& stage, const std::string& own_section,
                                 const std::function<void(nlohmann::json&)>& out_of_range,
                                 const std::string& out_of_range_field) {
    const std::string d = dir_->path() + "/" + stage;
    fs::create_directories(d);
    const std::string out = d + (stage == "msk-report" ? "/report" : "/out.h5");
    std::vector<Case> cases;
    const auto add = [&](const std::string& what, const std::string& model, const std::string& experiment,
                         std::map<std::string, std::string> in, const std::string& expect,
                         const std::string& to = "") {
      cases.push_back({what, model, experiment, std::move(in), to.empty() ? out : to, expect});
    };
    // The model and the experiment.
    add("model missing", d + "/no_model.json", kCi, {}, d + "/no_model.json");
    add("model is random bytes", testing::RandomBytes(d + "/model_bytes.json"), kCi, {}, "model_bytes.json");
    add("unknown key in the model", EditedJson(kModel, d + "/model_key.json", [](nlohmann::json& j) { j["bogus_key"] = 1; }),
        kCi, {}, "bogus_key");
    add("experiment missing", kModel, d + "/no_experiment.json", {}, d + "/no_experiment.json");
    add("experiment is random bytes", kModel, testing::RandomBytes(d + "/experiment_bytes.json"), {},
        "experiment_bytes.json");
    add("unknown key in the experiment",
        kModel, EditedJson(kCi, d + "/top_key.json", [](nlohmann::json& j) { j["bogus_key"] = 1; }), {}, "bogus_key");
    add("unknown key in the stage's own section", kModel,
        EditedJson(kCi, d + "/own_key.json", [&](nlohmann::json& j) { j[own_section]["bogus_key"] = 1; }), {},
        "bogus_key");
    add("value out of range", kModel, EditedJson(kCi, d + "/range.json", out_of_range), {}, out_of_range_field);
    // Each artefact input.
    for (const std::string& role : Roles(stage)) {
      const std::string valid = Valid(role), p = d + "/" + role;
      add(role + " missing", kModel, kCi, {{role, p + "_missing.h5"}}, p + "_missing.h5");
      add(role + " truncated", kModel, kCi, {{role, testing::TruncatedCopy(valid, p + "_truncated.h5")}},
          p + "_truncated.h5");
      add(role + " is random bytes", kModel, kCi, {{role, testing::RandomBytes(p + "_bytes.h5")}}, p + "_bytes.h5");
      const std::string other = role == "movements" ? "activations" : "movements";
      add(role + " is another kind of artefact", kModel, kCi, {{role, Valid(other)}}, "msk." + other);
      add(role + " of another schema version", kModel, kCi,
          {{role, EditedArtefact(valid, p + "_version.h5", testing::SetRootAttribute("schema_version", std::int64_t{99}))}},
          "schema_version");
      add(role + " with a NaN", kModel, kCi,
          {{role, EditedArtefact(valid, p + "_nan.h5", testing::PutNan(KeyMatrix(role)))}}, KeyMatrix(role));
      add(role + " with wrong dimensions", kModel, kCi,
          {{role, EditedArtefact(valid, p + "_dims.h5", testing::DropLastColumn(KeyMatrix(role)))}}, KeyMatrix(role));
    }
    // An input changed after the artefact downstream of it (also an input here) was made.
    const std::map<std::string, std::pair<std::string, std::string>> changed = {
        {"msk-synergies", {"movements", "/movements/theta_x/q_d"}},  // activations.h5 recorded it
        {"msk-trials", {"activations", "/movements/theta_x/A"}},     // synergies.h5 recorded it
        {"msk-report", {"activations", "/movements/theta_x/A"}},
        {"msk-sweep", {"synergies", "/W_C"}},                        // trials.h5 recorded it
    };
    if (changed.count(stage)) {
      const auto& [role, dataset] = changed.at(stage);
      add(role + " changed after its downstream artefact was made", kModel, kCi,
          {{role, EditedArtefact(Valid(role), d + "/" + role + "_changed.h5", testing::Nudge(dataset))}},
          role + "_changed.h5");
    }
    if (stage == "msk-trials")  // the peg and hole are the model's (pipeline/model/task_contact.h)
      add("task clearance other than the model's geometry", kModel,
          EditedJson(kCi, d + "/clearance.json", [](nlohmann::json& j) { j["task"]["clearance_mm"] = 0.2; }), {},
          "/task/clearance_mm");
    // The trial controller's keys: one edited ci.json each, refused naming the field.
    struct ControllerRow {
      const char* name;
      const char* file;
      std::function<void(nlohmann::json&)> edit;
      const char* field;
    };
    const std::vector<ControllerRow> controller_rows = {
        {"unknown orientation pivot", "pivot.json",
         [](nlohmann::json& j) { j["trial_controller"]["orientation_pivot"] = "elbow"; }, "orientation_pivot"},
        {"non-positive learning depth", "learn_depth.json",
         [](nlohmann::json& j) { j["ilc"]["learn_above_depth_mm"] = 0.0; }, "learn_above_depth_mm"},
        {"stage-4 feedback with every muscle at u_L", "insert_fb.json",
         [](nlohmann::json& j) { j["trial_controller"]["insert_excitation"] = "u_L"; }, "/gains/high-precision/insert"},
        {"stage-3 insert gains above the bore", "rotate_below.json",
         [](nlohmann::json& j) { j["gains"]["low-precision"]["insert"]["in_rotate_below_mm"] = 0.5; }, "in_rotate_below_mm"},
    };
    if (stage == "msk-trials")
      for (const ControllerRow& r : controller_rows)
        add(r.name, kModel, EditedJson(kCi, d + "/" + r.file, r.edit), {}, r.field);
    if (stage == "msk-cmc")  // movements.h5 recorded the model it was made from
      add("model changed after the movements were made",
          EditedJson(kModel, d + "/model_changed.json", [](nlohmann::json& j) { j["description"] = "changed"; }), kCi,
          {}, "model");
    // The output.
    const std::string leaf = stage == "msk-report" ? "report" : "out.h5";
    add("output in a missing directory", kModel, kCi, {}, d + "/no_such_dir", d + "/no_such_dir/" + leaf);
    // /sys refuses new files even to root (a chmod 0555 directory does not stop root).
    add("output in a read-only directory", kModel, kCi, {}, "/sys", "/sys/" + leaf);
    if (::geteuid() != 0) {
      fs::create_directories(d + "/read_only");
      fs::permissions(d + "/read_only", fs::perms::owner_read | fs::perms::owner_exec);
      add("output in a chmod 0555 directory", kModel, kCi, {}, d + "/read_only", d + "/read_only/" + leaf);
    }
    return cases;
  }

  static void Check(const std::string& stage, const std::vector<Case>& cases) {
    ASSERT_FALSE(cases.empty());
    for (const Case& c : cases) {
      const auto r = Run(stage, c);
      EXPECT_EQ(r.exit_code, 2) << stage << ": " << c.what << ": " << r.err;
      EXPECT_NE(r.err.find(c.expect), std::string::npos)
          << stage << ": " << c.what << ": the message should name \"" << c.expect << "\": " << r.err;
      EXPECT_FALSE(fs::exists(c.out)) << stage << ": " << c.what;
      EXPECT_FALSE(fs::exists(c.out + ".partial")) << stage << ": " << c.what;
    }
  }
};

TEST_F(StageBadInput, Movements) {
  Check("msk-movements", Cases("msk-movements", "movements", [](nlohmann::json& j) {
          j["movements"]["theta_x"]["duration_s"] = -1;
        }, "/movements/theta_x/duration_s"));
}

TEST_F(StageBadInput, Cmc) {
  Check("msk-cmc", Cases("msk-cmc", "cmc", [](nlohmann::json& j) { j["cmc"]["kp"] = -1; }, "/cmc/kp"));
}

TEST_F(StageBadInput, Synergies) {
  Check("msk-synergies", Cases("msk-synergies", "synergies", [](nlohmann::json& j) {
          j["synergies"]["sparseness"] = 1.5;
        }, "/synergies/sparseness"));
}

TEST_F(StageBadInput, Trials) {
  Check("msk-trials", Cases("msk-trials", "gains", [](nlohmann::json& j) {
          j["gains"]["high-precision"]["settle"]["K_fb"] = -1;
        }, "/gains/high-precision/settle/K_fb"));
}

TEST_F(StageBadInput, Report) {
  Check("msk-report", Cases("msk-report", "ilc", [](nlohmann::json& j) { j["ilc"]["trials"] = 0; }, "/ilc/trials"));
}

TEST_F(StageBadInput, Sweep) {
  // The learned controller of ci.json's /sweep is high-precision's final trial.
  const auto tr = testing::RunTool("msk-trials", {"--model", kModel, "--experiment", kCi, "--condition", "high-precision",
                                                  "--in", File("synergies.h5"), File("activations.h5"), "--out",
                                                  File("trials.h5"), "--threads", "2", "--quiet"},
                                   dir_->path());
  ASSERT_EQ(tr.exit_code, 0) << tr.err;
  Check("msk-sweep", Cases("msk-sweep", "sweep", [](nlohmann::json& j) {
          j["sweep"]["start_grid"]["lattice_step_mm"] = -1;
        }, "/sweep/start_grid/lattice_step_mm"));
}

}  // namespace
}  // namespace msk
