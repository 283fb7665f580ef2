// LoadModelSpec (pipeline/model/model_spec.h): the shipped model loads and
// round-trips the derivation's numbers; bad files are rejected with an
// InputError naming the file and the JSON pointer of the field.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "pipeline/core/error.h"
#include "pipeline/core/json_config.h"
#include "pipeline/model/model_spec.h"
#include "pipeline/model/simm_spline.h"

namespace msk {
namespace {

nlohmann::json Shipped() { return ReadJsonFile(DefaultModelPath()); }

std::string Write(const nlohmann::json& j, const std::string& name) {
  const std::string path = ::testing::TempDir() + "/" + name + ".json";
  std::ofstream(path) << j.dump();
  return path;
}

void ExpectRejected(const nlohmann::json& j, const std::string& name, const std::string& field) {
  const std::string path = Write(j, name);
  try {
    LoadModelSpec(path);
    ADD_FAILURE() << name << ": accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(ModelSpec, ShippedModelLoads) {
  const ModelSpec spec = LoadModelSpec(DefaultModelPath());
  EXPECT_EQ(spec.muscles.size(), 16u);
  EXPECT_EQ(spec.muscles[0].name, "SUBSC");
  EXPECT_DOUBLE_EQ(spec.muscles[0].max_isometric_force, 1306.9);  // verbatim from the source
  EXPECT_DOUBLE_EQ(spec.peg.radius, 0.0375);
  EXPECT_DOUBLE_EQ(spec.hole.radius, 0.03765);
  EXPECT_DOUBLE_EQ(spec.contact.static_friction, 0.15);
  EXPECT_DOUBLE_EQ(spec.contact.dynamic_friction, 0.10);
  EXPECT_DOUBLE_EQ(spec.contact.viscous_friction, 0.0);
  // Limit-force units converted: elbow lower limit 14 deg, stiffness 100 N m/deg.
  EXPECT_NEAR(spec.coordinates[1].lower_limit, 14.0 * M_PI / 180, 1e-12);
  EXPECT_NEAR(spec.coordinates[1].lower_stiffness, 100.0 * 180 / M_PI, 1e-6);
  // Scapula points are re-expressed in ground.
  EXPECT_EQ(spec.muscles[0].path[1].frame, ModelFrame::kGround);
}

TEST(ModelSpec, WristCouplingIsTheSourceSpline) {
  const ModelSpec spec = LoadModelSpec(DefaultModelPath());
  const SimmSpline g(spec.wrist.hand_deviation_coupling_x, spec.wrist.hand_deviation_coupling_y);
  EXPECT_NEAR(g.Value(-0.174533), -0.261799, 1e-12);
  EXPECT_NEAR(g.Value(0.0), 0.0, 1e-12);
  EXPECT_NEAR(g.Value(0.436332), 0.436332, 1e-12);
  // 3 knots: the FMM spline is the parabola through them, so g'' is constant.
  EXPECT_NEAR(g.SecondDerivative(-0.1), g.SecondDerivative(0.3), 1e-9);
  const double h = 1e-6;
  EXPECT_NEAR(g.Derivative(0.1), (g.Value(0.1 + h) - g.Value(0.1 - h)) / (2 * h), 1e-8);
  // Linear (C¹) continuation beyond the knots.
  EXPECT_NEAR(g.Derivative(0.6), g.Derivative(0.436332), 1e-9);
}

TEST(ModelSpec, RejectsBadFilesNamingTheField) {
  nlohmann::json j = Shipped();
  j["muscles"][0]["colour"] = "red";
  ExpectRejected(j, "unknown_key", "/muscles/0/colour");

  j = Shipped();
  j["muscles"][3]["wraps"][0]["segment"] = 5;
  ExpectRejected(j, "segment_out_of_range", "/muscles/3/wraps/0/segment");

  j = Shipped();
  j["muscles"][3]["wraps"][0].erase("sense");
  ExpectRejected(j, "missing_sense", "/muscles/3/wraps/0/sense");

  j = Shipped();
  j["joints"][1]["axis"] = {0.0, 0.5, 0.5};
  ExpectRejected(j, "non_unit_axis", "/joints/1/axis");

  j = Shipped();
  j["hole"]["radius"] = 0.0370;
  ExpectRejected(j, "hole_smaller_than_peg", "/hole/radius");

  j = Shipped();
  j["muscles"][0]["max_isometric_force"] = -1.0;
  ExpectRejected(j, "negative_force", "/muscles/0/max_isometric_force");

  // Ellipsoids carry their side rule (issue 11); cylinders do not.
  const auto surface = [](const nlohmann::json& doc, const std::string& name) {
    for (size_t i = 0; i < doc["wrap_surfaces"].size(); ++i)
      if (doc["wrap_surfaces"][i]["name"] == name) return i;
    return doc["wrap_surfaces"].size();
  };
  j = Shipped();
  const size_t e = surface(j, "Elbow_PT_ECRL");
  ASSERT_LT(e, j["wrap_surfaces"].size());
  j["wrap_surfaces"][e].erase("quadrant");
  ExpectRejected(j, "missing_quadrant", "/wrap_surfaces/" + std::to_string(e) + "/quadrant");
  j = Shipped();
  j["wrap_surfaces"][e]["quadrant"] = "w";
  ExpectRejected(j, "bad_quadrant", "/wrap_surfaces/" + std::to_string(e) + "/quadrant");
  j = Shipped();
  const size_t c = surface(j, "TRI");
  j["wrap_surfaces"][c]["quadrant"] = "x";
  ExpectRejected(j, "quadrant_on_a_cylinder", "/wrap_surfaces/" + std::to_string(c) + "/quadrant");
  // A torus (a retinaculum) needs a tube thinner than its centre-line radius.
  j = Shipped();
  const size_t t = surface(j, "ECRL");
  ASSERT_EQ(j["wrap_surfaces"][t]["type"], "torus");
  j["wrap_surfaces"][t].erase("tube_radius");
  ExpectRejected(j, "torus_without_tube", "/wrap_surfaces/" + std::to_string(t) + "/tube_radius");
  j = Shipped();
  j["wrap_surfaces"][t]["tube_radius"] = j["wrap_surfaces"][t]["radius"];
  ExpectRejected(j, "torus_without_hole", "/wrap_surfaces/" + std::to_string(t) + "/tube_radius");
  j = Shipped();
  j["wrap_surfaces"][c]["tube_radius"] = 0.001;
  ExpectRejected(j, "tube_on_a_cylinder", "/wrap_surfaces/" + std::to_string(c) + "/tube_radius");
  // Moving path points (the source's MovingPathPoints, issue 11): PT-P3.
  size_t pt = 0;
  while (pt < j["muscles"].size() && j["muscles"][pt]["name"] != "PT") ++pt;
  ASSERT_LT(pt, j["muscles"].size());
  const std::string p3 = "/muscles/" + std::to_string(pt) + "/path/2";
  j = Shipped();
  ASSERT_TRUE(j["muscles"][pt]["path"][2].contains("moving"));
  j["muscles"][pt]["path"][2]["moving"]["functions"][1]["y"] = {-0.06};
  ExpectRejected(j, "moving_too_few_values", p3 + "/moving/functions/1/y");
  j = Shipped();
  j["muscles"][pt]["path"][2]["moving"]["functions"][1]["y"].push_back(-0.07);
  ExpectRejected(j, "moving_values_not_knots", p3 + "/moving/functions/1/y");
  j = Shipped();
  j["muscles"][pt]["path"][2]["moving"]["functions"][0]["x"] = {1.5708, -1.5708};
  ExpectRejected(j, "moving_knots_decreasing", p3 + "/moving/functions/0/x/1");
  j = Shipped();
  j["muscles"][pt]["path"][2]["moving"]["functions"][2]["type"] = "akima";
  ExpectRejected(j, "moving_unknown_function", p3 + "/moving/functions/2/type");
  j = Shipped();
  j["muscles"][pt]["path"][2]["moving"]["coordinate"] = "r_z";
  ExpectRejected(j, "moving_unknown_coordinate", p3 + "/moving/coordinate");
  j = Shipped();
  j["muscles"][pt]["path"][2]["location"][0] = 0.02;
  ExpectRejected(j, "moving_location_not_at_zero", p3 + "/location/0");
  j = Shipped();
  j["muscles"][pt]["path"][2]["body"] = "thorax";
  ExpectRejected(j, "moving_on_a_fixed_body", p3 + "/moving");
}

TEST(ModelSpec, EllipsoidQuadrantAndShorterSideCylinder) {
  const ModelSpec spec = LoadModelSpec(DefaultModelPath());
  for (const WrapSurfaceSpec& w : spec.wrap_surfaces) {
    if (w.name == "Elbow_PT_ECRL") {
      EXPECT_EQ(w.side, (Vec3d{1, 0, 0}));  // source quadrant x
    } else if (w.name == "BIClong") {
      EXPECT_EQ(w.side, (Vec3d{0, -1, 0}));  // source quadrant -y
    } else {
      EXPECT_NE(w.type, WrapType::kEllipsoid) << w.name;
      EXPECT_EQ(w.side, (Vec3d{0, 0, 0})) << w.name;
    }
  }
  for (const MuscleSpec& m : spec.muscles) {
    if (m.name == "PQ") {
      EXPECT_EQ(m.wraps.at(0).sense, 0);  // the shorter side (derive_arm16.py SHORTER_SIDE)
    }
  }
}

}  // namespace
}  // namespace msk
