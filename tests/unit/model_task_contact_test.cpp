// The experiment's /task on the model's contact (pipeline/model/task_contact.h): its friction
// replaces the model's, its clearance must be the model's hole − peg radius.
#include <gtest/gtest.h>

#include <functional>

#include "pipeline/core/error.h"
#include "pipeline/core/experiment.h"
#include "pipeline/model/arm.h"
#include "pipeline/model/model_spec.h"
#include "pipeline/model/task_contact.h"

namespace msk {
namespace {

const std::string kModel = std::string(MSK_SOURCE_DIR) + "/datasets/models/arm16.json";
const std::string kPaper = std::string(MSK_SOURCE_DIR) + "/datasets/experiments/paper.json";

Experiment PaperWith(const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json doc = LoadExperiment(kPaper).json;
  edit(doc);
  return ExperimentFromJson(doc, "edited.json");
}

TEST(TaskContact, TheShippedExperimentAndModelAgree) {
  const ModelSpec model = LoadModelSpec(kModel);
  const ModelSpec with = WithExperimentTask(model, LoadExperiment(kPaper));
  EXPECT_EQ(with.contact.static_friction, model.contact.static_friction);
  EXPECT_EQ(with.contact.dynamic_friction, model.contact.dynamic_friction);
  EXPECT_EQ(with.contact.viscous_friction, model.contact.viscous_friction);
  EXPECT_EQ(with.hole.radius, model.hole.radius);
  EXPECT_EQ(with.peg.radius, model.peg.radius);
}

TEST(TaskContact, TheExperimentsFrictionReachesTheArmsContactLaw) {
  const Experiment e = PaperWith([](nlohmann::json& d) {
    d["task"]["friction"] = {{"static", 0.3}, {"dynamic", 0.2}, {"viscous", 0.01}};
  });
  const ModelSpec model = LoadModelSpec(kModel);
  const Arm arm(WithExperimentTask(model, e));
  const ContactParameters p = arm.contact_parameters();
  EXPECT_EQ(p.mu_static, 0.3);
  EXPECT_EQ(p.mu_dynamic, 0.2);
  EXPECT_EQ(p.mu_viscous, 0.01);
  // The rest of the contact law stays the model's.
  EXPECT_EQ(p.stiffness, model.contact.stiffness);
  EXPECT_EQ(p.dissipation, model.contact.dissipation);
}

TEST(TaskContact, AnotherClearanceThanTheModelsGeometryIsAnInputErrorNamingTheField) {
  const Experiment e = PaperWith([](nlohmann::json& d) { d["task"]["clearance_mm"] = 0.2; });
  try {
    WithExperimentTask(LoadModelSpec(kModel), e);
    FAIL() << "expected InputError";
  } catch (const InputError& err) {
    const std::string what = err.what();
    EXPECT_NE(what.find("edited.json"), std::string::npos) << what;
    EXPECT_NE(what.find("/task/clearance_mm"), std::string::npos) << what;
    EXPECT_NE(what.find("0.2 mm"), std::string::npos) << what;
    EXPECT_NE(what.find("0.15 mm"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace msk
