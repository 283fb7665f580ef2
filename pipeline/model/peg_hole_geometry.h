// Peg-hole geometry, contact parameters, peg pose and the analytic
// three-point-contact state (docs/method.md §1-2). Plain Eigen/STL: no Simbody here,
// so other rooms and tests can use it cheaply.
//
// Frames (all SI: m, rad):
//   Hole frame H: origin at the centre of the hole's top surface, z up (out of
//     the hole). The top face is the plane z = 0 for hole_radius <= rho <=
//     top_face_radius (rho = sqrt(x^2 + y^2)); the bore wall is rho = hole_radius
//     for -hole_depth <= z <= 0; the hole bottom is the plane z = -hole_depth.
//   Peg frame P: origin at the centre of the peg's bottom face, z along the peg
//     axis pointing from the bottom face into the peg. The peg is the solid
//     cylinder {x^2 + y^2 <= peg_radius^2, 0 <= z <= peg_length} of P.
//
// Peg pose (PegPose): position (x, y, z) of P's origin in H, and orientation
//   R_HP = Rx(theta_x) * Ry(theta_y) * Rz(theta_z), i.e. body-fixed X-Y-Z Euler
//   angles (rotate about H's x, then about the new y, then about the new z;
//   SimTK's BodyRotationSequence XYZ, Rotation::convertRotationToBodyFixedXYZ).
//   Because theta_z is the last, body-fixed rotation it spins the peg about its
//   own axis and does not change where the axis points:
//     a = R_HP * e_z = (sin(theta_y), -sin(theta_x) cos(theta_y),
//                       cos(theta_x) cos(theta_y)).
//   The tilt of the axis from the hole's z axis is
//     theta = acos(cos(theta_x) cos(theta_y)).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace msk {

// The peg and hole solids. Defaults are the paper's (docs/method.md §1): peg radius
// 37.5 mm, hole radius 37.65 mm (clearance 0.15 mm).
struct PegHoleGeometry {
  double peg_radius = 0.0375;        // r [m]
  double peg_length = 0.12;          // L [m], bottom face to top face
  double hole_radius = 0.03765;      // R [m]
  double hole_depth = 0.08;          // D [m], top surface to hole bottom (>= 0.06)
  double top_face_radius = 0.15;     // outer radius of the top face annulus [m]

  // Throws InputError naming the field (file "" and field "peg_hole/<name>").
  void validate() const;

  double clearance() const { return hole_radius - peg_radius; }
  // theta* = acos(r / R): below this tilt the peg's cross-section at the top
  // surface fits into the mouth and no three-point state exists (docs/method.md §2).
  double critical_tilt() const;
};

// Hunt-Crossley normal force and regularised Coulomb/Stribeck friction
// (docs/design.md §6; defaults: mu_s 0.15, mu_d 0.1, mu_v 0 from docs/method.md §1).
//   normal:   f_n = k delta^1.5 (1 + 1.5 c d(delta)/dt), clamped at f_n >= 0
//   friction: |f_t| = f_n [min(v/v_t, 1) (mu_d + 2 (mu_s - mu_d)/(1 + (v/v_t)^2))
//                          + mu_v v],   opposite to the slip velocity
// (the same regularisation as Simbody's HuntCrossleyForce: |f_t|/f_n rises
// from 0 to mu_s at v = v_t and falls towards mu_d for v >> v_t).
struct ContactParameters {
  double stiffness = 1e11;           // k [N/m^1.5]
  double dissipation = 2.0;          // c [s/m]
  double mu_static = 0.15;           // mu_s [-]
  double mu_dynamic = 0.1;           // mu_d [-]
  double mu_viscous = 0.0;           // mu_v [s/m]
  double transition_velocity = 1e-3; // v_t [m/s]
  // Largest penetration the feature classification is meant for [m]. A point
  // is only attributed to a face whose depth does not exceed its depth below a
  // neighbouring face by more than this (see peg_hole_contact_points.h).
  // Must be far above any real penetration and far below the geometry.
  double capture_depth = 5e-4;

  void validate() const;
};

// Peg pose in the hole frame (SI: m, rad; Euler convention in the file header).
struct PegPose {
  double x = 0, y = 0, z = 0;
  double theta_x = 0, theta_y = 0, theta_z = 0;
};

// R_HP = Rx(theta_x) Ry(theta_y) Rz(theta_z).
Eigen::Matrix3d RotationFromPose(const PegPose& pose);
// Inverse of RotationFromPose for |theta_y| < pi/2 (the gimbal lock of XYZ is
// at theta_y = +-pi/2). p_H: bottom-face centre in H [m].
PegPose PoseFromRotation(const Eigen::Matrix3d& R_HP, const Eigen::Vector3d& p_H);

// The analytic three-point-contact state (docs/method.md §2) for a peg with fixed
// orientation (theta_x, theta_y; theta_z has no effect) pushed down onto the
// hole: the bottom of the ARIE "bowl".
//
// With tilt theta and A = r/cos(theta) - R:
//   z_c = (cos(theta)/sin(theta)) [A - sqrt(A^2 cos^2(theta) + (R^2 - r^2) sin^2(theta))]
//   x_c = A - z_c tan(theta)
// Meaning (derived in docs/contact.md §2): z_c is the height of the
// bottom-face centre above the top surface (< 0 below 23.87 deg tilt, > 0
// above), and x_c (> 0) is the horizontal
// distance of the bottom-face centre from the hole axis, measured AGAINST the
// lean direction h of the peg axis (h = horizontal part of a, normalised; the
// peg's lowest rim point lies on the +h side). So the settled centre is
//   (x, y) = -x_c h,  z = z_c.
// Tilt about x only (theta_y = 0): h = (0, -sign(theta_x), 0), so theta_x > 0
//   settles at y = +x_c, theta_x < 0 at y = -x_c (x = 0).
// Tilt about y only (theta_x = 0): h = (sign(theta_y), 0, 0), so theta_y > 0
//   settles at x = -x_c, theta_y < 0 at x = +x_c (y = 0).
// The three contacts: the peg's side generator on the +h side touches the
// hole's top edge at +h R (side on edge), and the peg's bottom rim crosses the
// top edge at two points (rim on edge, edge against edge).
struct ThreePointState {
  bool exists = false;     // false: theta <= theta*, the peg drops in
  double tilt = 0;         // theta [rad]
  double critical_tilt = 0;// theta* [rad]
  double x_c = 0, z_c = 0; // docs/method.md's quantities [m] (valid when exists)
  Eigen::Vector3d lean_direction = Eigen::Vector3d::Zero();  // h (unit, horizontal)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();        // (-x_c h, z_c) in H [m]
};

// Throws InputError if geometry is invalid or the tilt is >= 90 degrees.
ThreePointState AnalyticThreePointContact(const PegHoleGeometry& geometry,
                                          double theta_x, double theta_y);

}  // namespace msk
