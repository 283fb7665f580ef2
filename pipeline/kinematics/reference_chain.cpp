#include "pipeline/kinematics/reference_chain.h"

namespace msk {

SerialChainKinematics ReferenceArmChain() {
  // Shoulder above and behind the hole, forearm sloping down along +y to the wrist, the peg
  // held 4 cm in front of and 7 cm below the wrist centre. Shoulder, elbow and wrist flexion
  // turn about (nearly) parallel x axes through three non-collinear pivots, a planar 3R chain
  // that sets y, z and θx; pro/supination (forearm axis) sets θy and deviation (≈ z at the
  // wrist, with the peg off its axis) sets x. So the 5x5 Jacobian of x, y, z, θx, θy is
  // well conditioned around q = 0, and with shoulder and elbow held the wrist still sets
  // θx, θy, θz. Axes are tilted a little so no coordinate is special.
  const Eigen::Vector3d shoulder(0.0, -0.25, 0.45), elbow(0.0, -0.22, 0.18), wrist(0.0, 0.0, 0.12);
  std::vector<RevoluteJoint> j(5);
  j[0] = {"shoulder_rot", Eigen::Vector3d(1.0, 0.05, 0.1), shoulder, -1.2, 1.2};
  j[1] = {"elbow_flexion", Eigen::Vector3d(1.0, 0.1, -0.05), elbow, -1.0, 1.4};
  j[2] = {"pro_sup", wrist - elbow, wrist, -1.4, 1.4};
  j[3] = {"deviation", Eigen::Vector3d(0.1, -0.1, 1.0), wrist, -0.6, 0.6};
  j[4] = {"flexion", Eigen::Vector3d(1.0, 0.0, 0.1), wrist, -1.2, 1.2};
  Eigen::Isometry3d home = Eigen::Isometry3d::Identity();
  home.translation() = Eigen::Vector3d(0.0, 0.04, 0.05);
  return SerialChainKinematics(j, home);
}

}  // namespace msk
