// How each muscle turns the peg at a state: the angular acceleration of the peg's θx and θy
// per unit activation of each muscle, with every other force as it is,
//   E = J_θ · B_m · diag(∂F/∂a)    [2 × n_muscles, rad/s² per unit activation]
// J_θ = ∂(θx, θy)/∂q (rows 3–4 of Arm::PegPoseJacobian), B_m = ∂q̈/∂F (the acceleration map,
// docs/design.md §6) and ∂F/∂a the tendon force's slope in activation of the equilibrium model at the
// state's fiber lengths (thelen_muscle.h ActuationAtState). msk-cmc records it at the first
// sample of every movement; msk-synergies uses it to tell which synergy of a DoF turns the peg
// in its + direction ("effect" ordering, docs/synergies.md).
#pragma once

#include <Eigen/Core>

#include "pipeline/model/arm.h"

namespace msk {

// At (q, q̇) with activations a [n_m] (fibers put in equilibrium).
Eigen::MatrixXd OrientationEffect(const Arm& arm, const Vector5d& q, const Vector5d& qdot, const Eigen::VectorXd& a);

}  // namespace msk
