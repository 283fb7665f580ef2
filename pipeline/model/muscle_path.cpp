#include "pipeline/model/muscle_path.h"

#include <algorithm>
#include <cmath>

#include "pipeline/core/error.h"
#include "pipeline/core/units.h"
#include "pipeline/model/spec_to_simbody.h"
#include "pipeline/model/wrap_ellipsoid.h"

namespace msk {
namespace {


double Cross2(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

// Reduces an angle into [lo, lo + 2π).
double Reduce(double a, double lo) {
  a = std::fmod(a - lo, kTwoPi);
  if (a < 0) a += kTwoPi;
  return a + lo;
}

}  // namespace

WrapResult WrapCylinder(const SimTK::Vec3& P, const SimTK::Vec3& S, const SimTK::Transform& X_GC, double R,
                        int sense) {
  WrapResult out;
  const SimTK::Vec3 p = ~X_GC * P, s = ~X_GC * S;
  const double rho_p = std::hypot(p[0], p[1]), rho_s = std::hypot(s[0], s[1]);
  const double dx = s[0] - p[0], dy = s[1] - p[1];
  const double d2 = std::hypot(dx, dy);
  out.length = (S - P).norm();
  out.inside = rho_p <= R || rho_s <= R;
  if (out.inside || d2 < 1e-12) return out;  // inside, or along the axis: no wrap
  // Signed distance of the axis from the directed planar line P→S (+ = left).
  const double d = Cross2(dx, dy, -p[0], -p[1]) / d2;
  // sense 0: the shorter side (the axis stays on the side it is on); the
  // wrap is then on only where the segment cuts the circle.
  if (sense == 0) sense = d >= 0 ? 1 : -1;
  const double sd = sense * d;
  const double beta_p = std::acos(R / rho_p), beta_s = std::acos(R / rho_s);
  const double a1 = std::atan2(p[1], p[0]) + sense * beta_p;
  const double a2 = std::atan2(s[1], s[0]) - sense * beta_s;
  double phi = sense * (a2 - a1);
  if (sd > 0) {
    // The axis is on the wanted side: wrap only if the segment cuts the circle.
    phi = Reduce(phi, -kPi);
    if (phi <= 0) return out;
  } else {
    // Wrong side (or through the axis): the path is forced round the wanted side.
    phi = Reduce(phi, 0.0);
  }
  const double lp = std::sqrt(rho_p * rho_p - R * R), ls = std::sqrt(rho_s * rho_s - R * R);
  const double Lp = lp + R * phi + ls;
  const double dz = s[2] - p[2];
  out.active = true;
  out.angle = phi;
  out.length = std::sqrt(Lp * Lp + dz * dz);
  const double z1 = p[2] + dz * lp / Lp, z2 = p[2] + dz * (lp + R * phi) / Lp;
  out.t1 = X_GC * SimTK::Vec3(R * std::cos(a1), R * std::sin(a1), z1);
  out.t2 = X_GC * SimTK::Vec3(R * std::cos(a2), R * std::sin(a2), z2);
  return out;
}

WrapResult WrapSphere(const SimTK::Vec3& P, const SimTK::Vec3& S, const SimTK::Vec3& C, double R) {
  WrapResult out;
  out.length = (S - P).norm();
  const SimTK::Vec3 rp = P - C, rs = S - C;
  const double rho_p = rp.norm(), rho_s = rs.norm();
  if (rho_p <= R || rho_s <= R) return out;
  const SimTK::Vec3 n = rp % rs;
  const double nn = n.norm();
  const SimTK::Vec3 e1 = rp / rho_p;
  SimTK::Vec3 e2;
  if (nn > 1e-14 * rho_p * rho_s) {
    e2 = (n / nn) % e1;  // in the plane, towards S
  } else {
    e2 = SimTK::Vec3(SimTK::UnitVec3(e1).perp());  // P, C, S collinear: any great circle
  }
  const double theta_s = std::atan2(~rs * e2, ~rs * e1);  // in [0, π]
  const double beta_p = std::acos(R / rho_p), beta_s = std::acos(R / rho_s);
  const double phi = theta_s - beta_p - beta_s;
  if (phi <= 0) return out;
  out.active = true;
  out.angle = phi;
  out.length = std::sqrt(rho_p * rho_p - R * R) + R * phi + std::sqrt(rho_s * rho_s - R * R);
  const double a1 = beta_p, a2 = theta_s - beta_s;
  out.t1 = C + R * (std::cos(a1) * e1 + std::sin(a1) * e2);
  out.t2 = C + R * (std::cos(a2) * e1 + std::sin(a2) * e2);
  return out;
}

WrapResult WrapRing(const SimTK::Vec3& P, const SimTK::Vec3& S, const SimTK::Transform& X_GT, double rho) {
  WrapResult out;
  out.length = (S - P).norm();
  const SimTK::Vec3 p = ~X_GT * P, s = ~X_GT * S;
  if (!(p[2] * s[2] < 0)) {  // both ends on one side: the segment does not pass through the ring
    out.inside = true;
    return out;
  }
  const SimTK::Vec3 c = p + (p[2] / (p[2] - s[2])) * (s - p);  // where the segment crosses z = 0
  if (std::hypot(c[0], c[1]) <= rho) return out;               // through the hole: the ring is slack
  // f(φ) = |X − p| + |s − X| on the rim; f' = (u1 − u2)·X',
  // f'' = (|X'|² − (u1·X')²)/l1 + (|X'|² − (u2·X')²)/l2 + (u1 − u2)·X'' with X'' = −X.
  // Newton from the crossing point's direction (the minimum is near it), with
  // steps capped at 0.5 rad and a fixed 0.1 rad descent step where f'' ≤ 0.
  double phi = std::atan2(c[1], c[0]);
  for (int it = 0; it < 60; ++it) {
    const double cp = std::cos(phi), sp = std::sin(phi);
    const SimTK::Vec3 X(rho * cp, rho * sp, 0), dX(-rho * sp, rho * cp, 0);
    const SimTK::Vec3 a = X - p, b = s - X;
    const double l1 = a.norm(), l2 = b.norm();
    const SimTK::Vec3 u1 = a / l1, u2 = b / l2;
    const double g1 = ~u1 * dX, g2 = ~u2 * dX, dd = rho * rho;
    const double fp = g1 - g2;
    const double fpp = (dd - g1 * g1) / l1 + (dd - g2 * g2) / l2 - ~(u1 - u2) * X;
    double step = fpp > 0 ? -fp / fpp : (fp > 0 ? -0.1 : 0.1);
    step = std::max(-0.5, std::min(0.5, step));
    phi += step;
    if (std::abs(step) < 1e-14) break;
  }
  const SimTK::Vec3 X(rho * std::cos(phi), rho * std::sin(phi), 0);
  const double l1 = (X - p).norm(), l2 = (s - X).norm();
  out.active = true;
  out.length = l1 + l2;
  out.angle = std::acos(std::max(-1.0, std::min(1.0, ~((X - p) / l1) * ((s - X) / l2))));
  out.t1 = out.t2 = X_GT * X;
  return out;
}

MusclePath::MusclePath(const MuscleSpec& muscle, const std::vector<WrapSurfaceSpec>& surfaces) {
  for (const auto& pt : muscle.path) {
    Point p{pt.frame, ToVec3(pt.location), pt.moving_coordinate, {}};
    if (p.moving >= 0)
      for (int a = 0; a < 3; ++a) p.f[a] = CoordinateFunction(pt.moving_functions[a]);
    points_.push_back(p);
  }
  MSK_DEMAND(points_.size() >= 2, "a muscle path needs at least two points");
  segment_wrap_.resize(points_.size() - 1);
  for (const auto& w : muscle.wraps) {
    const WrapSurfaceSpec& ws = surfaces.at(w.surface);
    Wrap& sw = segment_wrap_.at(w.segment);
    sw.present = true;
    sw.type = ws.type;
    sw.frame = ws.frame;
    sw.pose = ToTransform(ws.pose);
    sw.radius = ws.radius;
    sw.tube_radius = ws.tube_radius;
    sw.semi_axes = ToVec3(ws.semi_axes);
    sw.side = ToVec3(ws.side);
    sw.sense = w.sense;
    sw.index = num_wraps_++;
    if (ws.type == WrapType::kEllipsoid && points_[w.segment].frame == ws.frame &&
        points_[w.segment + 1].frame == ws.frame && points_[w.segment].moving < 0 && points_[w.segment + 1].moving < 0) {
      sw.fixed = true;
      sw.fixed_local = WrapEllipsoid(~sw.pose * points_[w.segment].location, ~sw.pose * points_[w.segment + 1].location,
                                     SimTK::Transform(), sw.semi_axes, sw.side);
    }
  }
}

PathGeometry MusclePath::Evaluate(const FramePoses& X, const SimTK::Vector& q) const {
  PathGeometry g;
  Evaluate(X, q, &g);
  return g;
}

void MusclePath::Evaluate(const FramePoses& X, const SimTK::Vector& q, PathGeometry* out) const {
  PathGeometry& g = *out;
  g.length = 0;
  g.degenerate = false;
  g.nodes.clear();
  g.straight.clear();
  g.wrap_angle.assign(num_wraps_, 0.0);
  g.nodes.reserve(points_.size() + 2 * num_wraps_);
  g.straight.reserve(points_.size() + 2 * num_wraps_);
  // Path point i as a node: a moving point at (f_x, f_y, f_z)(q_k) in its frame,
  // moving at R·(f_x', f_y', f_z')(q_k) per unit q_k.
  const auto node = [&](size_t i) {
    const Point& p = points_[i];
    const SimTK::Transform& Xf = X[static_cast<int>(p.frame)];
    if (p.moving < 0) return PathNode{p.frame, Xf * p.location};
    const double qk = q[p.moving];
    const SimTK::Vec3 loc(p.f[0].Value(qk), p.f[1].Value(qk), p.f[2].Value(qk));
    const SimTK::Vec3 d(p.f[0].Derivative(qk), p.f[1].Derivative(qk), p.f[2].Derivative(qk));
    return PathNode{p.frame, Xf * loc, p.moving, Xf.R() * d};
  };
  g.nodes.push_back(node(0));
  SimTK::Vec3 prev = g.nodes.back().p_G;
  for (size_t i = 0; i + 1 < points_.size(); ++i) {
    const PathNode end = node(i + 1);
    const SimTK::Vec3 next = end.p_G;
    const Wrap& w = segment_wrap_[i];
    WrapResult r;
    r.length = (next - prev).norm();
    if (w.present) {
      const SimTK::Transform X_GS = X[static_cast<int>(w.frame)] * w.pose;
      if (w.type == WrapType::kCylinder) {
        // WrapCylinder computes the same ρ of both ends (same expressions).
        r = WrapCylinder(prev, next, X_GS, w.radius, w.sense);
        if (r.inside) g.degenerate = true;
      } else if (w.type == WrapType::kEllipsoid && w.fixed) {
        if (w.fixed_local.active) {
          r = w.fixed_local;
          r.t1 = X_GS * r.t1;
          r.t2 = X_GS * r.t2;
        }
        if (w.fixed_local.inside) g.degenerate = true;
      } else if (w.type == WrapType::kEllipsoid) {
        r = WrapEllipsoid(prev, next, X_GS, w.semi_axes, w.side);
        if (r.inside) g.degenerate = true;
      } else if (w.type == WrapType::kTorus) {
        r = WrapRing(prev, next, X_GS, w.radius - w.tube_radius);
        if (r.inside) g.degenerate = true;
      } else {
        r = WrapSphere(prev, next, X_GS.p(), w.radius);
        const SimTK::Vec3 pl = ~X_GS * prev, nl = ~X_GS * next;
        if (pl.norm() <= w.radius || nl.norm() <= w.radius) g.degenerate = true;
      }
    }
    if (r.active) {
      g.straight.push_back(1);
      g.nodes.push_back({w.frame, r.t1});
      if (w.type != WrapType::kTorus) {  // a ring bends the path at one rim point: no arc
        g.straight.push_back(0);
        g.nodes.push_back({w.frame, r.t2});
      }
      g.wrap_angle[w.index] = r.angle;
    }
    g.straight.push_back(1);
    g.nodes.push_back(end);
    g.length += r.length;
    prev = next;
  }
}

}  // namespace msk
