// arm16's moment arms against the published regression of its source model
// (datasets/reference/moment_arms_rankin_neptune_2012.json, read as
// datasets/reference/README_moment_arms.md says) over the task's joint ranges:
// every entry within max(20 %, 2 mm) of the reference, except the documented
// exceptions below, which are held to their own (measured, looser) bound so
// that they cannot get worse unnoticed. Plus the reading itself: at neutral
// flexion the half-angle reading and the full-angle one agree (the terms in
// flexion vanish), at 50° they do not — the issue-11 task-posture check.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "pipeline/core/units.h"
#include "pipeline/model/arm.h"
#include "pipeline/model/spec_to_simbody.h"
#include "tests/common/shipped_arm.h"

namespace msk {
namespace {

using testing::ShippedArm;

// Joint ranges the comparison covers [deg]. "movements": the span of q_d over
// the approach, theta_x and theta_y movements of `make demo` (out/movements.h5,
// paper.json, main at 685542e) — what CMC and the synergies see. "trials": the
// span of q over the 8 ILC trials of the high-precision condition (paper.json
// with 8 trials, issue-11 model) — the peg is turned upright and pushed in,
// so pronation, deviation and flexion sweep far wider.
struct Ranges {
  const char* name;
  double lo[5], hi[5];
};
const Ranges kMovements = {"movements", {-42.31, 32.35, 20.99, -3.45, 38.38}, {-40.44, 38.66, 41.67, 8.94, 50.52}};
const Ranges kTrials = {"trials", {-42.31, 19.82, -52.13, -6.00, -35.91}, {6.87, 34.85, 26.21, 24.58, 45.64}};

// Entries allowed outside max(20 %, 2 mm) in a range set, with their bound [m]
// (the measured worst difference, rounded up).
struct Exception { const Ranges* ranges; const char* muscle; const char* coordinate; double bound; const char* reason; };
const char kEcuTorus[] =
    "ECU in wrist extension at large ulnar deviation (flexion -36 deg, deviation 25 deg): the flexion arm is up "
    "to 6.4 mm and the deviation arm 4.7 mm above the regression. The source's own path: OpenSim's WrapTorus "
    "construction on the source's ECU points is as far off there (EcuFollowsTheSourcesOwnTorusConstruction, "
    "TheEcuExceptionIsTheSourcesOwnGap); so are a straight P5-P6 and the tendon held at the torus centre. "
    "The regression was fitted to the Holzbaur 2005 model, whose ECU path the MoBL-ARMS file does not reproduce "
    "here; elsewhere ECU is within 2 mm";
const Exception kExceptions[] = {
    {&kTrials, "ECU", "flexion", 0.0065, kEcuTorus},
    {&kTrials, "ECU", "deviation", 0.0050, kEcuTorus},
};

struct Entry {
  std::string muscle, coordinate, form;
  std::vector<std::pair<int, double>> variables;  // coordinate index, scale
  double output_scale = 1;
  std::vector<double> coefficients;
};

struct Reference {
  std::map<std::string, std::vector<std::string>> forms;
  std::vector<Entry> entries;
};

int CoordinateIndex(const std::string& name) {
  for (int k = 0; k < 5; ++k)
    if (kArmCoordinateNames[k] == name) return k;
  ADD_FAILURE() << "unknown coordinate " << name;
  return 0;
}

const Reference& LoadReference() {
  static const Reference ref = [] {
    Reference r;
    std::ifstream in(std::string(MSK_SOURCE_DIR) + "/datasets/reference/moment_arms_rankin_neptune_2012.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    for (const auto& [name, terms] : j["forms"].items()) r.forms[name] = terms.get<std::vector<std::string>>();
    for (const auto& e : j["entries"]) {
      Entry x;
      x.muscle = e["muscle"];
      x.coordinate = e["coordinate"];
      x.form = e["form"];
      for (const auto& v : e["variables"]) x.variables.push_back({CoordinateIndex(v["coordinate"]), v["scale"]});
      x.output_scale = e["output_scale"];
      x.coefficients = e["coefficients"].get<std::vector<double>>();
      r.entries.push_back(x);
    }
    return r;
  }();
  return ref;
}

// A term such as "q1^2*q2" at v = (v1, v2).
double Term(const std::string& t, const double v[2]) {
  if (t == "1") return 1;
  double prod = 1;
  size_t pos = 0;
  while (pos < t.size()) {
    size_t end = t.find('*', pos);
    if (end == std::string::npos) end = t.size();
    const std::string f = t.substr(pos, end - pos);  // "qK" or "qK^N"
    const int k = f[1] - '1';
    const int n = f.size() > 2 ? std::stoi(f.substr(3)) : 1;
    prod *= std::pow(v[k], n);
    pos = end + 1;
  }
  return prod;
}

double Evaluate(const Entry& e, const Vector5d& q, double flexion_scale_override = 0) {
  const auto& terms = LoadReference().forms.at(e.form);
  EXPECT_EQ(terms.size(), e.coefficients.size()) << e.muscle << " " << e.coordinate;
  double v[2] = {0, 0};
  for (size_t i = 0; i < e.variables.size(); ++i) {
    double scale = e.variables[i].second;
    if (flexion_scale_override > 0 && kArmCoordinateNames[e.variables[i].first] == std::string("flexion"))
      scale = flexion_scale_override;
    v[i] = scale * q[e.variables[i].first];
  }
  double r = 0;
  for (size_t k = 0; k < terms.size(); ++k) r += e.coefficients[k] * Term(terms[k], v);
  return e.output_scale * r;
}

int MuscleIndex(const std::string& name) {
  const auto names = ShippedArm().muscle_names();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  ADD_FAILURE() << "no muscle " << name;
  return 0;
}

const Exception* FindException(const Ranges& r, const Entry& e) {
  for (const auto& x : kExceptions)
    if (x.ranges == &r && e.muscle == x.muscle && e.coordinate == x.coordinate) return &x;
  return nullptr;
}

// 3⁵ grid over the ranges: every entry within max(20 %, 2 mm) or its exception's bound.
void ExpectWithinTolerance(const Ranges& r) {
  const Arm& arm = ShippedArm();
  SimTK::State s = arm.DefaultState();
  std::map<std::string, double> worst;  // per entry: max |msk − ref| [m]
  int checked = 0;
  for (int i0 = 0; i0 < 3; ++i0)
    for (int i1 = 0; i1 < 3; ++i1)
      for (int i2 = 0; i2 < 3; ++i2)
        for (int i3 = 0; i3 < 3; ++i3)
          for (int i4 = 0; i4 < 3; ++i4) {
            const int idx[5] = {i0, i1, i2, i3, i4};
            Vector5d q;
            for (int k = 0; k < 5; ++k) q[k] = (r.lo[k] + idx[k] * (r.hi[k] - r.lo[k]) / 2) * kRadPerDeg;
            arm.SetQ(s, q);
            const Eigen::MatrixXd R = arm.MomentArms(s);
            for (const auto& e : LoadReference().entries) {
              const double ref = Evaluate(e, q), ours = R(MuscleIndex(e.muscle), CoordinateIndex(e.coordinate));
              const double diff = std::abs(ours - ref);
              const Exception* x = FindException(r, e);
              const double tol = x ? x->bound : std::max(0.2 * std::abs(ref), 0.002);
              EXPECT_LE(diff, tol) << r.name << ": " << e.muscle << " about " << e.coordinate
                                   << " at q = " << (q / kRadPerDeg).transpose() << " deg: msk " << ours * 1000
                                   << " mm, reference " << ref * 1000 << " mm"
                                   << (x ? std::string(" (exception: ") + x->reason + ")" : "");
              double& w = worst[e.muscle + " " + e.coordinate];
              w = std::max(w, diff);
              ++checked;
            }
          }
  EXPECT_EQ(checked, 243 * 31);
  std::printf("%s ranges, worst |msk - reference| [mm]:", r.name);
  for (const auto& [k, v] : worst) std::printf(" %s %.1f;", k.c_str(), v * 1000);
  std::printf("\n");
}

TEST(MomentArmReference, TableCoversTheForearmAndWristMuscles) {
  const Reference& ref = LoadReference();
  EXPECT_EQ(ref.entries.size(), 31u);
  for (const char* m : {"ECRL", "ECRB", "ECU", "FCR", "FCU", "PL"})
    for (const char* c : {"elbow_flexion", "pro_sup", "deviation", "flexion"}) {
      bool found = false;
      for (const auto& e : ref.entries) found |= e.muscle == m && e.coordinate == c;
      EXPECT_TRUE(found) << m << " " << c;
    }
}

TEST(MomentArmReference, WithinTwentyPercentOrTwoMillimetresOverTheMovementRanges) { ExpectWithinTolerance(kMovements); }

TEST(MomentArmReference, WithinTwentyPercentOrTwoMillimetresOverTheTrialRanges) { ExpectWithinTolerance(kTrials); }

TEST(MomentArmReference, ExceptionsAreRealExceptions) {
  // Each listed exception does exceed max(20 %, 2 mm) somewhere in its
  // ranges (3⁵ grid); otherwise it should be taken off the list.
  const Arm& arm = ShippedArm();
  SimTK::State s = arm.DefaultState();
  for (const auto& x : kExceptions) {
    double worst = -1;
    for (const auto& e : LoadReference().entries) {
      if (e.muscle != x.muscle || e.coordinate != x.coordinate) continue;
      for (int n = 0; n < 243; ++n) {
        Vector5d q;
        for (int k = 0, m = n; k < 5; ++k, m /= 3)
          q[k] = (x.ranges->lo[k] + (m % 3) * (x.ranges->hi[k] - x.ranges->lo[k]) / 2) * kRadPerDeg;
        arm.SetQ(s, q);
        const double ref = Evaluate(e, q), ours = arm.MomentArms(s)(MuscleIndex(e.muscle), CoordinateIndex(e.coordinate));
        worst = std::max(worst, std::abs(ours - ref) - std::max(0.2 * std::abs(ref), 0.002));
      }
    }
    EXPECT_GT(worst, 0) << x.ranges->name << ": " << x.muscle << " " << x.coordinate
                        << " is within tolerance now: drop the exception";
  }
}

// The muscles the regression does not cover: their peak moment arm along a
// sweep against published cadaver peaks (moment_arm_peaks_cadaver.json), within
// max(20 %, 2 mm). A peak is a weak check (the specimens' postures are not
// ours: e.g. the shoulder is abducted 30° in our model, swept in the study).
TEST(MomentArmReference, CadaverPeaksOfTheShoulderAndBiarticularMuscles) {
  std::ifstream in(std::string(MSK_SOURCE_DIR) + "/datasets/reference/moment_arm_peaks_cadaver.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const Arm& arm = ShippedArm();
  SimTK::State s = arm.DefaultState();
  int n = 0;
  for (const auto& e : j["entries"]) {
    const int i = MuscleIndex(e["muscle"]), c = CoordinateIndex(e["coordinate"]);
    const int k = CoordinateIndex(e["sweep"]["coordinate"]);
    Vector5d q;
    for (int m = 0; m < 5; ++m) q[m] = e["base_deg"][m].get<double>() * kRadPerDeg;
    double peak = 0;
    for (double a = e["sweep"]["from_deg"].get<double>(); a <= e["sweep"]["to_deg"].get<double>() + 1e-9; a += 1) {
      q[k] = a * kRadPerDeg;
      arm.SetQ(s, q);
      const double r = arm.MomentArms(s)(i, c);
      if (std::abs(r) > std::abs(peak)) peak = r;
    }
    const double ref = e["peak_m"].get<double>();
    EXPECT_LE(std::abs(peak - ref), std::max(0.2 * std::abs(ref), 0.002))
        << e["muscle"] << " about " << e["coordinate"] << ": msk peak " << peak * 1000 << " mm, published "
        << ref * 1000 << " mm";
    std::printf("%s about %s: msk peak %.1f mm, published %.1f mm\n", e["muscle"].get<std::string>().c_str(),
                e["coordinate"].get<std::string>().c_str(), peak * 1000, ref * 1000);
    ++n;
  }
  EXPECT_EQ(n, 4);
}

TEST(MomentArmReference, HalfAngleReadingOfTheWristTerms) {
  // At the task posture (shoulder_rot −43°, elbow 35°, pro_sup 28°, deviation
  // −3°, flexion 50°) reading the regression's flexion variable as the full
  // angle gives FCR +9.7 mm and PL −16.5 mm of deviation arm (the figures of
  // issue 11); the half-angle (radiocarpal) reading gives −3.3 and −3.3, next
  // to msk's. At neutral flexion both readings are the same polynomial.
  Vector5d q;
  q << -43 * kRadPerDeg, 35 * kRadPerDeg, 28 * kRadPerDeg, -3 * kRadPerDeg, 50 * kRadPerDeg;
  const Arm& arm = ShippedArm();
  SimTK::State s = arm.DefaultState();
  arm.SetQ(s, q);
  const Eigen::MatrixXd R = arm.MomentArms(s);
  for (const auto& e : LoadReference().entries) {
    if (e.coordinate != "deviation" || (e.muscle != "FCR" && e.muscle != "PL")) continue;
    const double half = Evaluate(e, q), full = Evaluate(e, q, 1.0);
    const double ours = R(MuscleIndex(e.muscle), 3);
    EXPECT_NEAR(ours, half, 0.002) << e.muscle;
    EXPECT_GT(std::abs(ours - full), 0.010) << e.muscle;
    Vector5d q0 = q;
    q0[4] = 0;
    EXPECT_DOUBLE_EQ(Evaluate(e, q0), Evaluate(e, q0, 1.0));
  }
}

// ---------------------------------------------------------------------------
// The ECU exception against the source's own path. The source (MoBL-ARMS)
// wraps ECU's last segment (ECU-P5 on the radius → ECU-P6 on the hand) over
// the WrapTorus "ECU"; this is an independent implementation of the
// construction OpenSim 4 uses for a WrapTorus (docs/model.md §9):
//   1. c = the point of the centre-line circle (radius R, z = 0 of the torus
//      frame) closest to the infinite line P–S;
//   2. a cylinder of the tube radius r whose axis is the circle's tangent at c,
//      in the frame x = −c/|c| (towards the torus axis), y = −z_torus, z = x × y;
//   3. no wrap if P or S lies within r of that axis, or if an end lies on the
//      hole side (x > 0) and the segment misses the cylinder without crossing
//      from one side to the other;
//   4. otherwise the geodesic round the side of the cylinder that faces the
//      torus axis (its +x quadrant, the tendon through the hole):
//        l = √((t₁ + rφ + t₂)² + Δz²),  t_i = √(ρ_i² − r²).
// msk's ring (the hole's rim, no tube) differs from it by the tube's rounding
// only; the point of the test is that this construction, on the source's own
// points, leaves the regression where msk does: the ECU gap is the source's.
struct TorusConstruction {
  double R = 0, r = 0;
};

// Step 1: minimise d(u)² = ρ(u)² + z(u)² + R² − 2Rρ(u) along X(u) = P + u·n
// (scan, then bisection on the derivative to the last bit: the length depends
// on c to first order).
SimTK::Vec3 ClosestCirclePoint(const SimTK::Vec3& P, const SimTK::Vec3& S, double R) {
  const SimTK::Vec3 n = (S - P) / (S - P).norm();
  const double L = (S - P).norm();
  auto at = [&](double u) { return P + u * n; };
  auto d2 = [&](double u) {
    const SimTK::Vec3 x = at(u);
    const double rho = std::hypot(x[0], x[1]);
    return rho * rho + x[2] * x[2] + R * R - 2 * R * rho;
  };
  auto dd2 = [&](double u) {
    const SimTK::Vec3 x = at(u);
    const double rho = std::hypot(x[0], x[1]);
    return 2 * SimTK::dot(x, n) - 2 * R * (x[0] * n[0] + x[1] * n[1]) / rho;
  };
  const int kScan = 600;
  double best_u = -L, best = d2(-L);
  for (int i = 1; i <= kScan; ++i) {
    const double u = -L + 3 * L * i / kScan;
    if (d2(u) < best) best = d2(u), best_u = u;
  }
  double lo = best_u - 3 * L / kScan, hi = best_u + 3 * L / kScan;
  for (int it = 0; it < 200 && hi - lo > 0; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (dd2(mid) > 0 ? hi : lo) = mid;
  }
  const SimTK::Vec3 x = at(0.5 * (lo + hi));
  const double rho = std::hypot(x[0], x[1]);
  return SimTK::Vec3(x[0] * R / rho, x[1] * R / rho, 0);
}

// Steps 2–4: the length P → S [m], points in the torus frame.
double SourceTorusLength(const SimTK::Vec3& P, const SimTK::Vec3& S, const TorusConstruction& t) {
  const SimTK::Vec3 c = ClosestCirclePoint(P, S, t.R);
  const SimTK::Vec3 ex = -c / c.norm(), ey(0, 0, -1), ez = SimTK::cross(ex, ey);
  auto local = [&](const SimTK::Vec3& x) {
    const SimTK::Vec3 d = x - c;
    return SimTK::Vec3(SimTK::dot(d, ex), SimTK::dot(d, ey), SimTK::dot(d, ez));
  };
  const SimTK::Vec3 p = local(P), s = local(S);
  const double straight = (S - P).norm();
  const double rho1 = std::hypot(p[0], p[1]), rho2 = std::hypot(s[0], s[1]);
  if (rho1 < t.r || rho2 < t.r) return straight;
  if (p[0] > 0 || s[0] > 0) {
    const SimTK::Vec3 d = s - p;
    const double u = -(p[0] * d[0] + p[1] * d[1]) / (d[0] * d[0] + d[1] * d[1]);
    const SimTK::Vec3 near = p + u * d;
    const bool cuts = std::hypot(near[0], near[1]) < t.r && u > 0 && u < 1;
    const bool crosses = (p[0] > 0) != (s[0] > 0) && near[0] <= 0;
    if (!cuts && !crosses) return straight;
  }
  const double th1 = std::atan2(p[1], p[0]), th2 = std::atan2(s[1], s[0]);
  const double a1 = std::acos(t.r / rho1), a2 = std::acos(t.r / rho2);
  const double t1 = std::sqrt(rho1 * rho1 - t.r * t.r), t2 = std::sqrt(rho2 * rho2 - t.r * t.r);
  auto wrap = [](double a) { return a - 2 * SimTK::Pi * std::floor(a / (2 * SimTK::Pi)); };
  double best = -1;
  bool best_covers = false;
  for (const double sense : {1.0, -1.0}) {
    const double start = th1 + sense * a1, end = th2 - sense * a2;
    const double phi = wrap((end - start) * sense);
    const bool covers = wrap(-start * sense) <= phi;  // the arc passes x > 0 (angle 0)
    const double lp = t1 + t.r * phi + t2;
    const double l = std::sqrt(lp * lp + (s[2] - p[2]) * (s[2] - p[2]));
    if (best < 0 || (covers && !best_covers) || (covers == best_covers && l < best)) best = l, best_covers = covers;
  }
  return best;
}

struct SourceEcu {
  int muscle = 0;
  SimTK::Vec3 p5_in_radius, p6_in_hand;
  SimTK::Transform torus_in_radius;
  TorusConstruction torus;
};

SourceEcu LoadSourceEcu() {
  const ModelSpec spec = LoadModelSpec(DefaultModelPath());
  SourceEcu e;
  e.muscle = MuscleIndex("ECU");
  const MuscleSpec& m = spec.muscles[e.muscle];
  EXPECT_EQ(m.path.size(), 6u);
  EXPECT_EQ(m.path[4].name, "ECU-P5");
  EXPECT_EQ(m.path[5].name, "ECU-P6");
  EXPECT_EQ(m.path[4].frame, ModelFrame::kRadius);
  EXPECT_EQ(m.path[5].frame, ModelFrame::kHand);
  e.p5_in_radius = ToVec3(m.path[4].location);
  e.p6_in_hand = ToVec3(m.path[5].location);
  EXPECT_EQ(m.wraps.size(), 1u);
  EXPECT_EQ(m.wraps[0].segment, 4);
  const WrapSurfaceSpec& w = spec.wrap_surfaces[m.wraps[0].surface];
  EXPECT_EQ(w.type, WrapType::kTorus);
  EXPECT_EQ(w.frame, ModelFrame::kRadius);
  e.torus_in_radius = ToTransform(w.pose);
  e.torus = {w.radius, w.tube_radius};
  return e;
}

// The source's ECU wrist moment arms (deviation, flexion) [m] at q: −∂l/∂q of
// the last segment (the only one the wrist moves), central differences.
std::array<double, 2> SourceEcuWristArms(const Arm& arm, SimTK::State& s, const SourceEcu& e, const Vector5d& q) {
  auto length = [&](const Vector5d& qq) {
    arm.SetQ(s, qq);
    arm.system().realize(s, SimTK::Stage::Position);
    const FramePoses X = arm.Poses(s);
    const SimTK::Transform X_GT = X[static_cast<int>(ModelFrame::kRadius)] * e.torus_in_radius;
    const SimTK::Vec3 P = ~X_GT * (X[static_cast<int>(ModelFrame::kRadius)] * e.p5_in_radius);
    const SimTK::Vec3 S = ~X_GT * (X[static_cast<int>(ModelFrame::kHand)] * e.p6_in_hand);
    return SourceTorusLength(P, S, e.torus);
  };
  std::array<double, 2> r{};
  const double h = 1e-5;
  for (int k = 0; k < 2; ++k) {
    Vector5d qp = q, qm = q;
    qp[3 + k] += h;
    qm[3 + k] -= h;
    r[k] = -(length(qp) - length(qm)) / (2 * h);
  }
  arm.SetQ(s, q);
  return r;
}

const Entry& FindEntry(const std::string& muscle, const std::string& coordinate) {
  for (const auto& e : LoadReference().entries)
    if (e.muscle == muscle && e.coordinate == coordinate) return e;
  ADD_FAILURE() << "no reference entry " << muscle << " " << coordinate;
  return LoadReference().entries.front();
}

// A 7 × 9 grid of the trials' wrist ranges (the other coordinates at the task
// posture: the last segment does not see them).
std::vector<Vector5d> TrialWristGrid() {
  std::vector<Vector5d> out;
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 9; ++j) {
      Vector5d q;
      q << -43 * kRadPerDeg, 35 * kRadPerDeg, 28 * kRadPerDeg, 0, 0;
      q[3] = (kTrials.lo[3] + i * (kTrials.hi[3] - kTrials.lo[3]) / 6) * kRadPerDeg;
      q[4] = (kTrials.lo[4] + j * (kTrials.hi[4] - kTrials.lo[4]) / 8) * kRadPerDeg;
      out.push_back(q);
    }
  return out;
}

TEST(MomentArmReference, EcuFollowsTheSourcesOwnTorusConstruction) {
  // msk's ECU wrist arms against the source's construction (above) over the
  // trials' wrist ranges: within max(20 %, 2 mm), the reference test's
  // tolerance. (The ring leaves out the tube's rounding: 1.1–1.4 mm at worst,
  // in extension.)
  const Arm& arm = ShippedArm();
  SimTK::State s = arm.DefaultState();
  const SourceEcu e = LoadSourceEcu();
  double worst[2] = {0, 0};
  for (const Vector5d& q : TrialWristGrid()) {
    const std::array<double, 2> src = SourceEcuWristArms(arm, s, e, q);
    arm.SetQ(s, q);
    const Eigen::MatrixXd R = arm.MomentArms(s);
    for (int k = 0; k < 2; ++k) {
      const double ours = R(e.muscle, 3 + k), diff = std::abs(ours - src[k]);
      EXPECT_LE(diff, std::max(0.2 * std::abs(src[k]), 0.002))
          << "ECU about " << kArmCoordinateNames[3 + k] << " at q = " << (q / kRadPerDeg).transpose() << " deg: msk "
          << ours * 1000 << " mm, source construction " << src[k] * 1000 << " mm";
      worst[k] = std::max(worst[k], diff);
    }
  }
  std::printf("ECU, worst |msk - source's torus construction| [mm]: deviation %.2f, flexion %.2f\n",
              worst[0] * 1000, worst[1] * 1000);
}

TEST(MomentArmReference, TheEcuExceptionIsTheSourcesOwnGap) {
  // Where msk's ECU is furthest from the regression (the exception's worst
  // point on the grid), the source's construction on the source's points is
  // outside the regression's tolerance as well, by most of msk's gap: the
  // regression (of the Holzbaur 2005 model) does not describe the path of
  // the source file there. Its two ECU wrist curves are consistent with one
  // length function (docs/model.md §9), so this is not a fitting artefact.
  const Arm& arm = ShippedArm();
  SimTK::State s = arm.DefaultState();
  const SourceEcu e = LoadSourceEcu();
  for (int k = 0; k < 2; ++k) {
    const Entry& ref = FindEntry("ECU", kArmCoordinateNames[3 + k]);
    double worst = -1;
    Vector5d at;
    for (const Vector5d& q : TrialWristGrid()) {
      arm.SetQ(s, q);
      const double gap = std::abs(arm.MomentArms(s)(e.muscle, 3 + k) - Evaluate(ref, q));
      if (gap > worst) worst = gap, at = q;
    }
    const double src = SourceEcuWristArms(arm, s, e, at)[k], r = Evaluate(ref, at);
    arm.SetQ(s, at);
    const double ours = arm.MomentArms(s)(e.muscle, 3 + k);
    const double tol = std::max(0.2 * std::abs(r), 0.002);
    EXPECT_GT(worst, tol) << "ECU about " << kArmCoordinateNames[3 + k] << " is within tolerance: drop the exception";
    EXPECT_GT(std::abs(src - r), tol) << "the source's construction meets the regression at q = "
                                      << (at / kRadPerDeg).transpose() << " deg: the gap would be msk's";
    EXPECT_GT(std::abs(src - r), 0.7 * worst);
    std::printf("ECU about %s at q = (%.1f, %.1f) deg: regression %.1f mm, msk %.1f mm, source construction %.1f mm\n",
                kArmCoordinateNames[3 + k], at[3] / kRadPerDeg, at[4] / kRadPerDeg, r * 1000, ours * 1000, src * 1000);
  }
}

}  // namespace
}  // namespace msk
