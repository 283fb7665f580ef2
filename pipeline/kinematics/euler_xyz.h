// Body-fixed X-Y-Z Euler angles, the orientation convention of the peg pose
// (pose_kinematics.h): R = Rx(θx)·Ry(θy)·Rz(θz).
//   R = [ cy·cz,             −cy·sz,             sy    ]
//       [ cx·sz + sx·sy·cz,   cx·cz − sx·sy·sz,  −sx·cy ]
//       [ sx·sz − cx·sy·cz,   sx·cz + cx·sy·sz,   cx·cy ]
// Angular velocity in the reference frame: ω = E(θ)·θ̇ with
//   E = [ex, Rx(θx)·ey, Rx(θx)·Ry(θy)·ez] = [[1, 0, sy], [0, cx, −sx·cy], [0, sx, cx·cy]],
// det E = cos θy: singular (gimbal lock) at θy = ±90°, far from every pose msk uses.
#pragma once

#include <Eigen/Core>

namespace msk {

// θ = (θx, θy, θz) [rad] → rotation matrix.
Eigen::Matrix3d RotationFromEulerXyz(const Eigen::Vector3d& theta);
// Rotation matrix → θ with θy ∈ [−π/2, π/2], θx, θz ∈ (−π, π].
Eigen::Vector3d EulerXyzFromRotation(const Eigen::Matrix3d& rotation);
// E(θ) above: ω = E·θ̇.
Eigen::Matrix3d EulerXyzRateMatrix(const Eigen::Vector3d& theta);

}  // namespace msk
