// ArmIntegrator's default ESDIRK (pipeline/model/arm_integrator.h) against an
// independent integrator: the whole arm from the insertion posture through
// the first impact on the bore wall and 0.3 s of sliding, compared with
// CPodes at accuracy 1e-8 (within 0.001 µm of ESDIRK at 1e-9; at 1e-6 CPodes was
// 0.01 µm off until the moving path points, 0.33 µm with them); energy
// conservation with the dissipative forces off; edits take effect.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/core/units.h"
#include "pipeline/model/arm_integrator.h"
#include "tests/common/shipped_arm.h"

namespace msk {
namespace {

using testing::ShippedArm;
using testing::EquilibratedStart;

// 100 Hz ticks with an excitation edit at each (as RunTrial does).
PegPose RunTicks(const IntegratorOptions& opt, double duration, long* realizations = nullptr) {
  const Arm& arm = ShippedArm();
  ArmIntegrator integ(arm, EquilibratedStart(arm, 0.05), opt);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(arm.num_muscles(), 0.05);
  for (int k = 1; k <= static_cast<int>(std::lround(duration / 0.01)); ++k) {
    arm.SetExcitations(integ.UpdState(), u);
    integ.StepTo(0.01 * k);
  }
  if (realizations) *realizations = integ.num_realizations();
  EXPECT_TRUE(arm.Contact(integ.state()).touching);
  return arm.PegPoseInHole(integ.state());
}

double PositionDifference(const PegPose& a, const PegPose& b) {
  return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)});
}
double AngleDifference(const PegPose& a, const PegPose& b) {
  return std::max({std::abs(a.theta_x - b.theta_x), std::abs(a.theta_y - b.theta_y),
                   std::abs(a.theta_z - b.theta_z)});
}

TEST(ArmIntegrator, EsdirkAgreesWithCPodesThroughImpactAndSliding) {
  IntegratorOptions cpodes;
  cpodes.method = IntegratorOptions::Method::kCPodes;
  cpodes.accuracy = 1e-8;
  IntegratorOptions tight;  // ESDIRK
  tight.accuracy = 1e-5;
  long r_default = 0, r_cpodes = 0;
  const PegPose ref = RunTicks(cpodes, 0.3, &r_cpodes);
  const PegPose def = RunTicks(IntegratorOptions{}, 0.3, &r_default);
  const PegPose fine = RunTicks(tight, 0.3);
  std::printf("default ESDIRK %ld realisations, CPodes 1e-8 %ld; default vs CPodes: %.3f um, %.5f deg; "
              "ESDIRK 1e-5 vs CPodes: %.4f um\n",
              r_default, r_cpodes, 1e6 * PositionDifference(def, ref), AngleDifference(def, ref) / kRadPerDeg,
              1e6 * PositionDifference(fine, ref));
  // The default is within the trial-level accuracy the pipeline needs...
  EXPECT_LT(PositionDifference(def, ref), 1e-6);
  EXPECT_LT(AngleDifference(def, ref), 0.01 * kRadPerDeg);
  // ...and ESDIRK converges to the same solution as CPodes (an independent
  // method and Jacobian): ESDIRK at 1e-5 and CPodes at 1e-8 agree to 0.05 µm.
  EXPECT_LT(PositionDifference(fine, ref), 5e-8);
  EXPECT_LT(AngleDifference(fine, ref), 1e-4 * kRadPerDeg);
  // The peg has slid ~7 mm down the bore (from 30 mm deep): the comparison is
  // not trivial. (7.1 mm since the retinacula are rings, the wrist extensors'
  // moment arms smaller; 7.9 mm with the issue-11 ellipsoid; 8.0 before.)
  EXPECT_LT(ref.z, -0.0365);
}

TEST(ArmIntegrator, EsdirkConservesEnergyWithoutDissipation) {
  ArmOptions o;
  o.muscles = false;
  o.joint_limits = false;
  o.joint_damping = false;
  o.contact = false;
  const Arm arm(LoadModelSpec(DefaultModelPath()), o);
  SimTK::State s = arm.DefaultState();
  Vector5d qd;
  qd << 1.0, -2.0, 3.0, 1.5, -2.5;
  arm.SetQDot(s, qd);
  const double e0 = arm.MechanicalEnergy(s);
  IntegratorOptions opt;
  opt.accuracy = 1e-8;
  ArmIntegrator integ(arm, s, opt);
  integ.StepTo(0.1);
  // L-stable methods damp, but at order 4 and this accuracy the drift stays
  // at the 1e-6 level of the RK-Merson test in model_arm_test.
  EXPECT_NEAR(arm.MechanicalEnergy(integ.state()), e0, 1e-6 * std::max(1.0, std::abs(e0)));
  EXPECT_GT((arm.q(integ.state()) - arm.q(s)).norm(), 0.1);
}

TEST(ArmIntegrator, EditsTakeEffectAtTheNextStep) {
  const Arm& arm = ShippedArm();
  ArmIntegrator a(arm, EquilibratedStart(arm, 0.05)), b(arm, EquilibratedStart(arm, 0.05));
  a.StepTo(0.02);
  b.StepTo(0.02);
  EXPECT_EQ(arm.q(a.state()), arm.q(b.state()));  // same calls, bit-identical
  arm.SetExcitations(b.UpdState(), Eigen::VectorXd::Constant(arm.num_muscles(), 0.8));
  a.StepTo(0.04);
  b.StepTo(0.04);
  EXPECT_GT(arm.activations(b.state()).minCoeff(), arm.activations(a.state()).maxCoeff() + 0.1);
  EXPECT_EQ(b.time(), 0.04);
}

}  // namespace
}  // namespace msk
