// The sweep's points (pipeline/sim/sweep_grid.h): start geometry against hand-computed
// poses and as a round trip, the paper's start (its lowest point lies inside the mouth), the
// lattice and its order, the random dysfunction sets (seeded, distinct, reproducible), and
// the /sweep section's cross-field rules.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "pipeline/core/error.h"
#include "pipeline/core/units.h"
#include "pipeline/sim/sweep_grid.h"

namespace msk {
namespace {
constexpr double kR = 0.0375, kHole = 0.03765;
const std::string kCi = std::string(MSK_SOURCE_DIR) + "/datasets/experiments/ci.json";
const std::string kPaper = std::string(MSK_SOURCE_DIR) + "/datasets/experiments/paper.json";

TEST(StartPose, TiltAboutXPutsTheLowestRimPointOnTheLeaningSide) {
  // A tilt of θ about x with the lowest rim point towards −y: θx = θ, θy = 0, and the bottom
  // centre r·cos θ beyond the lowest point along +y.
  const StartGeometry g{20 * kRadPerDeg, -90 * kRadPerDeg, {0.01, -0.005}, 0.004};
  const auto pose = StartPose(g, kR);
  EXPECT_NEAR(pose[0], 0.01, 1e-15);
  EXPECT_NEAR(pose[1], -0.005 + kR * std::cos(20 * kRadPerDeg), 1e-15);
  EXPECT_NEAR(pose[2], 0.004 + kR * std::sin(20 * kRadPerDeg), 1e-15);
  EXPECT_NEAR(pose[3], 20 * kRadPerDeg, 1e-15);
  EXPECT_NEAR(pose[4], 0.0, 1e-15);
  EXPECT_EQ(pose[5], 0.0);
}

TEST(StartPose, DescribeStartInvertsItForAnyDirection) {
  for (double tilt : {5.0, 17.3, 30.0, 44.0})
    for (double dir : {-179.0, -89.0, 0.0, 37.0, 90.0, 180.0}) {
      const StartGeometry g{tilt * kRadPerDeg, dir * kRadPerDeg, {-0.02, 0.03}, 0.0115};
      const StartGeometry back = DescribeStart(StartPose(g, kR), kR);
      EXPECT_NEAR(back.tilt, g.tilt, 1e-12) << tilt << " " << dir;
      EXPECT_NEAR(std::remainder(back.direction - g.direction, 2 * M_PI), 0.0, 1e-12) << tilt << " " << dir;
      EXPECT_NEAR((back.lowest_point - g.lowest_point).norm(), 0.0, 1e-15) << tilt << " " << dir;
      EXPECT_NEAR(back.lowest_height, g.lowest_height, 1e-15);
    }
}

TEST(StartPose, ThePapersStartHasItsLowestPointInsideTheMouth) {
  // (−22.9, 35.8, 22.7) mm, (17.3°, 0.3°): the rim's lowest point lies r·cos(17.3°) = 35.8 mm
  // from the axis towards −y, i.e. at y ≈ 0, 22 mm from the hole axis (docs/method.md §6).
  Eigen::Matrix<double, 6, 1> pose;
  pose << -0.0229, 0.0358, 0.0227, 17.3 * kRadPerDeg, 0.3 * kRadPerDeg, 0;
  const StartGeometry g = DescribeStart(pose, kR);
  EXPECT_NEAR(g.tilt, std::acos(std::cos(17.3 * kRadPerDeg) * std::cos(0.3 * kRadPerDeg)), 1e-12);
  EXPECT_NEAR(g.direction / kRadPerDeg, -89.0, 0.05);
  EXPECT_NEAR(g.lowest_point.y(), 0.0, 1e-4);
  EXPECT_NEAR(g.lowest_point.x(), -0.0229 + kR * std::cos(g.tilt) * std::sin(0.3 * kRadPerDeg) / std::sin(g.tilt), 1e-12);
  EXPECT_LT(g.lowest_point.norm(), kHole);
  EXPECT_NEAR(g.lowest_height, 0.0227 - kR * std::sin(g.tilt), 1e-15);
}

TEST(RandomMuscleSet, IsSeededSortedAndDistinctWithinASet) {
  for (int k = 1; k <= 15; ++k) {
    const std::vector<int> a = RandomMuscleSet(16, k, 42 + k), b = RandomMuscleSet(16, k, 42 + k);
    EXPECT_EQ(a, b);
    ASSERT_EQ(static_cast<int>(a.size()), k);
    EXPECT_TRUE(std::is_sorted(a.begin(), a.end()));
    EXPECT_EQ(std::set<int>(a.begin(), a.end()).size(), a.size());
    EXPECT_GE(a.front(), 0);
    EXPECT_LT(a.back(), 16);
  }
  // Every muscle is drawn for k = 1 over enough seeds (no muscle is unreachable).
  std::set<int> seen;
  for (std::uint64_t s = 0; s < 400; ++s) seen.insert(RandomMuscleSet(16, 1, s).front());
  EXPECT_EQ(seen.size(), 16u);
}

TEST(ExpandSweep, ListsReferenceGridAndRobustnessInOrder) {
  Experiment e = LoadExperiment(kPaper);
  const SweepConfig c = SweepConfigFrom(e, 16);
  const std::vector<SweepPoint> points = ExpandSweep(e, c, kR, kHole, 16);
  const int per_map = 21;  // 20 mm lattice within 37.65 + 7.5 mm: i² + j² ≤ 5 (hand count)
  const size_t grid = per_map * c.tilts.size() * c.directions.size() * c.grid_feedback.size();
  const size_t robust = c.dysfunctional_counts.size() * static_cast<size_t>(c.sets_per_count);
  ASSERT_EQ(points.size(), c.grid_feedback.size() + grid + robust);
  for (size_t i = 0; i < points.size(); ++i) EXPECT_EQ(points[i].index, static_cast<int>(i));
  // The reference points are the shipped start, exactly.
  for (size_t i = 0; i < c.grid_feedback.size(); ++i) {
    EXPECT_EQ(points[i].part, SweepPart::kReference);
    EXPECT_EQ(points[i].feedback, c.grid_feedback[i]);
    EXPECT_EQ(points[i].start_pose[0], e.initial_position[0]);
    EXPECT_EQ(points[i].start_pose[3], e.initial_orientation[0]);
  }
  // Grid points: on the lattice, within the reach, at the shipped lowest-point height.
  int inside = 0;
  for (const SweepPoint& p : points) {
    if (p.part != SweepPart::kStartGrid) continue;
    EXPECT_LE(p.start.lowest_point.norm(), kHole + c.band + 1e-12);
    for (int a = 0; a < 2; ++a)
      EXPECT_NEAR(std::remainder(p.start.lowest_point[a], c.lattice_step), 0.0, 1e-12);
    EXPECT_NEAR(p.start.lowest_height, points[0].start.lowest_height, 1e-15);
    EXPECT_NEAR(DescribeStart(p.start_pose, kR).tilt, p.start.tilt, 1e-12);
    // Relative to the moved hole the lowest point is p; the arm keeps the shipped bottom centre.
    EXPECT_NEAR((DescribeStart(p.start_pose, kR).lowest_point - p.start.lowest_point).norm(), 0.0, 1e-15);
    EXPECT_NEAR((p.arm_pose.head<2>() - points[0].start_pose.head<2>()).norm(), 0.0, 1e-15);
    EXPECT_NEAR((p.arm_pose.head<2>() - p.hole_offset - p.start_pose.head<2>()).norm(), 0.0, 1e-15);
    EXPECT_EQ(p.arm_pose.tail<4>(), p.start_pose.tail<4>());
    inside += p.start.lowest_point.norm() < kHole;
  }
  EXPECT_EQ(inside, 9 * static_cast<int>(grid / per_map));  // i² + j² ≤ 2: the band holds 12 of 21
  // Robustness: from the shipped start, sets_per_count distinct sets of each k.
  std::map<int, std::set<std::vector<int>>> sets;
  for (const SweepPoint& p : points) {
    if (p.part != SweepPart::kRobustness) continue;
    EXPECT_EQ(p.start_pose, points[0].start_pose);
    sets[static_cast<int>(p.dysfunctional.size())].insert(p.dysfunctional);
  }
  for (int k : c.dysfunctional_counts) EXPECT_EQ(static_cast<int>(sets[k].size()), c.sets_per_count) << k;
  // Another seed, other sets; the same seed, the same points.
  Experiment other = e;
  other.seed += 1;
  EXPECT_NE(ExpandSweep(other, c, kR, kHole, 16).back().dysfunctional, points.back().dysfunctional);
  EXPECT_EQ(ExpandSweep(e, c, kR, kHole, 16).back().dysfunctional, points.back().dysfunctional);
}

TEST(SweepConfigFrom, RefusesImpossibleRequestsNamingTheField) {
  Experiment e = LoadExperiment(kCi);
  nlohmann::json doc = e.json;
  doc["sweep"]["robustness"]["dysfunctional_counts"] = {1};
  doc["sweep"]["robustness"]["sets_per_count"] = 17;  // only 16 sets of one muscle
  try {
    SweepConfigFrom(ExperimentFromJson(doc, "x.json"), 16);
    FAIL() << "accepted 17 distinct sets of 1 of 16 muscles";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("/sweep/robustness/sets_per_count"), std::string::npos) << err.what();
  }
  doc.erase("sweep");
  try {
    SweepConfigFrom(ExperimentFromJson(doc, "x.json"), 16);
    FAIL() << "accepted an experiment without /sweep";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("/sweep"), std::string::npos) << err.what();
  }
}

}  // namespace
}  // namespace msk
