// The model spec's plain arrays (model_spec.h) as Simbody types: one conversion
// for the arm, the wrist, the muscle paths and the tests; and Simbody's Vec3 to and from
// Eigen, the type of the kinematics and the contact.
#pragma once

#include "pipeline/model/simbody_guard.h"

#include <Eigen/Core>

#include "pipeline/model/model_spec.h"

namespace msk {

inline SimTK::Vec3 ToVec3(const Vec3d& v) { return SimTK::Vec3(v[0], v[1], v[2]); }

inline SimTK::Rotation ToRotation(const Mat3d& m) {
  SimTK::Mat33 R;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) R(i, k) = m[i][k];
  return SimTK::Rotation(R, true);
}

// p_parent = rotation · p_child + origin (FrameTransform's convention).
inline SimTK::Transform ToTransform(const FrameTransform& f) { return SimTK::Transform(ToRotation(f.rotation), ToVec3(f.origin)); }

inline SimTK::Vec3 ToVec3(const Eigen::Vector3d& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d ToEigen(const SimTK::Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

}  // namespace msk
