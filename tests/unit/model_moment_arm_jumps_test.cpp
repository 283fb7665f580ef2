// No jumps: along every coordinate over the model's whole range, in 0.5°
// steps, no moment arm of any muscle changes by more than 1 mm between
// neighbouring samples (issue 11), from the task and insertion postures and
// from a grid of postures spanning the ranges. A C¹ path changes by O(step).
// Fixed since the first version of this test: BIClong about shoulder
// rotation at 86.6° (its sphere took the shorter great circle, which switched
// sides; now the source ellipsoid with its quadrant), PQ at 64.5-65° of
// pronation (the fixed winding sense forced a 270° wrap when the line crossed
// the PQ2 axis beyond PQ-P2; now the shorter side), ECRL at elbow 14-17°
// (Newton of the old ellipsoid solve converged to a non-geodesic).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "pipeline/core/error.h"
#include "pipeline/core/units.h"
#include "pipeline/model/moment_arm_sweep.h"
#include "tests/common/shipped_arm.h"

namespace msk {
namespace {

using testing::ShippedArm;

// The one jump left, documented in docs/model.md §9: below ~17° of elbow
// flexion in supination (the curve elbow ≈ 0.21·(−10° − pro_sup)) the taut
// string of ECRL over the anterior (+x) face of Elbow_PT_ECRL ceases to exist
// (it merges with a saddle) and the path snaps to the posterior face; the
// elbow moment arm steps from −0.5…−4 mm to −14…−16 mm. Region of the sample a step
// starts from: elbow <= 18°, pro_sup <= −8°. Muscle, moment-arm coordinate
// (−1: any).
struct KnownJump { const char* muscle; int coordinate; double elbow_max_deg, pro_sup_max_deg; const char* why; };
const KnownJump kKnownJumps[] = {
    {"ECRL", -1, 18, -8, "the +x taut string over Elbow_PT_ECRL ends (fold) at low flexion in supination"},
};

void ExpectNoJumps(const Vector5d& base, const std::string& label) {
  const Arm& arm = ShippedArm();
  for (int k = 0; k < 5; ++k) {
    MomentArmSweepOptions o;
    o.coordinate = k;
    o.from = arm.spec().coordinates[k].range_min;
    o.to = arm.spec().coordinates[k].range_max;
    o.step = 0.5 * kRadPerDeg;
    o.base = base;
    const MomentArmSweep sw = SweepMomentArms(arm, o);
    // A step of a known jump's muscle and coordinate that starts inside its
    // region is skipped; every other step must stay under 1 mm.
    const auto names = arm.muscle_names();
    StepChange worst;
    for (size_t j = 0; j + 1 < sw.q.size(); ++j) {
      Vector5d q = base;
      q[k] = sw.q[j];
      for (int i = 0; i < arm.num_muscles(); ++i)
        for (int c = 0; c < 5; ++c) {
          bool known = false;
          for (const auto& kj : kKnownJumps)
            known |= names[i] == kj.muscle && (kj.coordinate == c || kj.coordinate < 0) &&
                     q[1] <= kj.elbow_max_deg * kRadPerDeg && q[2] <= kj.pro_sup_max_deg * kRadPerDeg;
          const double d = std::abs(sw.R[j + 1](i, c) - sw.R[j](i, c));
          if (!known && d > worst.value) worst = {d, i, c, static_cast<int>(j)};
        }
    }
    EXPECT_LE(worst.value, 0.001) << label << ": " << arm.muscle_names()[worst.muscle] << " about "
                                  << kArmCoordinateNames[worst.coordinate] << " jumps " << worst.value * 1000
                                  << " mm between " << sw.q[worst.sample] / kRadPerDeg << " and "
                                  << sw.q[worst.sample + 1] / kRadPerDeg << " deg of " << kArmCoordinateNames[k];
  }
}

TEST(MomentArmJumps, NoneFromTheTaskPosture) {
  Vector5d q;
  q << -43 * kRadPerDeg, 35 * kRadPerDeg, 28 * kRadPerDeg, -3 * kRadPerDeg, 50 * kRadPerDeg;
  ExpectNoJumps(q, "task posture");
}

TEST(MomentArmJumps, NoneFromTheInsertionPosture) {
  Vector5d q;
  for (int k = 0; k < 5; ++k) q[k] = ShippedArm().spec().insertion_posture[k];
  ExpectNoJumps(q, "insertion posture");
}

TEST(MomentArmJumps, NoneFromAGridOverTheRanges) {
  // shoulder_rot, elbow, pro_sup at their extremes and middles, the wrist at
  // alternate corners: every coordinate swept from each of these 27 postures.
  int n = 0;
  for (double sh : {-90.0, 0.0, 90.0})
    for (double el : {0.0, 45.0, 130.0})
      for (double ps : {-90.0, 0.0, 90.0}) {
        const bool odd = (n++ % 2) != 0;
        Vector5d q;
        q << sh * kRadPerDeg, el * kRadPerDeg, ps * kRadPerDeg, (odd ? 25.0 : -10.0) * kRadPerDeg, (odd ? 70.0 : -70.0) * kRadPerDeg;
        ExpectNoJumps(q, "posture " + std::to_string(sh) + ", " + std::to_string(el) + ", " + std::to_string(ps));
      }
}

TEST(MomentArmJumps, TheKnownJumpIsReal) {
  // The documented ECRL jump is where the table says: elbow swept at pro_sup
  // −60°, the elbow moment arm changes by > 5 mm in one step near 10.75°.
  const Arm& arm = ShippedArm();
  MomentArmSweepOptions o;
  o.coordinate = 1;
  o.from = 0;
  o.to = 30 * kRadPerDeg;
  o.step = 0.5 * kRadPerDeg;
  o.base << -43 * kRadPerDeg, 0, -60 * kRadPerDeg, -3 * kRadPerDeg, 50 * kRadPerDeg;
  const MomentArmSweep sw = SweepMomentArms(arm, o);
  int ecrl = -1;
  for (int i = 0; i < arm.num_muscles(); ++i)
    if (arm.muscle_names()[i] == "ECRL") ecrl = i;
  double worst = 0, at = -1;
  for (size_t j = 0; j + 1 < sw.q.size(); ++j) {
    const double d = std::abs(sw.R[j + 1](ecrl, 1) - sw.R[j](ecrl, 1));
    if (d > worst) worst = d, at = sw.q[j] / kRadPerDeg;
  }
  EXPECT_GT(worst, 0.005);
  EXPECT_GT(at, 9.0);
  EXPECT_LT(at, 12.5);
  // Posterior face below the fold (extensor), anterior above (flexor).
  EXPECT_LT(sw.R.front()(ecrl, 1), -0.010);
  EXPECT_GT(sw.R.back()(ecrl, 1), 0.0);
}

TEST(MomentArmSweep, OptionsValidate) {
  MomentArmSweepOptions o;
  o.from = 1;
  o.to = 0;
  EXPECT_THROW(o.validate(), InputError);
  o.to = 2;
  o.step = 0;
  EXPECT_THROW(o.validate(), InputError);
  o.step = 0.1;
  EXPECT_NO_THROW(o.validate());
}

}  // namespace
}  // namespace msk
