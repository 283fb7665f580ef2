// Velocities and accelerations of a trajectory sampled at a constant interval, by one
// consistent finite-difference scheme (second order everywhere):
//   interior k:  q̇ₖ = (qₖ₊₁ − qₖ₋₁)/(2h),          q̈ₖ = (qₖ₊₁ − 2qₖ + qₖ₋₁)/h²
//   first  k=0:  q̇₀ = (−3q₀ + 4q₁ − q₂)/(2h),        q̈₀ = (2q₀ − 5q₁ + 4q₂ − q₃)/h²
//   last   k=n−1: the mirror images.
// Truncation errors: q̇ −h²q⃛/6 (interior), q̈ −h²q⁗/12 (interior), O(h²) at the ends. The
// velocity scheme is exact for quadratics, the acceleration scheme for cubics. Used on the
// IK solution q_d so q̇_d and q̈_d are derivatives of the very samples CMC tracks, not of a
// different (e.g. task-space) signal.
// Input: q [n × m] (n samples ≥ 4, rows = samples), h > 0 [s]; outputs the same shape.
#pragma once

#include <Eigen/Core>

namespace msk {

void DifferentiateSamples(const Eigen::MatrixXd& q, double h, Eigen::MatrixXd* qdot,
                          Eigen::MatrixXd* qddot);

}  // namespace msk
