// The coupled 2-dof wrist of the source model (radiocarpal + wrist_hand
// joints, docs/method.md §1, docs/model.md "Wrist"), as one Simbody mobilizer with
// no constraints, so q̈ = M⁻¹(τ − c) holds for the whole arm (CMC needs that).
//
// Coordinates u = (dev, flex) [rad]. Frames: F = wrist centre fixed in the
// radius (axes of the radius), P = proximal_row, M = hand (body frame).
//   R_FP = Rot(a1, dev)·Rot(a3, k·flex)                     (radiocarpal)
//   p_FM = R_FP·p_off                                       (hand origin)
//   R_FM = R_FP·Rot(b1, g(dev))·Rot(b2, k2·flex)            (wrist_hand)
// with g the SimmSpline coupling. Angular velocities (all expressed in F):
//   ω_P = a1·ḋ + k·e3·ḟ,           e3 = Rot(a1,dev)·a3
//   ω_M = ω_P + g'(dev)·c1·ḋ + k2·c2·ḟ,  c1 = R_FP·b1, c2 = R_FP·Rot(b1,g)·b2
//   v_M = ω_P × r,                  r = p_FM
// H = [∂(ω_M, v_M)/∂(ḋ, ḟ)] (6×2) and HDot = dH/dt (taken in F) in closed form.
#pragma once

#include "pipeline/model/simbody_guard.h"

#include "pipeline/model/model_spec.h"
#include "pipeline/model/simm_spline.h"

namespace msk {

class CoupledWrist {
 public:
  explicit CoupledWrist(const CoupledWristSpec& spec);
  CoupledWrist(const CoupledWrist& other);  // a new memo identity
  CoupledWrist& operator=(const CoupledWrist&) = delete;

  struct Kinematics {
    SimTK::Rotation R_FP;   // proximal_row in F
    SimTK::Transform X_FM;  // hand in F
    SimTK::Vec3 w_dev, w_flex;       // ω_P per unit ḋ, ḟ [rad/rad], in F
    SimTK::SpatialVec H_dev, H_flex; // columns of H: V_FM per unit ḋ, ḟ, in F
  };
  // Memoised: one slot per thread, keyed by this object's id and (dev, flex)
  // (another wrist's call evicts it, coupled_wrist.cpp). Simbody asks
  // for X_FM, H and Hᵀ of the same q ~9 times per realisation (and the arm's
  // frames once more); a pure function, so the memo returns the same bits.
  Kinematics Evaluate(double dev, double flex) const;
  // The two columns of HDot = dH/dt at (q, q̇) = ((dev, flex), (ddev, dflex)),
  // in F [rad/s, m/s per unit rate]; HDot·q̇ is the bias acceleration A0_FM.
  struct HDotColumns { SimTK::SpatialVec dev, flex; };
  HDotColumns EvaluateHDot(double dev, double flex, double ddev, double dflex) const;  // memoised likewise

  const CoupledWristSpec& spec() const { return spec_; }

 private:
  CoupledWristSpec spec_;
  SimTK::UnitVec3 a1_, a3_, b1_, b2_;
  SimTK::Vec3 p_off_;
  SimmSpline g_;
  // Identifies this object in the thread-local memos (never reused, unlike an
  // address).
  unsigned long id_;
  Kinematics Compute(double dev, double flex) const;
  HDotColumns ComputeHDot(double dev, double flex, double ddev, double dflex) const;
};

// Simbody MobilizedBody::Custom implementation of CoupledWrist (nq = nu = 2).
class CoupledWristMobilizer : public SimTK::MobilizedBody::Custom::Implementation {
 public:
  CoupledWristMobilizer(SimTK::SimbodyMatterSubsystem& matter, const CoupledWrist& wrist);
  Implementation* clone() const override { return new CoupledWristMobilizer(*this); }
  SimTK::Transform calcMobilizerTransformFromQ(const SimTK::State& s, int nq, const SimTK::Real* q) const override;
  SimTK::SpatialVec multiplyByHMatrix(const SimTK::State& s, int nu, const SimTK::Real* u) const override;
  void multiplyByHTranspose(const SimTK::State& s, const SimTK::SpatialVec& F, int nu, SimTK::Real* f) const override;
  SimTK::SpatialVec multiplyByHDotMatrix(const SimTK::State& s, int nu, const SimTK::Real* u) const override;
  void multiplyByHDotTranspose(const SimTK::State& s, const SimTK::SpatialVec& F, int nu, SimTK::Real* f) const override;
  // Where this mobilizer's (dev, flex) sit in the State's q and u (the owner
  // sets them after realizeTopology); until then they are read by getQ/getU.
  void SetStateIndices(int first_q, int first_u);

 private:
  void ReadQ(const SimTK::State& s, double q[2]) const;
  void ReadU(const SimTK::State& s, double u[2]) const;
  CoupledWrist wrist_;
  int first_q_ = -1, first_u_ = -1;
};

}  // namespace msk
