// AssemblyControllerOptions::validate on GainSet::insert_gains_in_rotate_below (the stage-3
// use of the insert PD gains deep in the bore, docs/trials.md §2): the schema refuses depths
// ≤ 1 mm in an experiment file, and validate() refuses them (and a depth without the insert
// gains it would switch to) for options built in code, naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pipeline/core/error.h"
#include "pipeline/sim/assembly_trial.h"

namespace msk {
namespace {

AssemblyControllerOptions WithInsertGains() {
  AssemblyControllerOptions o;
  o.W = Eigen::MatrixXd::Constant(4, 2, 0.1);
  o.G = Eigen::MatrixXd::Identity(2, 2);
  StageGains insert;
  insert.K_fb = 3.0;
  insert.D_fb = 0.3;
  o.gains.insert = insert;
  return o;
}

void ExpectRefused(const AssemblyControllerOptions& o, const std::string& why) {
  try {
    o.validate(4);
    ADD_FAILURE() << why << ": accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "gains/insert/in_rotate_below_mm") << why;
  }
}

TEST(RotateInBoreGains, ValidateAcceptsADepthBelowTheStageFourGate) {
  AssemblyControllerOptions o = WithInsertGains();
  EXPECT_NO_THROW(o.validate(4));
  for (double depth : {1.001e-3, 8e-3, 0.08}) {
    o.gains.insert_gains_in_rotate_below = depth;
    EXPECT_NO_THROW(o.validate(4)) << depth;
  }
}

TEST(RotateInBoreGains, ValidateRefusesShallowOrNonFiniteDepthsAndADepthWithoutInsertGains) {
  AssemblyControllerOptions o = WithInsertGains();
  for (double depth : {1e-3, 0.5e-3, 0.0, -8e-3, std::nan(""), std::numeric_limits<double>::infinity()}) {
    o.gains.insert_gains_in_rotate_below = depth;
    ExpectRefused(o, "depth " + std::to_string(depth));
  }
  o.gains.insert_gains_in_rotate_below = 8e-3;
  o.gains.insert.reset();
  ExpectRefused(o, "no insert gains");
}

TEST(RotateInBoreGains, DeeperThanIsStrictAndCountsDownFromTheTop) {
  EXPECT_TRUE(DeeperThan(-8.1e-3, 8e-3));
  EXPECT_FALSE(DeeperThan(-8e-3, 8e-3));
  EXPECT_FALSE(DeeperThan(8.1e-3, 8e-3));  // above the top face
}

}  // namespace
}  // namespace msk
