// The shipped arm (datasets/models/arm16.json through DefaultModelPath()), built once per test
// process, and the start the simulation tests share. One Arm per thread (Simbody's cache
// checks): the tests that use this one run on the test's own thread.
#pragma once

#include <Eigen/Core>

#include "pipeline/model/arm.h"
#include "pipeline/model/model_spec.h"

namespace msk::testing {

inline const Arm& ShippedArm() {
  static const Arm arm(LoadModelSpec(DefaultModelPath()));
  return arm;
}

// The default pose with every excitation and activation at u and the fibres in equilibrium
// (Eq. 4): the arm sags from there, and with contact on the peg meets the bore wall.
inline SimTK::State EquilibratedStart(const Arm& arm, double u) {
  SimTK::State s = arm.DefaultState();
  arm.SetExcitations(s, Eigen::VectorXd::Constant(arm.num_muscles(), u));
  arm.SetActivations(s, Eigen::VectorXd::Constant(arm.num_muscles(), u));
  arm.EquilibrateMuscles(s);
  return s;
}

}  // namespace msk::testing
