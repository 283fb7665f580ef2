// Oracle tests of the geodesic ellipsoid wrap (pipeline/model/wrap_ellipsoid.h):
// a sphere reproduces the great-circle wrap exactly; in a principal plane the
// geodesic is the plane's ellipse, whose tangent-to-tangent arc we integrate
// independently; the length is stationary in the contact points (∂l/∂P is the
// unit vector from T1 to P — what makes point forces at T1, T2 equal −T∂l/∂q);
// lift-off is C¹ and a segment that misses the ellipsoid stays straight; the
// side rule picks the quadrant's taut string where two compete; the tabulated
// start (node table) gives the robust solve's answer, and the answer does not
// depend on what was evaluated before or in which thread.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <thread>
#include <vector>

#include "pipeline/core/error.h"
#include "pipeline/core/units.h"
#include "pipeline/model/wrap_ellipsoid.h"

namespace msk {
namespace {

using SimTK::Vec3;

TEST(WrapEllipsoid, SphereIsTheGreatCircleWrap) {
  const SimTK::Transform X(SimTK::Rotation(0.3, SimTK::XAxis), Vec3(0.01, -0.02, 0.005));
  const Vec3 P = X * Vec3(0.06, 0.004, 0.001), S = X * Vec3(-0.045, 0.02, 0.006);
  const double R = 0.02;
  const WrapResult e = WrapEllipsoid(P, S, X, Vec3(R, R, R));
  const WrapResult g = WrapSphere(P, S, X.p(), R);
  ASSERT_TRUE(e.active && g.active && e.converged);
  EXPECT_NEAR(e.length, g.length, 1e-9);
  EXPECT_NEAR((e.t1 - g.t1).norm(), 0, 1e-7);
  EXPECT_NEAR((e.t2 - g.t2).norm(), 0, 1e-7);
}

// Arc length of the ellipse (A cos t, B sin t) between t0 and t1 (Simpson, fine).
double EllipseArc(double A, double B, double t0, double t1) {
  const int n = 20000;
  const double h = (t1 - t0) / n;
  double sum = 0;
  for (int k = 0; k <= n; ++k) {
    const double t = t0 + k * h, f = std::hypot(A * std::sin(t), B * std::cos(t));
    sum += (k == 0 || k == n ? 1 : (k % 2 ? 4 : 2)) * f;
  }
  return sum * h / 3;
}
// Parameter of the tangent point from an outside point (px, py) on the side
// that is counter-clockwise (sign +1) or clockwise (−1) of it.
double TangentParameter(double A, double B, double px, double py, double sign) {
  // In the scaled circle the tangent points are at angle atan2(y, x) ± acos(1/ρ).
  const double x = px / A, y = py / B;
  return std::atan2(y, x) + sign * std::acos(1 / std::hypot(x, y));
}

TEST(WrapEllipsoid, PrincipalPlaneGeodesicIsTheEllipseArc) {
  const double a = 0.018, b = 0.025, c = 0.035;
  const SimTK::Transform X;  // ellipsoid frame = ground
  const Vec3 P(0.05, 0.012, 0), S(-0.04, 0.03, 0);  // z = 0: the (a, b) ellipse
  const WrapResult r = WrapEllipsoid(P, S, X, Vec3(a, b, c));
  ASSERT_TRUE(r.active && r.converged);
  EXPECT_NEAR(r.t1[2], 0, 1e-12);
  EXPECT_NEAR(r.t2[2], 0, 1e-12);
  // The path goes over the +y side (the segment passes above the centre).
  const double t_p = TangentParameter(a, b, P[0], P[1], +1), t_s = TangentParameter(a, b, S[0], S[1], -1);
  const Vec3 T1(a * std::cos(t_p), b * std::sin(t_p), 0), T2(a * std::cos(t_s), b * std::sin(t_s), 0);
  EXPECT_NEAR((r.t1 - T1).norm(), 0, 1e-8);
  EXPECT_NEAR((r.t2 - T2).norm(), 0, 1e-8);
  const double expected = (T1 - P).norm() + EllipseArc(a, b, t_p, t_s) + (S - T2).norm();
  EXPECT_NEAR(r.length, expected, 1e-9);  // RK4 error at 24 steps is below this
}

TEST(WrapEllipsoid, LengthIsStationaryInTheContactPoints) {
  // Off the principal planes, rotated: ∂l/∂P = (P − T1)/|P − T1| and ∂l/∂S =
  // (S − T2)/|S − T2| (central differences), i.e. the envelope theorem holds.
  const SimTK::Transform X(SimTK::Rotation(SimTK::BodyRotationSequence, 0.4, SimTK::XAxis, -0.7, SimTK::YAxis,
                                           1.1, SimTK::ZAxis),
                           Vec3(0.003, -0.287, -0.007));
  const Vec3 a(0.018, 0.025, 0.035);
  const Vec3 P = X * Vec3(0.045, 0.012, 0.018), S = X * Vec3(-0.03, 0.016, -0.03);
  const WrapResult r = WrapEllipsoid(P, S, X, a);
  ASSERT_TRUE(r.active && r.converged);
  const double h = 1e-7;
  for (int k = 0; k < 3; ++k) {
    Vec3 e(0);
    e[k] = h;
    const double dp = (WrapEllipsoid(P + e, S, X, a).length - WrapEllipsoid(P - e, S, X, a).length) / (2 * h);
    const double ds = (WrapEllipsoid(P, S + e, X, a).length - WrapEllipsoid(P, S - e, X, a).length) / (2 * h);
    EXPECT_NEAR(dp, ((P - r.t1) / (P - r.t1).norm())[k], 2e-6);
    EXPECT_NEAR(ds, ((S - r.t2) / (S - r.t2).norm())[k], 2e-6);
  }
}

TEST(WrapEllipsoid, LiftOffIsContinuousAndMissesStayStraight) {
  const Vec3 a(0.018, 0.025, 0.035);
  const SimTK::Transform X;
  // Move S so that the segment slides off the +y side of the ellipsoid; the
  // excess length l − |S − P| and its slope go to 0 together.
  double prev_excess = 1, prev_slope = 1;
  bool saw_off = false;
  for (double y = 0.020; y <= 0.0262; y += 0.0002) {
    const Vec3 P(0.05, y, 0.004), S(-0.05, y, -0.003);
    const WrapResult r = WrapEllipsoid(P, S, X, a);
    const double excess = r.length - (S - P).norm();
    EXPECT_GE(excess, -1e-15);
    if (!r.active) {
      saw_off = true;
      EXPECT_EQ(excess, 0);
      EXPECT_LT(prev_excess, 1e-6);  // the last wrapped excess was already tiny
      break;
    }
    EXPECT_TRUE(r.converged) << "y = " << y;
    const double slope = (prev_excess - excess) / 0.0002;
    if (prev_excess < 1) {
      EXPECT_LT(slope, prev_slope + 1e-9) << "y = " << y;  // excess flattens out
    }
    prev_slope = slope;
    prev_excess = excess;
  }
  EXPECT_TRUE(saw_off);
  // A segment beside the ellipsoid: no wrap, straight length.
  const WrapResult miss = WrapEllipsoid(Vec3(0.05, 0.04, 0), Vec3(-0.05, 0.04, 0), X, a);
  EXPECT_FALSE(miss.active);
  EXPECT_DOUBLE_EQ(miss.length, 0.1);
  // An end inside: flagged, straight.
  const WrapResult in = WrapEllipsoid(Vec3(0.0, 0.0, 0.01), Vec3(-0.05, 0.04, 0), X, a);
  EXPECT_TRUE(in.inside);
  EXPECT_FALSE(in.active);
}

// ECRL's first segment at full elbow extension, in the Elbow_PT_ECRL frame
// (semi-axes 18, 25, 35 mm): two taut strings, one over the posterior (−x)
// face, 187.66 mm, one over the anterior (+x) face, 188.87 mm.
const Vec3 kEcrlAxes(0.018, 0.025, 0.035), kEcrlP(0.0069, 0.0237, 0.0210), kEcrlS(-0.0585, -0.1474, 0.0139);

void ExpectStationary(const Vec3& P, const Vec3& S, const Vec3& a, const Vec3& side, const WrapResult& r) {
  const double h = 1e-7;
  for (int k = 0; k < 3; ++k) {
    Vec3 e(0);
    e[k] = h;
    const SimTK::Transform X;
    const double ds = (WrapEllipsoidRobust(P, S + e, X, a, side).length - WrapEllipsoidRobust(P, S - e, X, a, side).length) / (2 * h);
    EXPECT_NEAR(ds, ((S - r.t2) / (S - r.t2).norm())[k], 3e-6);
  }
}

TEST(WrapEllipsoid, SideRulePicksTheQuadrantsTautString) {
  const SimTK::Transform X;
  const WrapResult plus_x = WrapEllipsoidRobust(kEcrlP, kEcrlS, X, kEcrlAxes, Vec3(1, 0, 0));
  const WrapResult any = WrapEllipsoidRobust(kEcrlP, kEcrlS, X, kEcrlAxes, Vec3(0));
  const WrapResult minus_x = WrapEllipsoidRobust(kEcrlP, kEcrlS, X, kEcrlAxes, Vec3(-1, 0, 0));
  ASSERT_TRUE(plus_x.active && plus_x.converged && any.active && any.converged);
  // Side 0 is the shortest string, over the −x face; "x" keeps the +x one,
  // 1.2 mm longer; "−x" is the shortest here as well.
  EXPECT_LT(any.t1[0], 0);
  EXPECT_LT(any.t2[0], 0);
  EXPECT_GT(plus_x.t1[0], 0.008);
  EXPECT_GT(plus_x.t2[0], 0.005);
  EXPECT_NEAR(plus_x.length - any.length, 1.21e-3, 0.02e-3);
  EXPECT_EQ(minus_x.length, any.length);
  // Both are taut strings (stationary: ∂l/∂S is the unit vector from T2 to S).
  ExpectStationary(kEcrlP, kEcrlS, kEcrlAxes, Vec3(1, 0, 0), plus_x);
  ExpectStationary(kEcrlP, kEcrlS, kEcrlAxes, Vec3(0), any);
  // The tabulated solve agrees with the robust one on each side.
  EXPECT_NEAR(WrapEllipsoid(kEcrlP, kEcrlS, X, kEcrlAxes, Vec3(1, 0, 0)).length, plus_x.length, 1e-11);
  EXPECT_NEAR(WrapEllipsoid(kEcrlP, kEcrlS, X, kEcrlAxes, Vec3(0)).length, any.length, 1e-11);
}

// Queries scattered round the ECRL geometry (S within ±3 mm of a path of 40
// mm, P within ±0.2 mm), rotated into a general frame.
struct Query {
  Vec3 P, S;
};
std::vector<Query> Scatter(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Query> q;
  for (int k = 0; k < n; ++k) {
    const double t = (k + 0.5) / n;
    const Vec3 S = kEcrlS + Vec3(0.04 * t, 0.01 * t, 0) + 0.003 * Vec3(u(rng), u(rng), u(rng));
    q.push_back({kEcrlP + 0.0002 * Vec3(u(rng), u(rng), u(rng)), S});
  }
  return q;
}
const SimTK::Transform kFrame(SimTK::Rotation(SimTK::BodyRotationSequence, 0.3, SimTK::XAxis, -0.5, SimTK::YAxis, 0.9,
                                              SimTK::ZAxis),
                              Vec3(0.003, -0.287, -0.007));

TEST(WrapEllipsoid, TabulatedStartGivesTheRobustAnswer) {
  ClearWrapEllipsoidNodes();
  ThreadWrapEllipsoidCounters() = WrapEllipsoidCounters{};
  const std::vector<Query> qs = Scatter(300, 7);
  std::vector<WrapResult> tab;
  for (const Query& q : qs) tab.push_back(WrapEllipsoid(kFrame * q.P, kFrame * q.S, kFrame, kEcrlAxes, Vec3(1, 0, 0)));
  const WrapEllipsoidCounters c = ThreadWrapEllipsoidCounters();
  int active = 0;
  for (size_t k = 0; k < qs.size(); ++k) {
    const WrapResult& r = tab[k];
    const WrapResult ref = WrapEllipsoidRobust(kFrame * qs[k].P, kFrame * qs[k].S, kFrame, kEcrlAxes, Vec3(1, 0, 0));
    ASSERT_EQ(r.active, ref.active);
    if (!r.active) continue;
    ++active;
    EXPECT_TRUE(r.converged && ref.converged);
    // Both meet the end conditions to 1e-9 (a few 1e-11 m on these arcs).
    EXPECT_NEAR(r.length, ref.length, 1e-12);
    EXPECT_LT((r.t1 - ref.t1).norm(), 1e-10);
    EXPECT_LT((r.t2 - ref.t2).norm(), 1e-10);
  }
  EXPECT_GT(active, 250);
  // Every query started from its cell node's prediction (up to half a cell
  // away): the only robust solves were the nodes', none was a fall-back.
  EXPECT_EQ(c.queries, active);
  EXPECT_EQ(c.fallbacks, 0);
  EXPECT_EQ(c.robust_solves, c.nodes_built);
}

TEST(WrapEllipsoid, NearbyQueriesReuseTheirNode) {
  ClearWrapEllipsoidNodes();
  const SimTK::Transform X;
  WrapEllipsoid(kEcrlP, kEcrlS, X, kEcrlAxes, Vec3(1, 0, 0));
  ThreadWrapEllipsoidCounters() = WrapEllipsoidCounters{};
  // 50 queries within 20 µm of it (an integrator's Newton iterations), all in
  // the same cells: no node is built, no robust solve, no fall-back.
  for (int k = 1; k <= 50; ++k) {
    const double d = 2e-5 * std::sin(0.7 * k);
    const WrapResult r = WrapEllipsoid(kEcrlP, kEcrlS + Vec3(d, -0.5 * d, 0.3 * d), X, kEcrlAxes, Vec3(1, 0, 0));
    EXPECT_TRUE(r.active && r.converged);
  }
  const WrapEllipsoidCounters c = ThreadWrapEllipsoidCounters();
  EXPECT_EQ(c.queries, 50);
  EXPECT_LE(c.nodes_built, 1);  // unless kEcrlS sits on a cell boundary
  EXPECT_LE(c.robust_solves, 1);
  EXPECT_EQ(c.fallbacks, 0);
}

// Bits of every answer, in query order.
std::vector<double> Answers(const std::vector<Query>& qs, bool reverse) {
  std::vector<double> out(qs.size() * 7);
  for (size_t n = 0; n < qs.size(); ++n) {
    const size_t k = reverse ? qs.size() - 1 - n : n;
    const WrapResult r = WrapEllipsoid(kFrame * qs[k].P, kFrame * qs[k].S, kFrame, kEcrlAxes, Vec3(1, 0, 0));
    const double v[7] = {r.length, r.active ? r.t1[0] : 0, r.active ? r.t1[1] : 0, r.active ? r.t1[2] : 0,
                         r.active ? r.t2[0] : 0, r.active ? r.t2[1] : 0, r.active ? r.t2[2] : 0};
    std::copy(v, v + 7, out.begin() + 7 * k);
  }
  return out;
}

TEST(WrapEllipsoid, AnswersDoNotDependOnWhatWasEvaluatedBefore) {
  const std::vector<Query> qs = Scatter(200, 11);
  ClearWrapEllipsoidNodes();
  const std::vector<double> forward = Answers(qs, false);
  ClearWrapEllipsoidNodes();
  const std::vector<double> backward = Answers(qs, true);
  const std::vector<double> again = Answers(qs, false);  // warm table and memo
  std::vector<double> other_thread;
  std::thread([&] { other_thread = Answers(qs, true); }).join();
  ASSERT_EQ(forward.size(), backward.size());
  EXPECT_EQ(0, std::memcmp(forward.data(), backward.data(), forward.size() * sizeof(double)));
  EXPECT_EQ(0, std::memcmp(forward.data(), again.data(), forward.size() * sizeof(double)));
  EXPECT_EQ(0, std::memcmp(forward.data(), other_thread.data(), forward.size() * sizeof(double)));
}

TEST(WrapEllipsoid, OptionsValidate) {
  WrapEllipsoidOptions o;
  EXPECT_NO_THROW(o.validate());
  o.rk4_steps = 0;
  EXPECT_THROW(o.validate(), InputError);
  o = WrapEllipsoidOptions{};
  o.samples = 3;
  EXPECT_THROW(o.validate(), InputError);
  o = WrapEllipsoidOptions{};
  o.cell_s = 0;
  EXPECT_THROW(o.validate(), InputError);
}

}  // namespace
}  // namespace msk
