// Peg-hole contact as a SimTK::Force::Custom (docs/design.md §6, docs/contact.md).
// The contact set and the per-contact law are in peg_hole_contact_points.h;
// this class only maps frames and applies the forces to the peg's body.
//
// Usage (any mobilized body; e.g. the hand body that the peg is welded to):
//   auto* contact = msk::AddPegHoleContact(forces, hand, X_BP, X_GH, geom, prm);
//   ... contact->Evaluate(state)  (state realised to Velocity)
// The returned pointer is owned by the Force::Custom element (and so by the
// System); it stays valid for the System's lifetime.
#pragma once

#include "pipeline/model/simbody_guard.h"

#include <Eigen/Core>
#include <vector>

#include "pipeline/model/peg_hole_contact_points.h"
#include "pipeline/model/peg_hole_geometry.h"

namespace msk {

// What the contact does to the peg in one state. Hole frame H, SI units.
struct ContactReport {
  PegPose pose;                                      // peg pose in H (m, rad)
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // total contact force on the peg [N]
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // about the bottom-face centre [N m]
  bool touching = false;                             // any contact with depth > 0
  double max_penetration = 0;                        // largest contact depth [m]
  int num_contacts = 0;                              // active contact points
  std::vector<ContactPoint> contacts;                // each with its force filled in
};

class PegHoleContact : public SimTK::Force::Custom::Implementation {
 public:
  // peg_body: the body that carries the peg; X_BP: peg frame P in that body's
  // frame B; X_GH: hole frame H in Ground. Validates geometry and params
  // (InputError).
  PegHoleContact(const SimTK::MobilizedBody& peg_body, const SimTK::Transform& X_BP,
                 const SimTK::Transform& X_GH, const PegHoleGeometry& geometry,
                 const ContactParameters& params);

  // Contact set, forces and peg pose. State realised to Velocity.
  ContactReport Evaluate(const SimTK::State& state) const;
  // Peg pose in H (state realised to Position).
  PegPose Pose(const SimTK::State& state) const;

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces,
                 SimTK::Vector& mobility_forces) const override;
  // Elastic energy sum k delta^1.5 dδ = k delta^2.5 / 2.5 over the contacts [J]
  // (the dissipative and friction parts are not potential).
  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;
  bool dependsOnlyOnPositions() const override { return false; }
  // The contact set depends on the pose only: found at the Position stage
  // (cached in the State), so a change of the speeds alone (the speed columns
  // of a finite-difference Jacobian) reuses it.
  void realizeTopology(SimTK::State& state) const override;
  void realizePosition(const SimTK::State& state) const override;

  const PegHoleGeometry& geometry() const { return geometry_; }
  const ContactParameters& params() const { return params_; }

 private:
  // Pose of P in H from the state (realised to Position).
  void PegInHole(const SimTK::State& state, Eigen::Matrix3d* R_HP, Eigen::Vector3d* p_H) const;
  // The contacts (without forces) and the station of each in B.
  struct ContactSet {
    std::vector<ContactPoint> contacts;
    std::vector<SimTK::Vec3> stations_B;
  };
  const ContactSet& Contacts(const SimTK::State& state) const;
  // c with its force filled in; station_B: its station in B.
  void AddForce(const SimTK::State& state, const SimTK::Vec3& station_B, ContactPoint* c) const;
  friend PegHoleContact* AddPegHoleContact(SimTK::GeneralForceSubsystem&, const SimTK::MobilizedBody&,
                                           const SimTK::Transform&, const SimTK::Transform&,
                                           const PegHoleGeometry&, const ContactParameters&);

  SimTK::MobilizedBody body_;
  SimTK::Transform X_BP_, X_GH_;
  PegHoleGeometry geometry_;
  ContactParameters params_;
  SimTK::SubsystemIndex subsystem_;  // of the force subsystem (set by AddPegHoleContact)
  mutable SimTK::CacheEntryIndex contacts_cache_;
};

// Creates the Force::Custom element in `forces` and returns its implementation.
PegHoleContact* AddPegHoleContact(SimTK::GeneralForceSubsystem& forces,
                                  const SimTK::MobilizedBody& peg_body,
                                  const SimTK::Transform& X_BP, const SimTK::Transform& X_GH,
                                  const PegHoleGeometry& geometry,
                                  const ContactParameters& params);

}  // namespace msk
