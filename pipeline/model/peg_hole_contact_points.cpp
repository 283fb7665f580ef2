#include "pipeline/model/peg_hole_contact_points.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "pipeline/core/units.h"

namespace msk {
namespace {

// Samples used only to bracket the (at most four) extrema of a smooth
// trigonometric function along a circle; the extremum itself is then found to
// machine precision, so results do not depend on this number.
constexpr int kBracketSamples = 24;

double WrapAngle(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0 ? a + kTwoPi : a;
}

// The grid is shifted off the angles where symmetric poses put extrema
// exactly (multiples of pi/4), so an extremum never sits on a sample.
constexpr double kPhase = 0.3711;
double GridAngle(int i) { return kPhase + kTwoPi * i / kBracketSamples; }
// cos and sin of the grid angles, once (the same values as computing them at
// each call: 50 sincos per contact detection).
struct BracketGrid {
  double c[kBracketSamples + 1], s[kBracketSamples + 1];
  BracketGrid() {
    for (int i = 0; i <= kBracketSamples; ++i) {
      c[i] = std::cos(GridAngle(i));
      s[i] = std::sin(GridAngle(i));
    }
  }
};

// Roots of the continuous function df(cos x, sin x) of the angle x on one turn
// where it changes sign from `from_sign` to -from_sign (from_sign = +1: maxima
// of the primitive). Each bracket is refined by the Illinois variant of regula
// falsi (superlinear, never leaves the bracket) to ~1e-14 rad.
template <class F>
std::vector<double> SignChanges(const F& df, int from_sign) {
  static const BracketGrid grid;
  const auto at = [&](double x) { return df(std::cos(x), std::sin(x)); };
  std::vector<double> roots;
  double a = kPhase, fa = df(grid.c[0], grid.s[0]);
  for (int i = 1; i <= kBracketSamples; ++i) {
    const double b = GridAngle(i);
    const double fb = df(grid.c[i], grid.s[i]);
    if (from_sign * fa > 0 && from_sign * fb <= 0) {
      double lo = a, hi = b, flo = fa, fhi = fb;
      int side = 0;
      for (int k = 0; k < 60 && hi - lo > 1e-14; ++k) {
        const double x = (lo * fhi - hi * flo) / (fhi - flo);
        const double fx = at(x);
        if (fx == 0) { lo = hi = x; break; }
        if ((fx > 0) == (flo > 0)) {
          lo = x; flo = fx;
          if (side == -1) fhi *= 0.5;
          side = -1;
        } else {
          hi = x; fhi = fx;
          if (side == +1) flo *= 0.5;
          side = +1;
        }
      }
      roots.push_back(WrapAngle(0.5 * (lo + hi)));
    }
    a = b;
    fa = fb;
  }
  return roots;
}

struct Frame {
  Eigen::Vector3d ex, ey, a, p;
  double r;
  // At the angle phi, or given its cosine c and sine s.
  Eigen::Vector3d Rim(double phi) const { return Rim(std::cos(phi), std::sin(phi)); }
  Eigen::Vector3d Rim(double c, double s) const { return p + r * (c * ex + s * ey); }
  Eigen::Vector3d RimD(double phi) const { return RimD(std::cos(phi), std::sin(phi)); }
  Eigen::Vector3d RimD(double c, double s) const { return r * (-s * ex + c * ey); }
  Eigen::Vector3d RimRadial(double phi) const {
    return std::cos(phi) * ex + std::sin(phi) * ey;
  }
};

Eigen::Vector3d Edge(double R, double c, double s) { return Eigen::Vector3d(R * c, R * s, 0); }
Eigen::Vector3d EdgeD(double R, double c, double s) { return Eigen::Vector3d(-R * s, R * c, 0); }
Eigen::Vector3d Edge(double R, double psi) { return Edge(R, std::cos(psi), std::sin(psi)); }
Eigen::Vector3d EdgeD(double R, double psi) { return EdgeD(R, std::cos(psi), std::sin(psi)); }

double Rho(const Eigen::Vector3d& v) { return std::hypot(v.x(), v.y()); }

// Common perpendicular of the rim circle and the hole's edge circle near
// (phi, psi): Newton on the stationary conditions of |P(phi) - Q(psi)|^2 / 2.
bool CommonPerpendicular(const Frame& f, double R, double* phi, double* psi) {
  for (int it = 0; it < 40; ++it) {
    const Eigen::Vector3d P = f.Rim(*phi), Pd = f.RimD(*phi);
    const Eigen::Vector3d Pdd = f.p - P;  // -r (cos ex + sin ey)
    const Eigen::Vector3d Q = Edge(R, *psi), Qd = EdgeD(R, *psi), Qdd = -Q;
    const Eigen::Vector3d w = P - Q;
    const double g1 = w.dot(Pd), g2 = -w.dot(Qd);
    const double h11 = Pd.dot(Pd) + w.dot(Pdd);
    const double h22 = Qd.dot(Qd) - w.dot(Qdd);
    const double h12 = -Pd.dot(Qd);
    const double det = h11 * h22 - h12 * h12;
    if (!(det > 1e-12 * h11 * h22) || h11 <= 0) return false;  // (nearly) parallel edges
    double d1 = -(h22 * g1 - h12 * g2) / det;
    double d2 = -(-h12 * g1 + h11 * g2) / det;
    const double big = std::max(std::abs(d1), std::abs(d2));
    if (big > 0.1) { d1 *= 0.1 / big; d2 *= 0.1 / big; }
    *phi += d1;
    *psi += d2;
    if (big < 1e-14) return true;
  }
  return false;
}

void AddRimPlaneContacts(const Frame& f, double phi_low, ContactFeature feature,
                         const std::function<bool(const Eigen::Vector3d&, double*)>& depth_of,
                         std::vector<ContactPoint>* out) {
  // The lowest point decides; the companions at +-120 degrees only count with it.
  double depth = 0;
  const Eigen::Vector3d P = f.Rim(phi_low);
  if (!depth_of(P, &depth)) return;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d X = k == 0 ? P : f.Rim(phi_low + (k == 1 ? 1 : -1) * kTwoPi / 3);
    double dk = 0;
    if (k > 0 && !depth_of(X, &dk)) continue;
    ContactPoint c;
    c.feature = feature;
    c.point = X;
    c.normal = Eigen::Vector3d::UnitZ();
    c.depth = k == 0 ? depth : dk;
    out->push_back(c);
  }
}

// Safety net for states far deeper than any real contact (a large implicit
// step that lands inside the solids): the analytic features are classified for
// depths below the capture depth only, and would otherwise report nothing, so
// the integrator would accept a step straight through the hole block. Coarse
// samples of the rim inside the hole block and of the top edge inside the peg
// give one contact at the deepest sample, along its nearest face's normal, if
// that is deeper than the capture depth and than every analytic contact.
constexpr int kFallbackSamples = 64;
struct FallbackCircle {
  double c[kFallbackSamples], s[kFallbackSamples];
  FallbackCircle() {
    for (int i = 0; i < kFallbackSamples; ++i) {
      const double t = kTwoPi * (i + 0.5) / kFallbackSamples;
      c[i] = std::cos(t);
      s[i] = std::sin(t);
    }
  }
};

void AddDeepPenetrationFallback(const Frame& f, const PegHoleGeometry& g, double cap,
                                std::vector<ContactPoint>* out) {
  constexpr int kSamples = kFallbackSamples;
  // The sample angles are fixed: their cosines and sines once (128 sincos per
  // evaluation were 5 % of an arm derivative evaluation); same values as
  // computing them here, so results are unchanged.
  static const FallbackCircle circle;
  const double R = g.hole_radius;
  double analytic = 0;
  for (const ContactPoint& c : *out) analytic = std::max(analytic, c.depth);
  ContactPoint best;
  best.feature = ContactFeature::kDeepPenetration;
  best.depth = std::max(cap, analytic);
  bool found = false;
  // A sample can only win with a depth above best.depth: every condition
  // below needs it in each direction. The squared-distance tests skip, with a
  // relative margin of 1e-9 (far above the rounding of hypot and norm), only
  // samples that the exact tests would reject; the others are evaluated
  // exactly as before, so the result is the same. (The 64 hypot/norm per
  // evaluation were 3 % of an arm evaluation in contact.)
  constexpr double kMargin = 1e-9;
  // The whole rim lies within r of the peg's centre p (ex, ey orthonormal), so
  // no rim sample can beat the initial depth (best.depth only grows) when p is
  // within r of the axis region the tests reject: always so in the bore.
  const double reach0 = R + best.depth;
  const double slack = kMargin * (f.r + std::abs(f.p.z()));
  const bool rim_can_win = f.p.z() - f.r < -best.depth + slack &&
                           std::hypot(f.p.x(), f.p.y()) + f.r > reach0 * (1 - kMargin);
  for (int i = 0; i < kSamples; ++i) {
    const Eigen::Vector3d P = f.p + f.r * (circle.c[i] * f.ex + circle.s[i] * f.ey);
    const double reach = R + best.depth;  // rho - R > best.depth needs rho > reach
    if (rim_can_win && -P.z() > best.depth && P.head<2>().squaredNorm() > reach * reach * (1 - kMargin)) {
      const double rho = Rho(P);
      if (P.z() < 0 && rho > R && rho < g.top_face_radius) {
        const double d = std::min(-P.z(), rho - R);
        if (d > best.depth) {
          best.depth = d;
          best.point = P;
          best.normal = -P.z() < rho - R ? Eigen::Vector3d(0, 0, 1)
                                         : Eigen::Vector3d(-P.x() / rho, -P.y() / rho, 0);
          found = true;
        }
      }
    }
    const Eigen::Vector3d Q(R * circle.c[i], R * circle.s[i], 0), v = Q - f.p;
    const double s = v.dot(f.a);
    if (!(s > best.depth && g.peg_length - s > best.depth)) continue;
    const Eigen::Vector3d radial = v - s * f.a;
    const double inner = f.r - best.depth;  // f.r - dist > best.depth needs dist < inner
    if (!(inner > 0 && radial.squaredNorm() < inner * inner * (1 + kMargin))) continue;
    const double dist = radial.norm();
    if (s > 0 && s < g.peg_length && dist < f.r && dist > 0) {
      const double d = std::min({s, f.r - dist, g.peg_length - s});
      if (d > best.depth) {
        best.depth = d;
        best.point = Q;
        best.normal = d == s ? f.a : (d == f.r - dist ? Eigen::Vector3d(-radial / dist) : Eigen::Vector3d(-f.a));
        found = true;
      }
    }
  }
  if (found) out->push_back(best);
}

}  // namespace

