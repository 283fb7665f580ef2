#include "pipeline/model/peg_hole_geometry.h"

#include <cmath>
#include <sstream>

#include "pipeline/core/error.h"
#include "pipeline/core/require.h"

namespace msk {

void PegHoleGeometry::validate() const {
  RequireInput(peg_radius > 0, "peg_hole/peg_radius", "a radius > 0 [m]", peg_radius);
  RequireInput(peg_length > 0, "peg_hole/peg_length", "a length > 0 [m]", peg_length);
  RequireInput(hole_radius > peg_radius, "peg_hole/hole_radius",
          "a radius > peg_radius (positive clearance) [m]", hole_radius);
  RequireInput(hole_depth > 0, "peg_hole/hole_depth", "a depth > 0 [m]", hole_depth);
  RequireInput(top_face_radius > hole_radius, "peg_hole/top_face_radius",
          "a radius > hole_radius [m]", top_face_radius);
}

double PegHoleGeometry::critical_tilt() const {
  return std::acos(peg_radius / hole_radius);
}

void ContactParameters::validate() const {
  RequireInput(stiffness > 0, "contact/stiffness", "a stiffness > 0 [N/m^1.5]", stiffness);
  RequireInput(dissipation >= 0, "contact/dissipation", "a dissipation >= 0 [s/m]", dissipation);
  RequireInput(mu_dynamic >= 0, "contact/mu_dynamic", "a friction coefficient >= 0", mu_dynamic);
  RequireInput(mu_static >= mu_dynamic, "contact/mu_static",
          "a friction coefficient >= mu_dynamic", mu_static);
  RequireInput(mu_viscous >= 0, "contact/mu_viscous", "a coefficient >= 0 [s/m]", mu_viscous);
  RequireInput(transition_velocity > 0, "contact/transition_velocity",
          "a velocity > 0 [m/s]", transition_velocity);
  RequireInput(capture_depth > 0, "contact/capture_depth", "a depth > 0 [m]", capture_depth);
}

Eigen::Matrix3d RotationFromPose(const PegPose& pose) {
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(pose.theta_x, Eigen::Vector3d::UnitX()) *
       Eigen::AngleAxisd(pose.theta_y, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(pose.theta_z, Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  return R;
}

PegPose PoseFromRotation(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  // R = Rx(a) Ry(b) Rz(c): R(0,2) = sin b, R(1,2) = -sin a cos b,
  // R(2,2) = cos a cos b, R(0,0) = cos b cos c, R(0,1) = -cos b sin c.
  PegPose pose;
  pose.x = p.x();
  pose.y = p.y();
  pose.z = p.z();
  const double sb = std::max(-1.0, std::min(1.0, R(0, 2)));
  pose.theta_y = std::asin(sb);
  pose.theta_x = std::atan2(-R(1, 2), R(2, 2));
  pose.theta_z = std::atan2(-R(0, 1), R(0, 0));
  return pose;
}

ThreePointState AnalyticThreePointContact(const PegHoleGeometry& g, double theta_x,
                                          double theta_y) {
  g.validate();
  if (!std::isfinite(theta_x) || !std::isfinite(theta_y))
    throw InputError("", "theta_x/theta_y", "finite angles [rad]");
  ThreePointState s;
  const double ct = std::cos(theta_x) * std::cos(theta_y);
  if (ct <= 0) throw InputError("", "theta_x/theta_y", "a tilt below 90 degrees");
  // Axis a = (sin ty, -sin tx cos ty, cos tx cos ty); its horizontal part has
  // length sin(theta).
  const Eigen::Vector3d h(std::sin(theta_y), -std::sin(theta_x) * std::cos(theta_y), 0);
  s.tilt = std::acos(std::min(1.0, ct));
  s.critical_tilt = g.critical_tilt();
  if (h.norm() > 0) s.lean_direction = h / h.norm();
  if (!(s.tilt > s.critical_tilt)) return s;  // drops in
  const double r = g.peg_radius, R = g.hole_radius;
  const double c = std::cos(s.tilt), sn = std::sin(s.tilt);
  const double A = r / c - R;
  s.z_c = (c / sn) * (A - std::sqrt(A * A * c * c + (R * R - r * r) * sn * sn));
  s.x_c = A - s.z_c * std::tan(s.tilt);
  s.exists = true;
  s.position = -s.x_c * s.lean_direction;
  s.position.z() = s.z_c;
  return s;
}

}  // namespace msk
