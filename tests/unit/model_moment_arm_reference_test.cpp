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

#include "pipeline/model/arm.h"

namespace msk {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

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
    "to 6.4 mm and the deviation arm 4.7 mm above the source. Not the retinaculum's model: with the tendon held "
    "at the torus centre (a via point) they were 5.3 / 4.9 mm, with the rim of the hole 6.4 / 4.7, with the "
    "tube's rounding (a cylinder on the binding cross-section) 5.6 / 4.8 mm; elsewhere ECU is within 2 mm";
const char kPtLowElbow[] =
    "PT about pro_sup at elbow 20-27 deg (the trials' lower elbow range): 2.1-2.2 mm (22 %) above the source; "
    "the PT wrap over Elbow_PT_ECRL is active there, and a geodesic is not OpenSim's planar fan path";
const Exception kExceptions[] = {
    {&kTrials, "ECU", "flexion", 0.0065, kEcuTorus},
    {&kTrials, "ECU", "deviation", 0.0050, kEcuTorus},
    {&kTrials, "PT", "pro_sup", 0.0025, kPtLowElbow},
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

const Arm& DefaultArm() {
  static const Arm arm(LoadModelSpec(DefaultModelPath()));
  return arm;
}

int MuscleIndex(const std::string& name) {
  const auto names = DefaultArm().muscle_names();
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
  const Arm& arm = DefaultArm();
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
            for (int k = 0; k < 5; ++k) q[k] = (r.lo[k] + idx[k] * (r.hi[k] - r.lo[k]) / 2) * kDeg;
            arm.SetQ(s, q);
            const Eigen::MatrixXd R = arm.MomentArms(s);
            for (const auto& e : LoadReference().entries) {
              const double ref = Evaluate(e, q), ours = R(MuscleIndex(e.muscle), CoordinateIndex(e.coordinate));
              const double diff = std::abs(ours - ref);
              const Exception* x = FindException(r, e);
              const double tol = x ? x->bound : std::max(0.2 * std::abs(ref), 0.002);
              EXPECT_LE(diff, tol) << r.name << ": " << e.muscle << " about " << e.coordinate
                                   << " at q = " << (q / kDeg).transpose() << " deg: msk " << ours * 1000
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
  const Arm& arm = DefaultArm();
  SimTK::State s = arm.DefaultState();
  for (const auto& x : kExceptions) {
    double worst = -1;
    for (const auto& e : LoadReference().entries) {
      if (e.muscle != x.muscle || e.coordinate != x.coordinate) continue;
      for (int n = 0; n < 243; ++n) {
        Vector5d q;
        for (int k = 0, m = n; k < 5; ++k, m /= 3)
          q[k] = (x.ranges->lo[k] + (m % 3) * (x.ranges->hi[k] - x.ranges->lo[k]) / 2) * kDeg;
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
  const Arm& arm = DefaultArm();
  SimTK::State s = arm.DefaultState();
  int n = 0;
  for (const auto& e : j["entries"]) {
    const int i = MuscleIndex(e["muscle"]), c = CoordinateIndex(e["coordinate"]);
    const int k = CoordinateIndex(e["sweep"]["coordinate"]);
    Vector5d q;
    for (int m = 0; m < 5; ++m) q[m] = e["base_deg"][m].get<double>() * kDeg;
    double peak = 0;
    for (double a = e["sweep"]["from_deg"].get<double>(); a <= e["sweep"]["to_deg"].get<double>() + 1e-9; a += 1) {
      q[k] = a * kDeg;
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
  q << -43 * kDeg, 35 * kDeg, 28 * kDeg, -3 * kDeg, 50 * kDeg;
  const Arm& arm = DefaultArm();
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

}  // namespace
}  // namespace msk
