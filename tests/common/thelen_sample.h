// The Thelen 2003 muscle the muscle-curve tests share: F0 = 500 N, l_opt = 0.1 m,
// l_ts = 0.2 m and the given pennation at l_opt (rad); every other constant at
// ThelenParameters' defaults (OpenSim 4's).
#pragma once

#include "pipeline/model/thelen_muscle.h"

namespace msk::testing {

inline ThelenParameters SampleMuscle(double pennation_at_optimal = 0.0) {
  ThelenParameters p;
  p.max_isometric_force = 500.0;
  p.optimal_fiber_length = 0.1;
  p.tendon_slack_length = 0.2;
  p.pennation_angle_at_optimal = pennation_at_optimal;
  return p;
}

}  // namespace msk::testing
