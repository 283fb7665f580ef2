#include "pipeline/model/coupled_wrist.h"

#include <atomic>
#include <cstring>

#include "pipeline/model/spec_to_simbody.h"

namespace msk {
namespace {
SimTK::Rotation AxisRotation(double angle, const SimTK::UnitVec3& axis) { return SimTK::Rotation(angle, axis); }

unsigned long NextId() {
  static std::atomic<unsigned long> next{1};
  return next++;
}

// One slot per thread (per function), keyed by the owner's id and the
// arguments compared bitwise: thread-local so that Arms in different threads
// never share it. Another CoupledWrist's call evicts the entry (a recompute,
// never a wrong value).
template <int N, class Value>
struct Memo {
  unsigned long id = 0;
  double key[N];
  Value value;
  template <class F>
  const Value& Get(unsigned long owner, const double (&args)[N], const F& compute) {
    if (id != owner || std::memcmp(key, args, sizeof key) != 0) {
      value = compute();
      std::memcpy(key, args, sizeof key);
      id = owner;
    }
    return value;
  }
};
}  // namespace

CoupledWrist::CoupledWrist(const CoupledWristSpec& spec)
    : spec_(spec),
      a1_(ToVec3(spec.radiocarpal_deviation_axis)),
      a3_(ToVec3(spec.radiocarpal_flexion_axis)),
      b1_(ToVec3(spec.hand_deviation_axis)),
      b2_(ToVec3(spec.hand_flexion_axis)),
      p_off_(ToVec3(spec.hand_origin_in_proximal_row)),
      g_(spec.hand_deviation_coupling_x, spec.hand_deviation_coupling_y),
      id_(NextId()) {}

CoupledWrist::CoupledWrist(const CoupledWrist& o)
    : spec_(o.spec_), a1_(o.a1_), a3_(o.a3_), b1_(o.b1_), b2_(o.b2_), p_off_(o.p_off_), g_(o.g_), id_(NextId()) {}

CoupledWrist::Kinematics CoupledWrist::Evaluate(double dev, double flex) const {
  thread_local Memo<2, Kinematics> memo;
  return memo.Get(id_, {dev, flex}, [&] { return Compute(dev, flex); });
}

CoupledWrist::HDotColumns CoupledWrist::EvaluateHDot(double dev, double flex, double ddev, double dflex) const {
  thread_local Memo<4, HDotColumns> memo;
  return memo.Get(id_, {dev, flex, ddev, dflex}, [&] { return ComputeHDot(dev, flex, ddev, dflex); });
}

CoupledWrist::Kinematics CoupledWrist::Compute(double dev, double flex) const {
  const double k = spec_.radiocarpal_flexion_ratio, k2 = spec_.hand_flexion_ratio;
  const SimTK::Rotation R1 = AxisRotation(dev, a1_);
  const SimTK::Rotation R_FP = R1 * AxisRotation(k * flex, a3_);
  const SimTK::Rotation R_Pb = AxisRotation(g_.Value(dev), b1_);
  const SimTK::Rotation R_FM = R_FP * R_Pb * AxisRotation(k2 * flex, b2_);
  const SimTK::Vec3 r = R_FP * p_off_;
  const SimTK::Vec3 e3 = R1 * SimTK::Vec3(a3_);
  const SimTK::Vec3 c1 = R_FP * SimTK::Vec3(b1_);
  const SimTK::Vec3 c2 = (R_FP * R_Pb) * SimTK::Vec3(b2_);
  const double gp = g_.Derivative(dev);
  Kinematics out;
  out.R_FP = R_FP;
  out.X_FM = SimTK::Transform(R_FM, r);
  out.w_dev = SimTK::Vec3(a1_);
  out.w_flex = k * e3;
  out.H_dev = SimTK::SpatialVec(out.w_dev + gp * c1, out.w_dev % r);
  out.H_flex = SimTK::SpatialVec(out.w_flex + k2 * c2, out.w_flex % r);
  return out;
}

CoupledWrist::HDotColumns CoupledWrist::ComputeHDot(double dev, double flex, double ddev, double dflex) const {
  const double k = spec_.radiocarpal_flexion_ratio, k2 = spec_.hand_flexion_ratio;
  const SimTK::Rotation R1 = AxisRotation(dev, a1_);
  const SimTK::Rotation R_FP = R1 * AxisRotation(k * flex, a3_);
  const SimTK::Rotation R_Pb = AxisRotation(g_.Value(dev), b1_);
  const SimTK::Vec3 a1(a1_);
  const SimTK::Vec3 r = R_FP * p_off_;
  const SimTK::Vec3 e3 = R1 * SimTK::Vec3(a3_);
  const SimTK::Vec3 c1 = R_FP * SimTK::Vec3(b1_);
  const SimTK::Vec3 c2 = (R_FP * R_Pb) * SimTK::Vec3(b2_);
  const double gp = g_.Derivative(dev), gpp = g_.SecondDerivative(dev);
  const SimTK::Vec3 w1 = a1 * ddev;                  // ω of Rot(a1,dev)
  const SimTK::Vec3 wP = w1 + k * e3 * dflex;        // ω_P
  const SimTK::Vec3 de3 = w1 % e3;
  const SimTK::Vec3 dr = wP % r;
  const SimTK::Vec3 dc1 = wP % c1;
  const SimTK::Vec3 dc2 = (wP + gp * ddev * c1) % c2;
  // d/dt of the H columns.
  const SimTK::Vec3 dHd_w = gpp * ddev * c1 + gp * dc1;
  const SimTK::Vec3 dHd_v = a1 % dr;
  const SimTK::Vec3 dHf_w = k * de3 + k2 * dc2;
  const SimTK::Vec3 dHf_v = k * (de3 % r + e3 % dr);
  return {SimTK::SpatialVec(dHd_w, dHd_v), SimTK::SpatialVec(dHf_w, dHf_v)};
}

CoupledWristMobilizer::CoupledWristMobilizer(SimTK::SimbodyMatterSubsystem& matter, const CoupledWrist& wrist)
    : Implementation(matter, 2, 2, 0), wrist_(wrist) {}

void CoupledWristMobilizer::SetStateIndices(int first_q, int first_u) {
  first_q_ = first_q;
  first_u_ = first_u;
}

// getQ(s)/getU(s) return new Vectors (two heap allocations per call, and
// Simbody calls these operators several times per realisation): read the pair
// from the State's q or u (`all`) at `first`, or from mine() while first < 0.
namespace {
template <class Mine>
void ReadPair(const SimTK::Vector& all, int first, const Mine& mine, double out[2]) {
  if (first < 0) {
    const SimTK::Vector v = mine();
    out[0] = v[0], out[1] = v[1];
    return;
  }
  out[0] = all[first], out[1] = all[first + 1];
}
}  // namespace

void CoupledWristMobilizer::ReadQ(const SimTK::State& s, double q[2]) const {
  ReadPair(s.getQ(), first_q_, [&] { return getQ(s); }, q);
}

void CoupledWristMobilizer::ReadU(const SimTK::State& s, double u[2]) const {
  ReadPair(s.getU(), first_u_, [&] { return getU(s); }, u);
}

SimTK::Transform CoupledWristMobilizer::calcMobilizerTransformFromQ(const SimTK::State&, int nq,
                                                                    const SimTK::Real* q) const {
  return wrist_.Evaluate(q[0], q[1]).X_FM;
}

SimTK::SpatialVec CoupledWristMobilizer::multiplyByHMatrix(const SimTK::State& s, int nu, const SimTK::Real* u) const {
  double q[2];
  ReadQ(s, q);
  const auto k = wrist_.Evaluate(q[0], q[1]);
  return k.H_dev * u[0] + k.H_flex * u[1];
}

void CoupledWristMobilizer::multiplyByHTranspose(const SimTK::State& s, const SimTK::SpatialVec& F, int nu,
                                                 SimTK::Real* f) const {
  double q[2];
  ReadQ(s, q);
  const auto k = wrist_.Evaluate(q[0], q[1]);
  f[0] = ~k.H_dev[0] * F[0] + ~k.H_dev[1] * F[1];
  f[1] = ~k.H_flex[0] * F[0] + ~k.H_flex[1] * F[1];
}

SimTK::SpatialVec CoupledWristMobilizer::multiplyByHDotMatrix(const SimTK::State& s, int nu,
                                                              const SimTK::Real* u) const {
  double q[2], qd[2];
  ReadQ(s, q);
  ReadU(s, qd);
  const auto hd = wrist_.EvaluateHDot(q[0], q[1], qd[0], qd[1]);
  return hd.dev * u[0] + hd.flex * u[1];
}

void CoupledWristMobilizer::multiplyByHDotTranspose(const SimTK::State& s, const SimTK::SpatialVec& F, int nu,
                                                    SimTK::Real* f) const {
  double q[2], qd[2];
  ReadQ(s, q);
  ReadU(s, qd);
  const auto hd = wrist_.EvaluateHDot(q[0], q[1], qd[0], qd[1]);
  f[0] = ~hd.dev[0] * F[0] + ~hd.dev[1] * F[1];
  f[1] = ~hd.flex[0] * F[0] + ~hd.flex[1] * F[1];
}

}  // namespace msk
