// TrialRecord (pipeline/sim/trial_simulator.h): every row holds exactly what
// the controller saw at that tick (q, q̇, pose, contact force and moment,
// activations, tendon forces) and the excitations it chose; a second trial
// into the same record appends its rows.
#include <gtest/gtest.h>

#include <vector>

#include "pipeline/sim/trial_simulator.h"
#include "tests/common/shipped_arm.h"

namespace msk {
namespace {

using testing::ShippedArm;

TEST(TrialRecord, RowsAreWhatTheControllerSaw) {
  const Arm& arm = ShippedArm();
  SimTK::State s0 = arm.DefaultState();
  arm.SetExcitations(s0, Eigen::VectorXd::Constant(arm.num_muscles(), 0.05));
  TrialOptions opt;
  opt.duration = 0.06;  // the peg reaches the bore wall within ~15 ms
  std::vector<ControlInput> seen;
  std::vector<Eigen::VectorXd> chosen;
  const Controller c = [&](const ControlInput& in, ControlOutput& out) {
    seen.push_back(in);
    out.excitations = Eigen::VectorXd::Constant(arm.num_muscles(), 0.05 + 0.1 * in.t);
    chosen.push_back(out.excitations);
  };
  TrialRecord rec;
  const TrialSummary sum = RunTrial(arm, s0, opt, c, &rec);
  ASSERT_EQ(sum.status, TrialSummary::Status::kCompleted) << sum.message;
  ASSERT_EQ(rec.rows(), 7);
  ASSERT_EQ(seen.size(), 6u);
  bool touched = false;
  for (int r = 0; r < 6; ++r) {
    const ControlInput& in = seen[r];
    EXPECT_EQ(rec.t[r], in.t);
    EXPECT_EQ(Eigen::VectorXd(rec.q.row(r).transpose()), Eigen::VectorXd(in.q));
    EXPECT_EQ(Eigen::VectorXd(rec.qdot.row(r).transpose()), Eigen::VectorXd(in.qdot));
    EXPECT_EQ(Eigen::VectorXd(rec.pose.row(r).transpose()), Eigen::VectorXd(PegPoseVector(in.pose)));
    EXPECT_EQ(Eigen::Vector3d(rec.contact_force.row(r).transpose()), in.contact_force);
    EXPECT_EQ(Eigen::Vector3d(rec.contact_moment.row(r).transpose()), in.contact_moment);
    EXPECT_EQ(rec.touching[r], in.touching ? 1 : 0);
    EXPECT_EQ(rec.max_penetration[r], in.max_penetration);
    EXPECT_EQ(Eigen::VectorXd(rec.activations.row(r).transpose()), in.activations);
    EXPECT_EQ(Eigen::VectorXd(rec.tendon_forces.row(r).transpose()), in.tendon_forces);
    EXPECT_EQ(Eigen::VectorXd(rec.excitations.row(r).transpose()), chosen[r]);
    touched = touched || in.touching;
  }
  EXPECT_TRUE(touched);
  // The last row is the final state, with the last excitations held.
  const ContactReport last = arm.Contact(sum.final_state);
  EXPECT_EQ(Eigen::Vector3d(rec.contact_moment.row(6).transpose()), last.moment);
  EXPECT_EQ(Eigen::VectorXd(rec.excitations.row(6).transpose()), chosen[5]);
  EXPECT_EQ(Eigen::VectorXd(rec.fiber_lengths.row(6).transpose()), arm.fiber_lengths(sum.final_state));

  // A second trial into the same record appends.
  TrialRecord twice = rec;
  RunTrial(arm, s0, opt, c, &twice);
  ASSERT_EQ(twice.rows(), 14);
  ASSERT_EQ(twice.q.rows(), 14);
  EXPECT_EQ(Eigen::MatrixXd(twice.q.topRows(7)), rec.q);
  EXPECT_EQ(Eigen::MatrixXd(twice.q.bottomRows(7)), rec.q);  // same inputs, bit-identical
}

}  // namespace
}  // namespace msk
