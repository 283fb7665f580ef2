#include "pipeline/kinematics/euler_xyz.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace msk {

Eigen::Matrix3d RotationFromEulerXyz(const Eigen::Vector3d& theta) {
  return (Eigen::AngleAxisd(theta[0], Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(theta[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(theta[2], Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

Eigen::Vector3d EulerXyzFromRotation(const Eigen::Matrix3d& r) {
  // asin loses accuracy near ±1; atan2 of (sy, cy) does not.
  const double sy = std::clamp(r(0, 2), -1.0, 1.0);
  const double cy = std::hypot(r(1, 2), r(2, 2));
  return Eigen::Vector3d(std::atan2(-r(1, 2), r(2, 2)), std::atan2(sy, cy),
                         std::atan2(-r(0, 1), r(0, 0)));
}

Eigen::Matrix3d EulerXyzRateMatrix(const Eigen::Vector3d& theta) {
  const double sx = std::sin(theta[0]), cx = std::cos(theta[0]);
  const double sy = std::sin(theta[1]), cy = std::cos(theta[1]);
  Eigen::Matrix3d e;
  e << 1, 0, sy,
       0, cx, -sx * cy,
       0, sx, cx * cy;
  return e;
}

}  // namespace msk