std::vector<ContactPoint> FindPegHoleContacts(const PegHoleGeometry& g,
                                              const ContactParameters& prm,
                                              const Eigen::Matrix3d& R_HP,
                                              const Eigen::Vector3d& p) {
  std::vector<ContactPoint> out;
  Frame f{R_HP.col(0), R_HP.col(1), R_HP.col(2), p, g.peg_radius};
  const double r = g.peg_radius, R = g.hole_radius, D = g.hole_depth;
  const double L = g.peg_length, cap = prm.capture_depth;

  // Quick reject: the peg is a cylinder inside its bounding sphere; the hole
  // block only occupies z <= 0.
  {
    const double half = 0.5 * L;
    const Eigen::Vector3d centre = p + half * f.a;
    const double bound = std::sqrt(r * r + half * half);
    if (centre.z() - bound > 0) return out;
  }

  // ---- rim against the top face and the hole bottom (planes) --------------
  const double az = f.ex.z(), bz = f.ey.z();
  const double m = r * std::hypot(az, bz);  // half the rim's height range
  // A level rim has no lowest point; take the rim point farthest from the
  // hole axis, the one that stands on the top face if the peg straddles the mouth.
  const bool level = m <= 1e-12 * r;
  const double phi_low = !level ? std::atan2(-bz, -az)
                                : std::atan2(p.dot(f.ey) - p.z() * f.ey.z(),
                                             p.dot(f.ex) - p.z() * f.ex.z());
  AddRimPlaneContacts(
      f, phi_low, ContactFeature::kRimTopFace,
      [&](const Eigen::Vector3d& X, double* d) {
        const double rho = Rho(X);
        if (!(X.z() < 0 && rho >= R && rho <= g.top_face_radius)) return false;
        if (-X.z() > std::max(rho - R, cap)) return false;  // nearer to the wall
        *d = -X.z();
        return true;
      },
      &out);
  AddRimPlaneContacts(
      f, phi_low, ContactFeature::kRimBottom,
      [&](const Eigen::Vector3d& X, double* d) {
        if (!(X.z() < -D && Rho(X) <= R + cap)) return false;
        *d = -D - X.z();
        return true;
      },
      &out);

  // ---- rim against the bore wall: local maxima of rho along the rim -------
  // (also the rim's farthest reach from the axis, used again below)
  const auto drho2 = [&](double c, double s) {
    const Eigen::Vector3d P = f.Rim(c, s), Pd = f.RimD(c, s);
    return P.x() * Pd.x() + P.y() * Pd.y();
  };
  const std::vector<double> rim_rho_maxima = SignChanges(drho2, +1);
  {
    for (double phi : rim_rho_maxima) {
      const Eigen::Vector3d P = f.Rim(phi);
      const double rho = Rho(P);
      if (!(P.z() < 0 && rho > R)) continue;
      if (rho - R > std::max(-P.z(), cap)) continue;  // nearer to the top face
      ContactPoint c;
      c.feature = ContactFeature::kRimWall;
      c.point = P;
      c.normal = Eigen::Vector3d(-P.x() / rho, -P.y() / rho, 0);
      c.depth = rho - R;
      out.push_back(c);
    }
  }

  // ---- hole edge circle against the peg's side: local minima of d ---------
  {
    auto dd2 = [&](double c, double s) {
      const Eigen::Vector3d v = Edge(R, c, s) - p, Qd = EdgeD(R, c, s);
      return v.dot(Qd) - v.dot(f.a) * Qd.dot(f.a);
    };
    for (double psi : SignChanges(dd2, -1)) {
      const Eigen::Vector3d Q = Edge(R, psi), v = Q - p;
      const double s = v.dot(f.a);
      const Eigen::Vector3d radial = v - s * f.a;
      const double d = radial.norm();
      if (!(d < r && d > 0 && s > 0 && s < L)) continue;
      if (r - d > std::max(std::min(s, L - s), cap)) continue;  // nearer to an end face
      ContactPoint c;
      c.feature = ContactFeature::kEdgeSide;
      c.point = Q;
      c.normal = -radial / d;
      c.depth = r - d;
      out.push_back(c);
    }
  }

  // ---- hole edge circle against the peg's bottom face: highest point ------
  {
    const double ah = std::hypot(f.a.x(), f.a.y());
    // Level peg: every edge point is equally high; take the one nearest the
    // peg's centre, which is under the bottom face if any is.
    const double psi0 = ah > 1e-12 ? std::atan2(f.a.y(), f.a.x()) : std::atan2(p.y(), p.x());
    auto depth_of = [&](double psi, double* d) {
      const Eigen::Vector3d v = Edge(R, psi) - p;
      const double s = v.dot(f.a);
      const double dist = (v - s * f.a).norm();
      if (!(s > 0 && dist < r)) return false;
      if (s > std::max(r - dist, cap)) return false;  // nearer to the side
      *d = s;
      return true;
    };
    double d0 = 0;
    if (depth_of(psi0, &d0)) {
      for (int k = 0; k < 3; ++k) {
        const double psi = psi0 + (k == 0 ? 0 : (k == 1 ? 1 : -1) * kTwoPi / 3);
        double dk = d0;
        if (k > 0 && !depth_of(psi, &dk)) continue;
        ContactPoint c;
        c.feature = ContactFeature::kEdgeBottomFace;
        c.point = Edge(R, psi);
        c.normal = f.a;
        c.depth = dk;
        out.push_back(c);
      }
    }
  }

  // ---- rim crossing the hole's top edge: edge against edge ----------------
  // Seeds: the rim points at z = 0 near the edge circle. A (nearly) level rim
  // pressed just below z = 0 across the mouth crosses the top face nowhere;
  // there the seeds are its crossings of the bore cylinder rho = R, provided
  // the rim reaches far over the top face (max rho - R > capture depth, so
  // this is a peg standing across the mouth, not a rim pressing the wall
  // just below it, which the wall contact handles).
  std::vector<double> seeds;
  if (m > 0 && std::abs(p.z() / m) <= 1) {
    const double half = std::acos(p.z() / m);
    for (double seed : {phi_low + half, phi_low - half}) {
      if (std::abs(Rho(f.Rim(seed)) - R) <= 20 * cap) seeds.push_back(seed);
    }
  } else if (p.z() + m < 0 && p.z() + m > -cap) {
    double rho_max = 0;
    for (double phi : rim_rho_maxima) rho_max = std::max(rho_max, Rho(f.Rim(phi)));
    if (rho_max - R > cap) {
      auto rho2 = [&](double c, double s) { return f.Rim(c, s).head<2>().squaredNorm() - R * R; };
      for (int sgn : {+1, -1})
        for (double phi : SignChanges(rho2, sgn)) seeds.push_back(phi);
    }
  }
  std::vector<double> accepted;
  for (double seed : seeds) {
    const Eigen::Vector3d P0 = f.Rim(seed);
    double phi = seed, psi = std::atan2(P0.y(), P0.x());
    if (!CommonPerpendicular(f, R, &phi, &psi)) continue;
    phi = WrapAngle(phi);
    bool dup = false;
    for (double q : accepted) {
      const double dphi = std::abs(WrapAngle(phi - q + kPi) - kPi);
      if (dphi < 1e-9) dup = true;
    }
    if (dup) continue;
    const Eigen::Vector3d P = f.Rim(phi), Q = Edge(R, psi);
    const Eigen::Vector3d w = Q - P;
    const double delta = w.norm();
    if (!(delta > 0) || delta > 20 * cap) continue;
    const Eigen::Vector3d n = w / delta;
    const Eigen::Vector3d e_rho(std::cos(psi), std::sin(psi), 0);
    // Both edges' normal cones (Gauss-map arcs) must contain n: the edges
    // interlock and the contact is edge against edge. A level rim crossing the
    // edge gives n = +z exactly on the cones' boundary; the tolerance keeps
    // round-off (|w| is um, so n carries ~1e-10) from deciding.
    const double tol = 1e-6;
    if (n.z() < -tol || n.dot(e_rho) > tol) continue;
    if (n.dot(f.a) < -tol || n.dot(f.RimRadial(phi)) > tol) continue;
    ContactPoint c;
    c.feature = ContactFeature::kEdgeEdge;
    c.point = 0.5 * (P + Q);
    c.normal = n;
    c.depth = delta;
    out.push_back(c);
    accepted.push_back(phi);
  }
  AddDeepPenetrationFallback(f, g, cap, &out);
  return out;
}

