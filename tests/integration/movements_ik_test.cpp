// Whole-trajectory IK on the real arm: IK → FK round trip and unreachable poses.
#include "pipeline/model/simbody_guard.h"

#include <gtest/gtest.h>

#include "pipeline/control/experiment_options.h"
#include "pipeline/control/movement_plan.h"
#include "pipeline/core/error.h"
#include "pipeline/core/experiment.h"
#include "pipeline/kinematics/arm_kinematics.h"
#include "pipeline/model/arm.h"
#include "tests/common/paper_experiment.h"

namespace msk {
namespace {

using testing::PaperExperiment;

TEST(MovementsIk, PaperMovementsRoundTripThroughTheArmKinematics) {
  const Arm arm(LoadModelSpec(DefaultModelPath()));
  ArmPoseKinematics kin(arm);
  MovementPlanOptions o = MovementPlanOptionsFrom(PaperExperiment(), arm.geometry().peg_radius);
  IkOptions ik = IkOptionsFrom(PaperExperiment());
  // The brief's round-trip tolerance, tighter than the experiment's reachability limits.
  ik.max_position_residual = 1e-6;
  ik.max_orientation_residual = ik.max_joint_residual = 1e-6;
  const MovementSet set = PlanMovements(kin, o, ik, arm.q(arm.DefaultState()));
  // FK on a fresh Simbody state (not the adapter's) at every sample.
  SimTK::State s = arm.DefaultState();
  for (const Movement& m : set.movements) {
    double worst_pos = 0, worst_ang = 0, worst_joint = 0;
    for (int k = 0; k < m.targets.num_samples(); ++k) {
      arm.SetQ(s, m.solution.q.row(k).transpose());
      const Vector6d p = PegPoseVector(arm.PegPoseInHole(s));
      for (int c = 0; c < 6; ++c) {
        if (m.targets.pose_weight[c] == 0) continue;
        const double d = std::abs(p[c] - m.targets.pose(k, c));
        (c < 3 ? worst_pos : worst_ang) = std::max(c < 3 ? worst_pos : worst_ang, d);
      }
      for (int j = 0; j < 5; ++j)
        if (m.targets.joint_weight.size() && m.targets.joint_weight[j] > 0)
          worst_joint = std::max(worst_joint, std::abs(m.solution.q(k, j) - m.targets.joint_target(k, j)));
      for (int j = 0; j < 5; ++j) {
        EXPECT_GE(m.solution.q(k, j), arm.range_min()[j]);
        EXPECT_LE(m.solution.q(k, j), arm.range_max()[j]);
      }
    }
    EXPECT_LT(worst_pos, 1e-6) << m.name;
    EXPECT_LT(worst_ang, 1e-6) << m.name;
    EXPECT_LT(worst_joint, 1e-6) << m.name;
    EXPECT_TRUE(m.solution.summary.outcome.converged()) << m.name << ": " << m.solution.summary.outcome.message;
  }
  EXPECT_GE(set.min_basic_lowest_point_height, o.approach.stop_above_contact);
}

TEST(MovementsIk, UnreachableInitialStateIsANumericalFailure) {
  const Arm arm(LoadModelSpec(DefaultModelPath()));
  ArmPoseKinematics kin(arm);
  MovementPlanOptions o = MovementPlanOptionsFrom(PaperExperiment(), arm.geometry().peg_radius);
  o.initial_pose[kPoseX] += 1.0;  // a metre beyond the arm
  try {
    PlanMovements(kin, o, IkOptionsFrom(PaperExperiment()), arm.q(arm.DefaultState()));
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("initial_state"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace msk
