#include "pipeline/model/moment_arm_sweep.h"

#include <cmath>

#include "pipeline/core/error.h"
#include "pipeline/core/require.h"

namespace msk {

void MomentArmSweepOptions::validate() const {
  RequireInputCount(coordinate >= 0 && coordinate < 5, "sweep/coordinate", "a coordinate index 0..4", coordinate);
  RequireInput(true, "sweep/from", "a finite angle", from);
  RequireInput(from <= to, "sweep/to", "a finite angle >= FROM", to);
  RequireInput(step > 0, "sweep/step", "STEP > 0", step);
  RequireInput((to - from) / step <= 1e6, "sweep/step", "at most a million samples", step);
  if (!base.allFinite()) throw InputError("", "sweep/base", "expected finite angles");
}

MomentArmSweep SweepMomentArms(const Arm& arm, const MomentArmSweepOptions& o) {
  o.validate();
  MomentArmSweep out;
  out.coordinate = o.coordinate;
  const int n = static_cast<int>(std::floor((o.to - o.from) / o.step + 1e-9)) + 1;
  SimTK::State s = arm.DefaultState();
  for (int j = 0; j < n; ++j) {
    Vector5d q = o.base;
    q[o.coordinate] = o.from + j * o.step;
    arm.SetQ(s, q);
    out.q.push_back(q[o.coordinate]);
    out.R.push_back(arm.MomentArms(s));
    out.length.push_back(arm.MuscleTendonLengths(s));
    int degenerate = 0;
    for (int i = 0; i < arm.num_muscles(); ++i) degenerate += arm.MusclePathGeometry(s, i).degenerate ? 1 : 0;
    out.degenerate.push_back(degenerate);
  }
  return out;
}

StepChange MaxStepChange(const MomentArmSweep& sw) {
  StepChange worst;
  for (size_t j = 0; j + 1 < sw.R.size(); ++j) {
    const Eigen::MatrixXd d = (sw.R[j + 1] - sw.R[j]).cwiseAbs();
    Eigen::Index i, c;
    const double v = d.maxCoeff(&i, &c);
    if (v > worst.value) worst = {v, static_cast<int>(i), static_cast<int>(c), static_cast<int>(j)};
  }
  return worst;
}

}  // namespace msk
