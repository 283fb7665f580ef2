// An analytic 5-DoF stand-in for the arm: a SerialChainKinematics with the arm's coordinate
// names [shoulder_rot, elbow_flexion, pro_sup, deviation, flexion] and a hand holding the peg
// upright with its bottom-face centre at (0, 40, 50) mm at q = 0 (hole frame, m, rad). Its
// geometry is made up (not the MoBL model): the forearm slopes down along +y, rotations of
// the peg about the hole's x and y axes come mostly from wrist flexion and pro/supination,
// and the paper's initial state (docs/method.md §6) is reachable near q = 0. Used by tests and
// benchmarks of IK and the movement planner, where an exact FK/Jacobian is the oracle.
#pragma once

#include "pipeline/kinematics/serial_chain.h"

namespace msk {

SerialChainKinematics ReferenceArmChain();

}  // namespace msk