double FrictionCoefficient(const ContactParameters& prm, double v) {
  const double x = v / prm.transition_velocity;
  return std::min(x, 1.0) *
             (prm.mu_dynamic + 2 * (prm.mu_static - prm.mu_dynamic) / (1 + x * x)) +
         prm.mu_viscous * v;
}

void ContactForce(const ContactParameters& prm, const Eigen::Vector3d& v, ContactPoint* c) {
  const double vn = v.dot(c->normal);
  const double depth_rate = -vn;  // the peg moving against n deepens the contact
  double fn = prm.stiffness * std::pow(c->depth, 1.5) * (1 + 1.5 * prm.dissipation * depth_rate);
  fn = std::max(fn, 0.0);  // no adhesion
  const Eigen::Vector3d vt = v - vn * c->normal;
  const double vs = vt.norm();
  Eigen::Vector3d ft = Eigen::Vector3d::Zero();
  if (vs > 0) ft = -FrictionCoefficient(prm, vs) * fn * vt / vs;
  c->normal_force = fn;
  c->slip_speed = vs;
  c->force = fn * c->normal + ft;
}

double ContactElasticEnergy(const ContactParameters& prm, double depth) {
  return prm.stiffness * std::pow(depth, 2.5) / 2.5;
}

}  // namespace msk
