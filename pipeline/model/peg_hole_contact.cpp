#include "pipeline/model/peg_hole_contact.h"

#include <algorithm>

#include "pipeline/model/spec_to_simbody.h"

namespace msk {

PegHoleContact::PegHoleContact(const SimTK::MobilizedBody& peg_body,
                               const SimTK::Transform& X_BP, const SimTK::Transform& X_GH,
                               const PegHoleGeometry& geometry,
                               const ContactParameters& params)
    : body_(peg_body), X_BP_(X_BP), X_GH_(X_GH), geometry_(geometry), params_(params) {
  geometry_.validate();
  params_.validate();
}

void PegHoleContact::PegInHole(const SimTK::State& state, Eigen::Matrix3d* R_HP,
                               Eigen::Vector3d* p_H) const {
  const SimTK::Transform X_HP = ~X_GH_ * body_.getBodyTransform(state) * X_BP_;
  const SimTK::Mat33& R = X_HP.R().asMat33();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) (*R_HP)(i, j) = R(i, j);
  *p_H = ToEigen(X_HP.p());
}

PegPose PegHoleContact::Pose(const SimTK::State& state) const {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  PegInHole(state, &R, &p);
  return PoseFromRotation(R, p);
}

void PegHoleContact::realizeTopology(SimTK::State& state) const {
  contacts_cache_ = state.allocateCacheEntry(subsystem_, SimTK::Stage::Position, new SimTK::Value<ContactSet>());
}

void PegHoleContact::realizePosition(const SimTK::State& state) const {
  ContactSet& set = SimTK::Value<ContactSet>::updDowncast(state.updCacheEntry(subsystem_, contacts_cache_)).upd();
  Eigen::Matrix3d R_HP;
  Eigen::Vector3d p_H;
  PegInHole(state, &R_HP, &p_H);
  set.contacts = FindPegHoleContacts(geometry_, params_, R_HP, p_H);
  const SimTK::Transform& X_GB = body_.getBodyTransform(state);
  set.stations_B.clear();
  for (const ContactPoint& c : set.contacts) set.stations_B.push_back(~X_GB * (X_GH_ * ToVec3(c.point)));
}

const PegHoleContact::ContactSet& PegHoleContact::Contacts(const SimTK::State& state) const {
  return SimTK::Value<ContactSet>::downcast(state.getCacheEntry(subsystem_, contacts_cache_)).get();
}

void PegHoleContact::AddForce(const SimTK::State& state, const SimTK::Vec3& station_B, ContactPoint* c) const {
  const SimTK::Vec3 v_G = body_.findStationVelocityInGround(state, station_B);
  const Eigen::Vector3d v_H = ToEigen(~X_GH_.R() * v_G);  // hole is fixed in Ground
  ContactForce(params_, v_H, c);
}

void PegHoleContact::calcForce(const SimTK::State& state,
                               SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                               SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const {
  const ContactSet& set = Contacts(state);
  for (size_t i = 0; i < set.contacts.size(); ++i) {
    ContactPoint c = set.contacts[i];
    AddForce(state, set.stations_B[i], &c);
    const SimTK::Vec3 f_G = X_GH_.R() * ToVec3(c.force);
    body_.applyForceToBodyPoint(state, set.stations_B[i], f_G, body_forces);
  }
}

SimTK::Real PegHoleContact::calcPotentialEnergy(const SimTK::State& state) const {
  Eigen::Matrix3d R_HP;
  Eigen::Vector3d p_H;
  PegInHole(state, &R_HP, &p_H);
  double e = 0;
  for (const ContactPoint& c : FindPegHoleContacts(geometry_, params_, R_HP, p_H))
    e += ContactElasticEnergy(params_, c.depth);
  return e;
}

ContactReport PegHoleContact::Evaluate(const SimTK::State& state) const {
  ContactReport rep;
  const ContactSet& set = Contacts(state);
  rep.contacts = set.contacts;
  for (size_t i = 0; i < rep.contacts.size(); ++i) AddForce(state, set.stations_B[i], &rep.contacts[i]);
  rep.pose = Pose(state);
  const Eigen::Vector3d origin(rep.pose.x, rep.pose.y, rep.pose.z);
  for (const ContactPoint& c : rep.contacts) {
    rep.force += c.force;
    rep.moment += (c.point - origin).cross(c.force);
    rep.max_penetration = std::max(rep.max_penetration, c.depth);
  }
  rep.num_contacts = static_cast<int>(rep.contacts.size());
  rep.touching = rep.num_contacts > 0;
  return rep;
}

PegHoleContact* AddPegHoleContact(SimTK::GeneralForceSubsystem& forces,
                                  const SimTK::MobilizedBody& peg_body,
                                  const SimTK::Transform& X_BP, const SimTK::Transform& X_GH,
                                  const PegHoleGeometry& geometry,
                                  const ContactParameters& params) {
  auto* impl = new PegHoleContact(peg_body, X_BP, X_GH, geometry, params);
  impl->subsystem_ = forces.getMySubsystemIndex();
  SimTK::Force::Custom(forces, impl);  // the force element takes ownership
  return impl;
}

}  // namespace msk
