#include "pipeline/control/movement_plan.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/core/error.h"
#include "pipeline/core/units.h"
#include "pipeline/kinematics/reference_chain.h"

namespace msk {
namespace {

MovementPlanOptions PaperLikeOptions() {
  MovementPlanOptions o;
  o.initial_pose << -0.0229, 0.0358, 0.0227, 17.3 * kRadPerDeg, 0.3 * kRadPerDeg, 0;
  o.sample_interval = 0.01;
  o.theta_x.duration = o.theta_y.duration = 2.0;
  return o;
}

TEST(MovementPlan, LowestPointOfATiltedPeg) {
  PoseVector p;
  p << 0, 0, 0.02, 0, 0, 0;
  EXPECT_DOUBLE_EQ(LowestPointHeight(p, 0.0375), 0.02);
  p[kPoseThetaX] = 30 * kRadPerDeg;
  EXPECT_NEAR(LowestPointHeight(p, 0.0375), 0.02 - 0.0375 * 0.5, 1e-15);
  p[kPoseThetaY] = 20 * kRadPerDeg;  // tilt = acos(cos30·cos20)
  const double tilt = std::acos(std::cos(30 * kRadPerDeg) * std::cos(20 * kRadPerDeg));
  EXPECT_NEAR(LowestPointHeight(p, 0.0375), 0.02 - 0.0375 * std::sin(tilt), 1e-15);
}

TEST(MovementPlan, ApproachGoesStraightDownAndStopsAboveContact) {
  const MovementPlanOptions o = PaperLikeOptions();
  const IkTargets t = PlanApproach(o);
  const int n = t.num_samples();
  const double v = o.approach.speed, h = o.sample_interval;
  for (int k = 0; k < n; ++k)
    for (int c : {kPoseX, kPoseY, kPoseThetaX, kPoseThetaY}) EXPECT_DOUBLE_EQ(t.pose(k, c), o.initial_pose[c]);
  EXPECT_DOUBLE_EQ(t.pose(0, kPoseZ), o.initial_pose[kPoseZ]);
  // Starts at rest, reaches V after the ramp (finite differences of the samples).
  EXPECT_NEAR((t.pose(1, kPoseZ) - t.pose(0, kPoseZ)) / h, 0, 0.01 * v);
  const int after_ramp = static_cast<int>(o.approach.ramp_time / h) + 2;
  EXPECT_NEAR((t.pose(after_ramp, kPoseZ) - t.pose(after_ramp + 1, kPoseZ)) / h, v, 1e-12);
  // Ends at or just above the stop height (within one sample of travel).
  const double last = LowestPointHeight(t.pose.row(n - 1).transpose(), o.peg_radius);
  EXPECT_GE(last, o.approach.stop_above_contact - 1e-12);
  EXPECT_LT(last, o.approach.stop_above_contact + v * h + 1e-12);
  EXPECT_EQ(t.pose_weight, (PoseVector() << 1, 1, 1, 1, 1, 0).finished());
}

TEST(MovementPlan, BasicMovementRotatesOneAngleAndHoldsShoulderAndElbow) {
  const MovementPlanOptions o = PaperLikeOptions();
  PoseVector start;
  start << 0.01, 0.02, 0.05, 0.3, 0.01, 0.2;
  const Eigen::VectorXd q0 = (Eigen::VectorXd(5) << 0.1, 0.2, 0.3, 0.4, 0.5).finished();
  const IkTargets t = PlanBasicMovement(o, kPoseThetaY, start, q0);
  const RestToRestPath profile = MakeBasicProfile(o.theta_y.profile, o.theta_y.amplitude, o.theta_y.duration);
  ASSERT_EQ(t.num_samples(), 201);
  for (int k = 0; k < t.num_samples(); ++k) {
    EXPECT_DOUBLE_EQ(t.pose(k, kPoseThetaY), start[kPoseThetaY] + profile.Evaluate(k * 0.01).position);
    EXPECT_DOUBLE_EQ(t.pose(k, kPoseThetaX), start[kPoseThetaX]);
    EXPECT_DOUBLE_EQ(t.pose(k, kPoseThetaZ), start[kPoseThetaZ]);
  }
  EXPECT_EQ(t.pose_weight, (PoseVector() << 0, 0, 0, 1, 1, 1).finished());
  EXPECT_EQ(t.joint_weight, (Eigen::VectorXd(5) << 1, 1, 0, 0, 0).finished());
  EXPECT_EQ(t.joint_target.row(100).transpose(), q0);
}

TEST(MovementPlan, PlansAndSolvesAllThreeMovementsOnTheReferenceChain) {
  const SerialChainKinematics chain = ReferenceArmChain();
  const MovementPlanOptions o = PaperLikeOptions();
  const MovementSet set = PlanMovements(chain, o, IkOptions{}, Eigen::VectorXd::Zero(5));
  ASSERT_EQ(set.movements.size(), 3u);
  EXPECT_EQ(set.movements[0].name, "approach");
  EXPECT_EQ(set.movements[1].name, "theta_x");
  EXPECT_EQ(set.movements[2].name, "theta_y");
  // IK → FK round trip on every targeted component, to 1e-6 m / 1e-6 rad.
  for (const Movement& m : set.movements) {
    EXPECT_LT(m.solution.summary.worst_position_residual, 1e-6) << m.name;
    EXPECT_LT(m.solution.summary.worst_orientation_residual, 1e-6) << m.name;
    EXPECT_LT(m.solution.summary.worst_joint_residual, 1e-6) << m.name;
    for (int k = 0; k < m.targets.num_samples(); ++k) {
      const PoseVector p = chain.Pose(m.solution.q.row(k).transpose());
      for (int c = 0; c < 6; ++c) {
        if (m.targets.pose_weight[c] > 0) {
          EXPECT_NEAR(p[c], m.targets.pose(k, c), 1e-6) << m.name << " " << k;
        }
      }
    }
  }
  // The approach starts at the initial state; the basic movements 10 mm above it, at rest.
  EXPECT_LT((set.movements[0].solution.q.row(0).transpose() - set.initial_q).cwiseAbs().maxCoeff(), 1e-6);
  const PoseVector raised = chain.Pose(set.basic_start_q);
  EXPECT_NEAR(raised[kPoseZ], o.initial_pose[kPoseZ] + o.basic_start_lift, 1e-9);
  // At rest at the start up to the O(h²) truncation of the one-sided difference
  // (h²q⃛/3 ≈ 3e-3 rad/s here), i.e. below 1% of the peak joint speed.
  const Eigen::MatrixXd& qd = set.movements[1].solution.qdot;
  EXPECT_LT(qd.row(0).cwiseAbs().maxCoeff(), 0.01 * qd.cwiseAbs().maxCoeff());
  EXPECT_GE(set.min_basic_lowest_point_height, o.approach.stop_above_contact);
}

TEST(MovementPlan, BasicPositionMovesOnlyTheBasicMovements) {
  // The basic movements start basic_start_lift above basic_position (FK of q_b), the approach
  // still starts at the initial state; with basic_position at a second start, that start's
  // basic movements are those of the first one (the trials' other start states).
  const SerialChainKinematics chain = ReferenceArmChain();
  const MovementPlanOptions first = PaperLikeOptions();
  MovementPlanOptions second = first;
  second.initial_pose[kPoseX] += 0.012;
  second.initial_pose[kPoseY] -= 0.008;
  second.basic_position = first.initial_pose.head<3>();
  const MovementSet a = PlanMovements(chain, first, IkOptions{}, Eigen::VectorXd::Zero(5));
  const MovementSet b = PlanMovements(chain, second, IkOptions{}, Eigen::VectorXd::Zero(5));
  const PoseVector pa = chain.Pose(b.basic_start_q), start = chain.Pose(b.initial_q);
  for (int c : {kPoseX, kPoseY}) {
    EXPECT_NEAR(pa[c], first.initial_pose[c], 1e-9);
    EXPECT_NEAR(start[c], second.initial_pose[c], 1e-9);
  }
  EXPECT_NEAR(pa[kPoseZ], first.initial_pose[kPoseZ] + first.basic_start_lift, 1e-9);
  for (int m : {1, 2})
    EXPECT_LT((a.movements[m].solution.q - b.movements[m].solution.q).cwiseAbs().maxCoeff(), 1e-6)
        << a.movements[m].name;
  second.basic_position = Eigen::Vector3d(0, std::nan(""), 0);
  EXPECT_THROW(second.validate(), InputError);
}

TEST(MovementPlan, BadInputsAreInputErrors) {
  MovementPlanOptions o = PaperLikeOptions();
  o.initial_pose[kPoseZ] = 0.005;  // lowest point already below the stop height
  EXPECT_THROW(PlanApproach(o), InputError);
  o = PaperLikeOptions();
  o.approach.speed = 0;
  EXPECT_THROW(o.validate(), InputError);
  o = PaperLikeOptions();
  o.initial_pose[kPoseThetaX] = std::nan("");
  try {
    o.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "initial_pose/theta_x");
  }
}

}  // namespace
}  // namespace msk
