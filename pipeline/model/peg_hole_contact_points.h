// Analytic peg-hole contact detection and the per-contact force law
// (docs/design.md §6, docs/contact.md). Plain Eigen, no Simbody, so it can be
// tested and reused alone; PegHoleContact (peg_hole_contact.h) wraps it as a
// SimTK::Force::Custom.
//
// The peg is a sharp-edged cylinder, the hole block has a sharp top edge. Each
// contact is one point with a depth delta and a unit normal n (the direction
// in which the hole pushes the peg). Contacts come from local extrema of
// smooth depth functions along the two sharp edges, plus the edge-on-edge
// crossings, so none depends on a sampling density:
//   kRimTopFace    lowest point of the peg's bottom rim below the top face
//                  (z = 0, rho >= R); n = +z, delta = -z.
//   kRimWall       rim point of locally largest rho below the top surface;
//                  n = -e_rho, delta = rho - R.
//   kRimBottom     lowest rim point below the hole bottom; n = +z.
//   kEdgeSide      point of the hole's top edge circle (rho = R, z = 0) locally
//                  closest to the peg axis and inside the peg; n = -(outward
//                  normal of the peg side there), delta = r - d.
//   kEdgeBottomFace edge point highest above the peg's bottom face plane and
//                  inside the peg; n = peg axis a, delta = s.
//   kEdgeEdge      the peg's bottom rim crossing the hole's top edge: the
//                  common perpendicular of the two circles (Newton), valid
//                  when the two edges interlock, i.e. n lies in both edges'
//                  normal cones (n.z >= 0, n.e_rho <= 0 for the hole edge;
//                  n.a >= 0, n.e_r <= 0 for the peg rim; the Gauss-map test of
//                  edge-edge contact for convex edges); delta = |Q - P|.
//   kDeepPenetration safety net, only for depths beyond capture_depth (a large
//                  implicit step that lands inside the solids, where the
//                  classification above no longer applies): the deepest of 64
//                  rim / edge samples inside the other solid, along the
//                  normal of its nearest face, so the step sees a huge force
//                  and is rejected instead of passing through the hole block.
// Rim-plane contacts add two companion points at +-120 degrees along the rim
// when they also penetrate, so a level peg standing on a plane is carried by
// a tripod instead of one jumping point; on a tilted rim they stay clear.
// A point is attributed to a face only if its depth there does not exceed its
// depth below the neighbouring face of the same edge by more than
// ContactParameters::capture_depth (this keeps, e.g., the deep peg-axis-side
// of the edge circle from being read as a bottom-face penetration).
// Not modelled (documented in docs/contact.md): the peg's top rim, the peg's
// side against the top face (peg lying down), the outer rim of the top face.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "pipeline/model/peg_hole_geometry.h"

namespace msk {

enum class ContactFeature {
  kRimTopFace,
  kRimWall,
  kRimBottom,
  kEdgeSide,
  kEdgeBottomFace,
  kEdgeEdge,
  kDeepPenetration,
};

struct ContactPoint {
  ContactFeature feature = ContactFeature::kRimTopFace;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // contact point in H [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(); // unit, force direction on peg, in H
  double depth = 0;                                  // delta > 0 [m]
  // Filled by ContactForce():
  double normal_force = 0;                           // f_n >= 0 [N]
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // total force on peg in H [N]
  double slip_speed = 0;                             // |v_t| [m/s]
};

// All penetrating contacts for the peg at pose (R_HP, p_H) in the hole frame.
// R_HP: peg frame axes in H (3x3, orthonormal); p_H: bottom-face centre in H [m].
std::vector<ContactPoint> FindPegHoleContacts(const PegHoleGeometry& geometry,
                                              const ContactParameters& params,
                                              const Eigen::Matrix3d& R_HP,
                                              const Eigen::Vector3d& p_H);

// Fills normal_force, force and slip_speed of `c` from the Hunt-Crossley and
// friction laws of ContactParameters. v_H: velocity of the peg's material point
// at c.point relative to the (fixed) hole, in H [m/s].
void ContactForce(const ContactParameters& params, const Eigen::Vector3d& v_H,
                  ContactPoint* c);

// Friction coefficient |f_t|/f_n at slip speed v [m/s] (law in ContactParameters).
double FrictionCoefficient(const ContactParameters& params, double v);

// Elastic potential energy of one contact, k delta^2.5 / 2.5 [J].
double ContactElasticEnergy(const ContactParameters& params, double depth);

}  // namespace msk
