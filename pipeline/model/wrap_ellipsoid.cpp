#include "pipeline/model/wrap_ellipsoid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "pipeline/core/error.h"
#include "pipeline/core/units.h"

namespace msk {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Plain 3-vectors for the inner loops (SimTK's Vec3 arithmetic goes through
// range-checked element access in this build).
struct V {
  double x = 0, y = 0, z = 0;
};
inline V operator+(V a, V b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V operator-(V a, V b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V operator*(double k, V a) { return {k * a.x, k * a.y, k * a.z}; }
inline V Mul(V a, V b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline double Dot(V a, V b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V Cross(V a, V b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double Norm(V a) { return std::sqrt(Dot(a, a)); }
inline V ToV(const SimTK::Vec3& v) { return {v[0], v[1], v[2]}; }
inline SimTK::Vec3 ToVec3(V v) { return SimTK::Vec3(v.x, v.y, v.z); }

// The problem in the ellipsoid frame.
struct Problem {
  V a, A, p, s, AS;  // semi-axes, 1/a², segment ends, A·s
  V pe, w;           // p/a and its direction
  double rp2 = 0;
  V c;               // P's horizon circle in the scaled sphere: c + r(cos α e1 + sin α e2)
  double r = 0;
  int steps = 8;
  bool inside = false, active = false;
};

Problem Setup(V p, V s, V a, int steps) {
  Problem pr;
  pr.a = a;
  pr.A = {1 / (a.x * a.x), 1 / (a.y * a.y), 1 / (a.z * a.z)};
  pr.p = p;
  pr.s = s;
  pr.AS = Mul(pr.A, s);
  pr.steps = steps;
  pr.pe = {p.x / a.x, p.y / a.y, p.z / a.z};
  const V se = {s.x / a.x, s.y / a.y, s.z / a.z};
  pr.rp2 = Dot(pr.pe, pr.pe);
  const double rs2 = Dot(se, se);
  pr.inside = pr.rp2 <= 1 || rs2 <= 1;
  if (pr.inside) return pr;
  // Does the segment enter the ellipsoid? |pe + t(se − pe)|² = 1 for t in (0, 1).
  const V d = se - pr.pe;
  const double qa = Dot(d, d), qb = 2 * Dot(pr.pe, d), qc = pr.rp2 - 1;
  const double disc = qb * qb - 4 * qa * qc;
  if (!(disc > 0)) return pr;
  const double t_lo = (-qb - std::sqrt(disc)) / (2 * qa), t_hi = (-qb + std::sqrt(disc)) / (2 * qa);
  pr.active = t_lo > 0 && t_hi < 1;
  pr.w = (1 / std::sqrt(pr.rp2)) * pr.pe;
  pr.c = (1 / pr.rp2) * pr.pe;
  pr.r = std::sqrt(1 - 1 / pr.rp2);
  return pr;
}

// Orthonormal frame of the plane of P's horizon circle (⊥ w).
struct Frame {
  V e1, e2;
};

Frame PerpFrame(const Problem& pr, V hint) {
  V e1 = hint - Dot(hint, pr.w) * pr.w;
  double n = Norm(e1);
  if (!(n > 1e-9)) {  // hint along w: any perpendicular (deterministic)
    const V ax = std::abs(pr.w.x) < 0.6 ? V{1, 0, 0} : V{0, 1, 0};
    e1 = ax - Dot(ax, pr.w) * pr.w;
    n = Norm(e1);
  }
  e1 = (1 / n) * e1;
  return {e1, Cross(pr.w, e1)};
}

// α = 0 is the tangent point of the scaled sphere's great circle through P, S
// (its shorter side: the exact answer for a sphere).
Frame GreatCircleFrame(const Problem& pr) {
  const V se = {pr.s.x / pr.a.x, pr.s.y / pr.a.y, pr.s.z / pr.a.z};
  const V nn = Cross(pr.pe, se);
  const double k = Norm(nn);
  if (!(k > 1e-12 * std::sqrt(pr.rp2 * Dot(se, se)))) return PerpFrame(pr, V{0, 0, 1});
  return PerpFrame(pr, Cross((1 / k) * nn, pr.w));
}

inline V Tangent1(const Problem& pr, const Frame& f, double alpha) {
  return Mul(pr.a, pr.c + (pr.r * std::cos(alpha)) * f.e1 + (pr.r * std::sin(alpha)) * f.e2);
}

// Length of the great-circle start (the ellipsoid image of the scaled arc, 8 chords).
double GreatCircleLength(const Problem& pr, const Frame& f) {
  const V se = {pr.s.x / pr.a.x, pr.s.y / pr.a.y, pr.s.z / pr.a.z};
  const double rp = std::sqrt(pr.rp2), rs = Norm(se);
  const double theta = std::acos(std::clamp(Dot(pr.pe, se) / (rp * rs), -1.0, 1.0));
  const double arc = std::max(theta - std::acos(1 / rp) - std::acos(1 / rs), 0.0);
  const V f1 = pr.c + pr.r * f.e1, n = Cross(pr.w, f.e1), f2 = Cross(n, f1);
  double len = 0;
  V prev = Mul(pr.a, f1);
  for (int j = 1; j <= 8; ++j) {
    const double ang = arc * j / 8;
    const V cur = Mul(pr.a, std::cos(ang) * f1 + std::sin(ang) * f2);
    len += Norm(cur - prev);
    prev = cur;
  }
  return std::max(len, 1e-9 * Norm(pr.a));
}

// Geodesic acceleration on xᵀAx = 1 at unit speed: x'' = −(vᵀAv/|Ax|²)·Ax.
inline V Accel(const V& A, V x, V v) {
  const V n = Mul(A, x);
  return (-Dot(v, Mul(A, v)) / Dot(n, n)) * n;
}

// RK4 of (x, v) over length h in `steps` steps.
void Integrate(const V& A, V* x, V* v, double h, int steps) {
  for (int k = 0; k < steps; ++k) {
    const V x0 = *x, v0 = *v;
    const V a1 = Accel(A, x0, v0);
    const V v2 = v0 + (0.5 * h) * a1;
    const V a2 = Accel(A, x0 + (0.5 * h) * v0, v2);
    const V v3 = v0 + (0.5 * h) * a2;
    const V a3 = Accel(A, x0 + (0.5 * h) * v2, v3);
    const V v4 = v0 + h * a3;
    const V a4 = Accel(A, x0 + h * v3, v4);
    *x = x0 + (h / 6) * (v0 + 2 * v2 + 2 * v3 + v4);
    *v = v0 + (h / 6) * (a1 + 2 * a2 + 2 * a3 + a4);
  }
}

// The same with the variational equation (δx, δv) along.
struct State4 {
  V x, v, dx, dv;
};
inline State4 Deriv4(const V& A, const State4& y) {
  const V n = Mul(A, y.x);
  const double nn = Dot(n, n);
  const double k = Dot(y.v, Mul(A, y.v)) / nn;
  const V Adx = Mul(A, y.dx);
  const V dacc = (-k) * Adx + ((2 * k * Dot(n, Adx) - 2 * Dot(y.v, Mul(A, y.dv))) / nn) * n;
  return {y.v, (-k) * n, y.dv, dacc};
}
inline State4 Axpy(const State4& y, double h, const State4& f) {
  return {y.x + h * f.x, y.v + h * f.v, y.dx + h * f.dx, y.dv + h * f.dv};
}
void Integrate4(const V& A, State4* y, double h, int steps) {
  for (int k = 0; k < steps; ++k) {
    const State4 k1 = Deriv4(A, *y);
    const State4 k2 = Deriv4(A, Axpy(*y, 0.5 * h, k1));
    const State4 k3 = Deriv4(A, Axpy(*y, 0.5 * h, k2));
    const State4 k4 = Deriv4(A, Axpy(*y, h, k3));
    y->x = y->x + (h / 6) * (k1.x + 2 * k2.x + 2 * k3.x + k4.x);
    y->v = y->v + (h / 6) * (k1.v + 2 * k2.v + 2 * k3.v + k4.v);
    y->dx = y->dx + (h / 6) * (k1.dx + 2 * k2.dx + 2 * k3.dx + k4.dx);
    y->dv = y->dv + (h / 6) * (k1.dv + 2 * k2.dv + 2 * k3.dv + k4.dv);
  }
}

// One shot: end conditions R (and their Jacobian in (α, s) when jac).
struct Shot {
  double R[2] = {0, 0};
  double J[2][2] = {{0, 0}, {0, 0}};
  V t1, x, v;  // T1, end point T2, end tangent
  double err = kInf;
  bool forward = false;
};

thread_local WrapEllipsoidCounters t_counters;

void EndConditions(const Problem& pr, Shot* out) {
  const V n = Mul(pr.A, out->x), d = pr.s - out->x;
  out->R[0] = Dot(out->x, pr.AS) - 1;
  out->R[1] = Dot(Cross(n, out->v), d) / (Norm(d) * Norm(n));
  out->err = std::max(std::abs(out->R[0]), std::abs(out->R[1]));
  out->forward = Dot(out->v, d) > 0;
}

void Shoot(const Problem& pr, const Frame& f, double alpha, double len, bool jac, Shot* out) {
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  const V t1 = Mul(pr.a, pr.c + (pr.r * ca) * f.e1 + (pr.r * sa) * f.e2);
  const V d0 = t1 - pr.p;
  const double L0 = Norm(d0);
  const V v0 = (1 / L0) * d0;
  out->t1 = t1;
  if (!jac) {
    ++t_counters.plain_shots;
    V x = t1, v = v0;
    Integrate(pr.A, &x, &v, len / pr.steps, pr.steps);
    out->x = x;
    out->v = v;
    EndConditions(pr, out);
    return;
  }
  ++t_counters.evaluations;
  const V dx0 = Mul(pr.a, (-pr.r * sa) * f.e1 + (pr.r * ca) * f.e2);
  const V dv0 = (1 / L0) * (dx0 - Dot(v0, dx0) * v0);
  State4 y{t1, v0, dx0, dv0};
  Integrate4(pr.A, &y, len / pr.steps, pr.steps);
  out->x = y.x;
  out->v = y.v;
  EndConditions(pr, out);
  const V n = Mul(pr.A, y.x), d = pr.s - y.x, b = Cross(n, y.v);
  const double dn = Norm(d), nn = Norm(n), h = dn * nn;
  const auto dR = [&](V ddx, V ddv, double* r0, double* r1) {
    *r0 = Dot(pr.AS, ddx);
    const V An = Mul(pr.A, ddx);
    const double dg = Dot(Cross(An, y.v), d) + Dot(Cross(n, ddv), d) - Dot(b, ddx);
    const double dh = -nn * Dot(d, ddx) / dn + dn * Dot(n, An) / nn;
    *r1 = (dg - out->R[1] * dh) / h;
  };
  dR(y.dx, y.dv, &out->J[0][0], &out->J[1][0]);
  dR(y.v, Accel(pr.A, y.x, y.v), &out->J[0][1], &out->J[1][1]);
}

// Damped Newton on (α, s). True when the end conditions hold and the end
// tangent points at S.
bool Newton(const Problem& pr, const Frame& f, double* alpha, double* len, const WrapEllipsoidOptions& o,
            Shot* shot) {
  Shoot(pr, f, *alpha, *len, true, shot);
  for (int it = 0; it < o.max_iterations; ++it) {
    if (shot->err <= o.tolerance) break;
    const double det = shot->J[0][0] * shot->J[1][1] - shot->J[0][1] * shot->J[1][0];
    if (det == 0 || !std::isfinite(det)) return false;
    const double da = -(shot->J[1][1] * shot->R[0] - shot->J[0][1] * shot->R[1]) / det;
    const double dl = -(-shot->J[1][0] * shot->R[0] + shot->J[0][0] * shot->R[1]) / det;
    // |Δα| ≤ 0.5 rad, s stays positive, the residual must fall.
    double step = std::min(1.0, 0.5 / std::max(std::abs(da), 1e-300));
    if (dl < 0) step = std::min(step, 0.5 * *len / -dl);
    Shot trial;
    bool taken = false;
    // Near the answer Newton is quadratic: when the full step should land
    // within the tolerance, try it without the variational equation first
    // (that shot is then the last one), and integrate with it only if not.
    if (step == 1 && shot->err * shot->err <= o.tolerance) {
      Shoot(pr, f, *alpha + da, *len + dl, false, &trial);
      if (trial.err <= o.tolerance && trial.forward) {
        *alpha += da;
        *len += dl;
        *shot = trial;
        break;
      }
    }
    for (int k = 0; k < 12; ++k, step *= 0.5) {
      Shoot(pr, f, *alpha + step * da, *len + step * dl, true, &trial);
      if (trial.err < shot->err) {
        taken = true;
        break;
      }
    }
    if (!taken) return false;
    *alpha += step * da;
    *len += step * dl;
    *shot = trial;
  }
  return shot->err <= o.tolerance && shot->forward && *len > 0;
}

struct Solution {
  Frame f;
  double alpha = 0, len = 0;
  Shot shot;
  bool ok = false;
};

double PathLength(const Problem& pr, const Shot& sh, double len) {
  return Norm(sh.t1 - pr.p) + len + Norm(pr.s - sh.x);
}

// Robust solve: L(α) sampled round P's horizon (each geodesic shot until it
// reaches S's horizon, with the crossing interpolated), Newton from every
// local minimum of the samples and from the great-circle start; of the taut
// strings found, the side rule's choice (wrap_ellipsoid.h).
Solution Robust(const Problem& pr, V side, const WrapEllipsoidOptions& o) {
  ++t_counters.robust_solves;
  Solution best;
  best.f = GreatCircleFrame(pr);
  const int K = o.samples;
  const double amin = std::min({pr.a.x, pr.a.y, pr.a.z}), amax = std::max({pr.a.x, pr.a.y, pr.a.z});
  const double h = amin / 4, smax = kPi * amax;
  std::vector<double> L(K, kInf), S(K, 0);
  for (int k = 0; k < K; ++k) {
    const double alpha = -kPi + 2 * kPi * k / K;
    const V t1 = Tangent1(pr, best.f, alpha);
    V x = t1, v = (1 / Norm(t1 - pr.p)) * (t1 - pr.p);
    double r_prev = Dot(x, pr.AS) - 1;
    if (r_prev >= 0) continue;  // T1 already in S's view: no arc on this side
    for (double s_acc = 0; s_acc < smax; s_acc += h) {
      const V x_prev = x;
      Integrate(pr.A, &x, &v, h, 1);
      const double r = Dot(x, pr.AS) - 1;
      if (r >= 0) {
        const double t = r_prev / (r_prev - r);  // linear interpolation of the crossing
        const V xc = x_prev + t * (x - x_prev);
        S[k] = s_acc + t * h;
        L[k] = Norm(t1 - pr.p) + S[k] + Norm(pr.s - xc);
        break;
      }
      r_prev = r;
    }
  }
  struct Cand {
    double alpha, len, L, side;
    Shot shot;
  };
  std::vector<Cand> cands;
  const auto add = [&](double alpha, double len, const Shot& sh) {
    const double a = std::remainder(alpha, 2 * kPi);
    for (const Cand& c : cands)
      if (std::abs(std::remainder(c.alpha - a, 2 * kPi)) < 1e-7 && std::abs(c.len - len) < 1e-9) return;
    cands.push_back({a, len, PathLength(pr, sh, len), Dot(side, 0.5 * (sh.t1 + sh.x)), sh});
  };
  const auto try_from = [&](double alpha, double len) {
    Shot sh;
    if (Newton(pr, best.f, &alpha, &len, o, &sh)) add(alpha, len, sh);
  };
  {
    // The great-circle start; its result stays the (unconverged) answer if nothing converges.
    double alpha = 0, len = GreatCircleLength(pr, best.f);
    const bool ok = Newton(pr, best.f, &alpha, &len, o, &best.shot);
    best.alpha = alpha;
    best.len = len;
    if (ok) add(alpha, len, best.shot);
  }
  for (int k = 0; k < K; ++k) {
    const double lp = L[(k + K - 1) % K], ln = L[(k + 1) % K];
    if (std::isfinite(L[k]) && S[k] > 0 && L[k] <= lp && L[k] <= ln) try_from(-kPi + 2 * kPi * k / K, S[k]);
  }
  if (cands.empty()) return best;
  double lmin = kInf;
  for (const Cand& c : cands) lmin = std::min(lmin, c.L);
  const double margin = (pr.a.x + pr.a.y + pr.a.z) / 3;
  const bool sided = Dot(side, side) > 0;
  const Cand* pick = nullptr;
  for (const Cand& c : cands) {
    if (c.L > lmin + (sided ? margin : 0.0)) continue;
    if (!pick || (sided ? (c.side > pick->side || (c.side == pick->side && c.L < pick->L)) : c.L < pick->L)) pick = &c;
  }
  best.alpha = pick->alpha;
  best.len = pick->len;
  best.shot = pick->shot;
  best.ok = true;
  return best;
}

// ------------------------------------------------------------------ node table
struct NodeKey {
  double a[3], side[3], cell_p, cell_s, tol;
  int steps, samples, max_it;
  long long qp[3], qs[3];
  bool operator==(const NodeKey& o) const {
    for (int j = 0; j < 3; ++j)
      if (a[j] != o.a[j] || side[j] != o.side[j] || qp[j] != o.qp[j] || qs[j] != o.qs[j]) return false;
    return cell_p == o.cell_p && cell_s == o.cell_s && tol == o.tol && steps == o.steps && samples == o.samples &&
           max_it == o.max_it;
  }
};
struct Node {
  NodeKey key;
  bool used = false, valid = false;
  V e1;                 // the node's horizon frame hint (great-circle frame at the node)
  double alpha = 0, len = 0;
  double dz[2][6] = {};  // d(α, s)/d(p, s) [rad/m, m/m]
  double J[2][2] = {};    // end conditions' Jacobian in (α, s) at the node
  double dJ[6][2][2] = {};  // its derivative along the solutions, per component of (p, s) [1/m]
};
constexpr int kTableSize = 4096;

uint64_t Mix(uint64_t h, uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  return h;
}

std::vector<Node>& Table() {
  thread_local std::vector<Node> table(kTableSize);
  return table;
}

void BuildNode(Node* node, const WrapEllipsoidOptions& o) {
  ++t_counters.nodes_built;
  const NodeKey& k = node->key;
  const V a{k.a[0], k.a[1], k.a[2]}, side{k.side[0], k.side[1], k.side[2]};
  const V p{k.qp[0] * k.cell_p, k.qp[1] * k.cell_p, k.qp[2] * k.cell_p};
  const V s{k.qs[0] * k.cell_s, k.qs[1] * k.cell_s, k.qs[2] * k.cell_s};
  node->used = true;
  node->valid = false;
  const Problem pr = Setup(p, s, a, k.steps);
  if (pr.inside || !pr.active) return;
  const Solution sol = Robust(pr, side, o);
  if (!sol.ok) return;
  node->e1 = sol.f.e1;
  node->alpha = sol.alpha;
  node->len = sol.len;
  // Implicit function theorem: J·dz = −∂R/∂θ, θ = (p, s). ∂R/∂s in closed form
  // (the shot does not depend on s), ∂R/∂p by central differences of the shot
  // (T1, its direction and the projected horizon frame move with p).
  Shot sh;  // the Jacobian at the answer (Newton's last shot may have been a plain one)
  Shoot(pr, sol.f, sol.alpha, sol.len, true, &sh);
  double dR[2][6];
  const V n = Mul(pr.A, sh.x), d = pr.s - sh.x, b = Cross(n, sh.v);
  const double dn = Norm(d), nn = Norm(n), hh = dn * nn;
  const V dR0s = n, dR1s = (1 / hh) * (b - (sh.R[1] * nn / dn) * d);
  const double ds_[2][3] = {{dR0s.x, dR0s.y, dR0s.z}, {dR1s.x, dR1s.y, dR1s.z}};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j) dR[i][3 + j] = ds_[i][j];
  const double hp = 1e-7 * Norm(a);
  for (int j = 0; j < 3; ++j) {
    double r[2][2];
    for (int sgn = 0; sgn < 2; ++sgn) {
      V pp = p;
      (j == 0 ? pp.x : j == 1 ? pp.y : pp.z) += (sgn ? -hp : hp);
      const Problem pj = Setup(pp, s, a, k.steps);
      Shot sj;
      Shoot(pj, PerpFrame(pj, sol.f.e1), sol.alpha, sol.len, false, &sj);
      r[sgn][0] = sj.R[0];
      r[sgn][1] = sj.R[1];
    }
    dR[0][j] = (r[0][0] - r[1][0]) / (2 * hp);
    dR[1][j] = (r[0][1] - r[1][1]) / (2 * hp);
  }
  const double det = sh.J[0][0] * sh.J[1][1] - sh.J[0][1] * sh.J[1][0];
  if (det == 0 || !std::isfinite(det)) return;
  for (int j = 0; j < 6; ++j) {
    node->dz[0][j] = -(sh.J[1][1] * dR[0][j] - sh.J[0][1] * dR[1][j]) / det;
    node->dz[1][j] = -(-sh.J[1][0] * dR[0][j] + sh.J[0][0] * dR[1][j]) / det;
  }
  // The Jacobian along the solutions (central differences over a quarter
  // cell, at the first-order predicted answers): queries then take chord
  // steps with J predicted to first order, no variational equation.
  std::memcpy(node->J, sh.J, sizeof(node->J));
  for (int j = 0; j < 6; ++j) {
    const double h = 0.25 * (j < 3 ? k.cell_p : k.cell_s);
    double Jpm[2][2][2];
    for (int sgn = 0; sgn < 2; ++sgn) {
      const double e = sgn ? -h : h;
      V pp = p, ss = s;
      V& tgt = j < 3 ? pp : ss;
      (j % 3 == 0 ? tgt.x : j % 3 == 1 ? tgt.y : tgt.z) += e;
      const Problem pj = Setup(pp, ss, a, k.steps);
      Shot sj;
      Shoot(pj, PerpFrame(pj, sol.f.e1), sol.alpha + e * node->dz[0][j], sol.len + e * node->dz[1][j], true, &sj);
      std::memcpy(Jpm[sgn], sj.J, sizeof(sj.J));
    }
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) node->dJ[j][r][c] = (Jpm[0][r][c] - Jpm[1][r][c]) / (2 * h);
  }
  node->valid = true;
}

const Node& Lookup(V p, V s, V a, V side, const WrapEllipsoidOptions& o) {
  NodeKey key;
  key.a[0] = a.x, key.a[1] = a.y, key.a[2] = a.z;
  key.side[0] = side.x, key.side[1] = side.y, key.side[2] = side.z;
  key.cell_p = o.cell_p;
  key.cell_s = o.cell_s;
  key.tol = o.tolerance;
  key.steps = o.rk4_steps;
  key.samples = o.samples;
  key.max_it = o.max_iterations;
  const double pv[3] = {p.x, p.y, p.z}, sv[3] = {s.x, s.y, s.z};
  uint64_t h = 0;
  for (int j = 0; j < 3; ++j) {
    key.qp[j] = std::llround(pv[j] / o.cell_p);
    key.qs[j] = std::llround(sv[j] / o.cell_s);
    h = Mix(Mix(h, static_cast<uint64_t>(key.qp[j])), static_cast<uint64_t>(key.qs[j]));
  }
  uint64_t ah;
  std::memcpy(&ah, &key.a[0], sizeof(ah));
  h = Mix(h, ah);
  Node& node = Table()[h % kTableSize];
  if (!(node.used && node.key == key)) {
    node.key = key;
    BuildNode(&node, o);
  }
  return node;
}

// The answer in E (what the result memo keeps).
struct Local {
  V t1, t2;
  double length = 0, angle = 0;
  bool converged = false;
};

Local ToLocal(const Problem& pr, const Solution& sol, bool converged) {
  return {sol.shot.t1, sol.shot.x, PathLength(pr, sol.shot, sol.len), sol.len / ((pr.a.x + pr.a.y + pr.a.z) / 3),
          converged};
}

WrapResult Finish(const SimTK::Transform& X_GE, const Local& l) {
  WrapResult out;
  out.active = true;
  out.converged = l.converged;
  out.angle = l.angle;
  out.length = l.length;
  out.t1 = X_GE * ToVec3(l.t1);
  out.t2 = X_GE * ToVec3(l.t2);
  return out;
}

// Result memo: the last answers of this thread, keyed by the exact inputs in E
// (the paths of one state are asked for again by lengths, moment arms and
// forces at the same q). A pure function's memo: bit-neutral.
struct MemoEntry {
  bool used = false;
  double key[12];
  WrapEllipsoidOptions o;
  Local value;
};
constexpr int kMemoSize = 64;

bool SameOptions(const WrapEllipsoidOptions& a, const WrapEllipsoidOptions& b) {
  return a.rk4_steps == b.rk4_steps && a.max_iterations == b.max_iterations && a.tolerance == b.tolerance &&
         a.samples == b.samples && a.cell_p == b.cell_p && a.cell_s == b.cell_s;
}

std::vector<MemoEntry>& Memo() {
  thread_local std::vector<MemoEntry> memo(kMemoSize);
  return memo;
}

MemoEntry& MemoSlot(const double key[12]) {
  std::vector<MemoEntry>& memo = Memo();
  uint64_t h = 0;
  for (int j = 0; j < 6; ++j) {
    uint64_t b;
    std::memcpy(&b, &key[j], sizeof(b));
    h = Mix(h, b);
  }
  return memo[h % kMemoSize];
}

// The problem in E and the straight answer (what is returned without a wrap).
struct Prepared {
  WrapResult straight;
  V p, s, a, side;
  Problem pr;
};

Prepared Prepare(const SimTK::Vec3& P, const SimTK::Vec3& S, const SimTK::Transform& X_GE,
                 const SimTK::Vec3& semi_axes, const SimTK::Vec3& side_axis, int steps) {
  Prepared q;
  q.straight.length = (S - P).norm();
  q.p = ToV(~X_GE * P);
  q.s = ToV(~X_GE * S);
  q.a = ToV(semi_axes);
  q.side = ToV(side_axis);
  q.pr = Setup(q.p, q.s, q.a, steps);
  q.straight.inside = q.pr.inside;
  return q;
}

}  // namespace

void WrapEllipsoidOptions::validate() const {
  if (rk4_steps < 1) throw InputError("", "wrap_ellipsoid/rk4_steps", "expected >= 1");
  if (max_iterations < 1) throw InputError("", "wrap_ellipsoid/max_iterations", "expected >= 1");
  if (!(tolerance > 0)) throw InputError("", "wrap_ellipsoid/tolerance", "expected > 0");
  if (samples < 4) throw InputError("", "wrap_ellipsoid/samples", "expected >= 4");
  if (!(cell_p > 0) || !(cell_s > 0)) throw InputError("", "wrap_ellipsoid/cell_p, cell_s", "expected > 0");
}

WrapEllipsoidCounters& ThreadWrapEllipsoidCounters() { return t_counters; }

void ClearWrapEllipsoidNodes() {
  for (Node& n : Table()) n.used = false;
  for (MemoEntry& m : Memo()) m.used = false;
}

WrapResult WrapEllipsoid(const SimTK::Vec3& P, const SimTK::Vec3& S, const SimTK::Transform& X_GE,
                         const SimTK::Vec3& semi_axes, const SimTK::Vec3& side_axis, const WrapEllipsoidOptions& o) {
  const Prepared q = Prepare(P, S, X_GE, semi_axes, side_axis, o.rk4_steps);
  if (q.pr.inside || !q.pr.active) return q.straight;
  const Problem& pr = q.pr;
  const V &p = q.p, &s = q.s, &a = q.a, &side = q.side;
  const double key[12] = {p.x, p.y, p.z, s.x, s.y, s.z, a.x, a.y, a.z, side.x, side.y, side.z};
  MemoEntry& memo = MemoSlot(key);
  if (memo.used && std::equal(key, key + 12, memo.key) && SameOptions(memo.o, o)) return Finish(X_GE, memo.value);
  ++t_counters.queries;
  const Node& node = Lookup(p, s, a, side, o);
  Solution sol;
  if (node.valid) {
    // First-order prediction from the node, in the node's (projected) frame.
    const double dth[6] = {p.x - node.key.qp[0] * o.cell_p, p.y - node.key.qp[1] * o.cell_p,
                           p.z - node.key.qp[2] * o.cell_p, s.x - node.key.qs[0] * o.cell_s,
                           s.y - node.key.qs[1] * o.cell_s, s.z - node.key.qs[2] * o.cell_s};
    sol.f = PerpFrame(pr, node.e1);
    sol.alpha = node.alpha;
    sol.len = node.len;
    for (int j = 0; j < 6; ++j) {
      sol.alpha += node.dz[0][j] * dth[j];
      sol.len += node.dz[1][j] * dth[j];
    }
    if (!(sol.len > 0)) sol.len = 0.5 * node.len;
    // Chord steps with the Jacobian predicted to first order: the predicted
    // answer is off by O(cell²) and J by O(cell²), so one step usually lands
    // within the tolerance; otherwise Newton takes over.
    double J[2][2];
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) {
        J[r][c] = node.J[r][c];
        for (int j = 0; j < 6; ++j) J[r][c] += node.dJ[j][r][c] * dth[j];
      }
    const double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    for (int it = 0; it < 3; ++it) {
      Shoot(pr, sol.f, sol.alpha, sol.len, false, &sol.shot);
      if (sol.shot.err <= o.tolerance) {
        sol.ok = sol.shot.forward && sol.len > 0;
        break;
      }
      if (it == 2 || !(det != 0) || !(sol.shot.err < 1e-3)) break;
      const double da = -(J[1][1] * sol.shot.R[0] - J[0][1] * sol.shot.R[1]) / det;
      const double dl = -(-J[1][0] * sol.shot.R[0] + J[0][0] * sol.shot.R[1]) / det;
      sol.alpha += da;
      sol.len += dl;
    }
  } else {
    sol.f = GreatCircleFrame(pr);
    sol.alpha = 0;
    sol.len = GreatCircleLength(pr, sol.f);
  }
  if (!sol.ok) sol.ok = Newton(pr, sol.f, &sol.alpha, &sol.len, o, &sol.shot);
  if (!sol.ok) {
    ++t_counters.fallbacks;
    const Solution r = Robust(pr, side, o);
    if (r.ok) sol = r;
  }
  memo.used = true;
  std::copy(key, key + 12, memo.key);
  memo.o = o;
  memo.value = ToLocal(pr, sol, sol.ok);
  return Finish(X_GE, memo.value);
}

WrapResult WrapEllipsoidRobust(const SimTK::Vec3& P, const SimTK::Vec3& S, const SimTK::Transform& X_GE,
                               const SimTK::Vec3& semi_axes, const SimTK::Vec3& side_axis,
                               const WrapEllipsoidOptions& o) {
  const Prepared q = Prepare(P, S, X_GE, semi_axes, side_axis, o.rk4_steps);
  if (q.pr.inside || !q.pr.active) return q.straight;
  const Solution sol = Robust(q.pr, q.side, o);
  return Finish(X_GE, ToLocal(q.pr, sol, sol.ok));
}

}  // namespace msk
