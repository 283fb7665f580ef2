// RunTrial (pipeline/sim/trial_simulator.h): the controller is called at the
// fixed rate with the state at each tick, its excitations are held
// (zero-order hold) and recorded, a stop request ends the trial, and two runs
// are bit-identical.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/sim/trial_simulator.h"
#include "tests/common/shipped_arm.h"

namespace msk {
namespace {

using testing::ShippedArm;

TEST(RunTrial, CallsControllerAtFixedRateAndRecords) {
  const Arm& arm = ShippedArm();
  const SimTK::State s0 = arm.DefaultState();
  TrialOptions opt;
  opt.duration = 0.05;
  opt.control_period = 0.01;
  std::vector<double> seen;
  Controller c = [&](const ControlInput& in, ControlOutput& out) {
    seen.push_back(in.t);
    out.excitations = Eigen::VectorXd::Constant(arm.num_muscles(), 0.02 + in.t);  // ramps per tick
  };
  TrialRecord rec;
  const TrialSummary sum = RunTrial(arm, s0, opt, c, &rec);
  EXPECT_EQ(sum.status, TrialSummary::Status::kCompleted) << sum.message;
  ASSERT_EQ(seen.size(), 5u);
  for (size_t k = 0; k < seen.size(); ++k) EXPECT_NEAR(seen[k], 0.01 * k, 1e-12);
  ASSERT_EQ(rec.rows(), 6);
  EXPECT_NEAR(rec.t.back(), 0.05, 1e-12);
  EXPECT_NEAR(rec.excitations(2, 0), 0.04, 1e-12);
  EXPECT_NEAR(rec.excitations(5, 0), 0.06, 1e-12);  // held over the last interval
  EXPECT_EQ(rec.q.cols(), 5);
  EXPECT_EQ(rec.activations.cols(), arm.num_muscles());
  // Activation follows the held excitation upwards (Eq. 1–2).
  EXPECT_GT(rec.activations(5, 0), rec.activations(0, 0));
}

TEST(RunTrial, StopsWhenAskedAndIsDeterministic) {
  const Arm& arm = ShippedArm();
  const SimTK::State s0 = arm.DefaultState();
  TrialOptions opt;
  opt.duration = 0.1;
  Controller c = [&](const ControlInput& in, ControlOutput& out) {
    out.excitations = Eigen::VectorXd::Constant(arm.num_muscles(), 0.1);
    out.stop = in.t >= 0.03 - 1e-12;
  };
  TrialRecord a, b;
  const TrialSummary sa = RunTrial(arm, s0, opt, c, &a);
  const TrialSummary sb = RunTrial(arm, s0, opt, c, &b);
  EXPECT_EQ(sa.status, TrialSummary::Status::kStoppedByController);
  EXPECT_NEAR(sa.sim_time, 0.03, 1e-12);
  ASSERT_EQ(a.rows(), b.rows());
  for (int r = 0; r < a.rows(); ++r)
    for (int k = 0; k < 5; ++k) EXPECT_EQ(a.q(r, k), b.q(r, k));
}

}  // namespace
}  // namespace msk
