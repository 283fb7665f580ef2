// Forward simulation of the whole arm (pipeline/model/arm_integrator.h):
// constant excitations, peg in the hole with contact; the run is finite,
// penetration stays far below the 0.15 mm clearance, the peg stays in the
// hole, and two runs are bit-identical (determinism).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "pipeline/model/arm_integrator.h"
#include "tests/common/shipped_arm.h"

namespace msk {
namespace {

using testing::ShippedArm;

struct RunResult {
  Vector5d q;
  double max_penetration = 0;
  bool touched = false;
  PegPose pose;
  long steps = 0;
};

RunResult Simulate(const Arm& arm, double duration, double excitation, const IntegratorOptions& opt) {
  SimTK::State s = arm.DefaultState();
  arm.SetExcitations(s, Eigen::VectorXd::Constant(arm.num_muscles(), excitation));
  arm.SetActivations(s, Eigen::VectorXd::Constant(arm.num_muscles(), excitation));
  arm.EquilibrateMuscles(s);
  ArmIntegrator integ(arm, s, opt);
  RunResult r;
  for (int k = 1; k <= static_cast<int>(std::lround(duration / 0.01)); ++k) {
    integ.StepTo(0.01 * k);
    const ContactReport c = arm.Contact(integ.state());
    r.max_penetration = std::max(r.max_penetration, c.max_penetration);
    r.touched = r.touched || c.touching;
  }
  r.q = arm.q(integ.state());
  r.pose = arm.PegPoseInHole(integ.state());
  r.steps = integ.num_steps();
  return r;
}

TEST(ArmSimulation, PegInHoleWithConstantExcitationsStaysSane) {
  const Arm& arm = ShippedArm();
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult r = Simulate(arm, 0.3, 0.05, IntegratorOptions{});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("0.3 s simulated in %.3f s wall (%ld steps); pose %.4f %.4f %.4f; max penetration %.2e m; touched %d\n",
              wall, r.steps, r.pose.x, r.pose.y, r.pose.z, r.max_penetration, r.touched);
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(std::isfinite(r.q[k]));
  EXPECT_LT(r.max_penetration, 1.5e-4);
  // Still inside the bore: the axis within the clearance-limited band, below the top.
  EXPECT_LT(std::hypot(r.pose.x, r.pose.y), 0.005);
  EXPECT_LT(r.pose.z, 0.0);
}

TEST(ArmSimulation, RunsAreBitIdentical) {
  const Arm& arm = ShippedArm();
  const RunResult a = Simulate(arm, 0.05, 0.1, IntegratorOptions{}), b = Simulate(arm, 0.05, 0.1, IntegratorOptions{});
  for (int k = 0; k < 5; ++k) EXPECT_EQ(a.q[k], b.q[k]);
  EXPECT_EQ(a.steps, b.steps);
}

TEST(ArmSimulation, OneArmPerThreadGivesSerialResults) {
  // Simbody Systems are not safe to share between threads (a shared Arm gave
  // diverging results and once a stale-cache exception): each worker builds
  // its own Arm. Then any number of threads reproduce the serial run bit for bit.
  const ModelSpec spec = LoadModelSpec(DefaultModelPath());
  const auto run = [&spec] {
    const Arm arm(spec);
    return Simulate(arm, 0.03, 0.2, IntegratorOptions{});
  };
  const RunResult serial = run();
  RunResult par[2];
  std::thread t0([&] { par[0] = run(); });
  std::thread t1([&] { par[1] = run(); });
  t0.join();
  t1.join();
  for (const RunResult& p : par) {
    for (int k = 0; k < 5; ++k) EXPECT_EQ(p.q[k], serial.q[k]);
    EXPECT_EQ(p.steps, serial.steps);
  }
}

}  // namespace
}  // namespace msk
