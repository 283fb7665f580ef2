// Moving path points (the source's MovingPathPoints: PT-P3 on the ulna,
// BIClong's and FCU-P2 on the radius, functions of pro_sup; docs/model.md §4).
// Oracles: the functions' definitions (a piecewise-linear function is its
// chords, a two-knot SimmSpline the line), and the source file itself — at
// its knots every function takes the knot's value, so the point must sit
// there in its body. That the tension's generalised force includes the
// point's own motion (virtual work = −∂l/∂q) is model_arm_test's
// VirtualWorkEqualsMinusPathLengthGradient, which covers these muscles.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "pipeline/core/units.h"
#include "pipeline/model/arm.h"
#include "pipeline/model/coordinate_function.h"

namespace msk {
namespace {

TEST(CoordinateFunction, PiecewiseLinearIsItsChordsAndContinuesWithTheEndSlopes) {
  const CoordinateFunction f({CoordinateFunctionType::kPiecewiseLinear, {-1.0, 0.0, 2.0}, {0.0, 1.0, 0.0}});
  EXPECT_DOUBLE_EQ(f.Value(-0.5), 0.5);
  EXPECT_DOUBLE_EQ(f.Value(1.0), 0.5);
  EXPECT_DOUBLE_EQ(f.Value(0.0), 1.0);
  EXPECT_DOUBLE_EQ(f.Derivative(-0.5), 1.0);
  EXPECT_DOUBLE_EQ(f.Derivative(0.0), -0.5);  // the segment on the right of an inner knot
  EXPECT_DOUBLE_EQ(f.Value(-2.0), -1.0);      // below the knots: the first slope
  EXPECT_DOUBLE_EQ(f.Value(3.0), -0.5);       // above: the last
  EXPECT_DOUBLE_EQ(f.Derivative(3.0), -0.5);
}

TEST(CoordinateFunction, RoundedKnotIsTheParabolaTangentToBothChords) {
  const double d = 0.1;
  const CoordinateFunction f({CoordinateFunctionType::kPiecewiseLinear, {-1.0, 0.0, 2.0}, {0.0, 1.0, 0.0}, d});
  const CoordinateFunction chords({CoordinateFunctionType::kPiecewiseLinear, {-1.0, 0.0, 2.0}, {0.0, 1.0, 0.0}});
  // Meets the chords with their slopes at ±δ (C¹), leaves them by |s₂ − s₁|δ/4 at the knot.
  for (const double q : {-d, d}) {
    EXPECT_NEAR(f.Value(q), chords.Value(q), 1e-15);
    EXPECT_NEAR(f.Derivative(q), chords.Derivative(q), 1e-12);
  }
  EXPECT_NEAR(f.Value(0.0), 1.0 + (-0.5 - 1.0) * d / 4, 1e-15);
  EXPECT_NEAR(f.Derivative(0.0), 0.25, 1e-15);  // the mean slope
  for (double q = -d + d / 16; q < d - d / 32; q += d / 16)  // derivative = finite difference of the value
    EXPECT_NEAR(f.Derivative(q), (f.Value(q + 1e-7) - f.Value(q - 1e-7)) / 2e-7, 1e-7) << q;
  EXPECT_DOUBLE_EQ(f.Value(1.0), 0.5);  // away from the knot: the chord
}

TEST(CoordinateFunction, TwoKnotSimmSplineIsTheLine) {
  const CoordinateFunction s({CoordinateFunctionType::kSimmSpline, {-1.5708, 1.5708}, {-0.06086, -0.06946}});
  const CoordinateFunction l({CoordinateFunctionType::kPiecewiseLinear, {-1.5708, 1.5708}, {-0.06086, -0.06946}});
  for (double q = -1.6; q <= 1.6; q += 0.1) {
    EXPECT_NEAR(s.Value(q), l.Value(q), 1e-15) << q;
    EXPECT_NEAR(s.Derivative(q), l.Derivative(q), 1e-13) << q;
  }
}

// The source's MovingPathPoints (repository copy of the reference data).
nlohmann::json SourceMovingPoints() {
  std::ifstream in(std::string(MSK_SOURCE_DIR) + "/datasets/reference/mobl_arms_16muscle_subset.json");
  const nlohmann::json ref = nlohmann::json::parse(in);
  nlohmann::json out = nlohmann::json::array();
  for (const auto& m : ref["muscles"])
    for (const auto& p : m["path_points"])
      if (p["type"] == "MovingPathPoint") out.push_back({{"muscle", m["name"]}, {"point", p}});
  return out;
}

TEST(MovingPathPoint, SitsAtTheSourcesKnotValuesInItsBody) {
  const Arm arm(LoadModelSpec(DefaultModelPath()));
  SimTK::State s = arm.DefaultState();
  const nlohmann::json moving = SourceMovingPoints();
  ASSERT_EQ(moving.size(), 3u);  // BIClong "default", PT-P3, FCU-P2
  const auto names = arm.muscle_names();
  int checked = 0;
  for (const auto& entry : moving) {
    int muscle = -1;
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == entry["muscle"]) muscle = static_cast<int>(i);
    ASSERT_GE(muscle, 0) << entry["muscle"];
    const nlohmann::json& p = entry["point"];
    for (const char axis : {'x', 'y', 'z'}) {
      const nlohmann::json& f = p[std::string(1, axis) + "_location"];
      for (size_t k = 0; k < f["x"].size(); ++k) {
        const double q_ps = f["x"][k].get<double>();  // the end knots lie at ±90° (BIClong's 0.3° beyond)
        Vector5d q;
        q << -20 * kPi / 180, 60 * kPi / 180, q_ps, 0, 0;
        arm.SetQ(s, q);
        const PathGeometry g = arm.MusclePathGeometry(s, muscle);
        const FramePoses X = arm.Poses(s);
        int found = 0;
        for (const PathNode& n : g.nodes) {
          if (n.moving < 0) continue;
          ++found;
          EXPECT_EQ(n.moving, 2) << "moves with pro_sup";
          const SimTK::Vec3 local = ~X[static_cast<int>(n.frame)] * n.p_G;
          // A piecewise-linear function's inner knot is rounded (C¹, over ±δ = 5°):
          // there the point leaves the knot by |s₂ − s₁|·δ/4 exactly.
          double tol = 1e-12, offset = 0;
          if (f["type"] == "PiecewiseLinearFunction" && k > 0 && k + 1 < f["x"].size()) {
            const auto slope = [&](size_t i) {
              return (f["y"][i + 1].get<double>() - f["y"][i].get<double>()) /
                     (f["x"][i + 1].get<double>() - f["x"][i].get<double>());
            };
            offset = (slope(k) - slope(k - 1)) * (5 * kPi / 180) / 4;
            EXPECT_LT(std::abs(offset), 5e-5);  // BIClong's y at pro_sup 0: 0.036 mm
          }
          EXPECT_NEAR(local[axis - 'x'], f["y"][k].get<double>() + offset, tol)
              << entry["muscle"] << " " << p["name"] << " " << axis << " at pro_sup " << q_ps;
          ++checked;
        }
        EXPECT_EQ(found, 1) << entry["muscle"];
      }
    }
  }
  EXPECT_EQ(checked, 23);  // the knots of the 9 functions: BIClong 2+3+3, PT 2+2+2, FCU 3+3+3
}

TEST(MovingPathPoint, MovesInItsBodyAtTheFunctionsSlope) {
  // dp_dq_G of each moving node = finite difference of its location in its
  // body (rotated to ground) along pro_sup: the term that keeps virtual work
  // = −∂l/∂q and l̇ = Σ u·Δv exact.
  const Arm arm(LoadModelSpec(DefaultModelPath()));
  SimTK::State s = arm.DefaultState();
  const double h = 1e-6;
  for (const double q_ps : {-1.2, -0.4, 0.3, 0.49, 1.1}) {
    Vector5d q;
    q << -20 * kPi / 180, 60 * kPi / 180, q_ps, 5 * kPi / 180, 10 * kPi / 180;
    for (int i = 0; i < arm.num_muscles(); ++i) {
      auto local = [&](double dq, SimTK::Vec3* dp) {
        Vector5d qq = q;
        qq[2] += dq;
        arm.SetQ(s, qq);
        const PathGeometry g = arm.MusclePathGeometry(s, i);
        const FramePoses X = arm.Poses(s);
        for (const PathNode& n : g.nodes)
          if (n.moving >= 0) {
            if (dp) *dp = ~X[static_cast<int>(n.frame)].R() * n.dp_dq_G;
            return SimTK::Vec3(~X[static_cast<int>(n.frame)] * n.p_G);
          }
        return SimTK::Vec3(SimTK::NaN);
      };
      SimTK::Vec3 dp(0);
      const SimTK::Vec3 p0 = local(0, &dp);
      if (SimTK::isNaN(p0[0])) continue;
      const SimTK::Vec3 fd = (local(h, nullptr) - local(-h, nullptr)) / (2 * h);
      for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(dp[a], fd[a], 1e-8) << arm.muscle_names()[i] << " axis " << a << " at pro_sup " << q_ps;
    }
  }
}

}  // namespace
}  // namespace msk
