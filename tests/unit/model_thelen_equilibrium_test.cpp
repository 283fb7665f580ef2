// Oracles for the equilibrium muscle (docs/method.md Eq. 3–5) on the 16 muscles of
// reference/mobl_arms_16muscle_subset.json: planted states (choose l, v, a;
// build l_mt so that Eq. 4 holds; recover v and l), Eq. 4 residual recomputed
// from the curves, stiffnesses against finite differences, the l_min guard,
// and the affine actuation model for CMC.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/core/error.h"
#include "pipeline/model/thelen_muscle.h"

namespace msk {
namespace {

// The MoBL-ARMS reference subset, shipped in datasets/reference/ (copied from
// the project's shared reference data); MSK_MUSCLE_REFERENCE_JSON overrides it.
std::string ReferencePath() {
  if (const char* env = std::getenv("MSK_MUSCLE_REFERENCE_JSON")) return env;
  return std::string(MSK_SOURCE_DIR) + "/datasets/reference/mobl_arms_16muscle_subset.json";
}

// Per-muscle values from the file; the file's Schutte1993 muscles have
// max_contraction_velocity 0 (unused by that model), so v_max keeps Thelen's 10.
std::vector<ThelenParameters> LoadMuscles() {
  std::ifstream in(ReferencePath());
  if (!in) return {};
  const nlohmann::json doc = nlohmann::json::parse(in);
  std::vector<ThelenParameters> out;
  for (const auto& m : doc.at("muscles")) {
    ThelenParameters p;
    p.name = m.at("name").get<std::string>();
    p.max_isometric_force = m.at("max_isometric_force").get<double>();
    p.optimal_fiber_length = m.at("optimal_fiber_length").get<double>();
    p.tendon_slack_length = m.at("tendon_slack_length").get<double>();
    p.pennation_angle_at_optimal = m.at("pennation_angle_at_optimal").get<double>();
    p.validate(ReferencePath(), "/muscles/" + p.name);
    out.push_back(p);
  }
  return out;
}

class ThelenEquilibrium : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { muscles_ = new std::vector<ThelenParameters>(LoadMuscles()); }
  static void TearDownTestSuite() { delete muscles_; }
  void SetUp() override {
    ASSERT_EQ(muscles_->size(), 16u) << "cannot read 16 muscles from " << ReferencePath();
  }
  static const std::vector<ThelenParameters>& muscles() { return *muscles_; }
  static std::vector<ThelenParameters>* muscles_;
};
std::vector<ThelenParameters>* ThelenEquilibrium::muscles_ = nullptr;

// Musculotendon length at which fiber length l with normalised velocity v̂ and
// activation a is in equilibrium (Eq. 4), built from the curves.
double PlantedMtLength(double a, double l, double vn, const ThelenParameters& p) {
  const double ln = l / p.optimal_fiber_length;
  const double cos_phi = std::cos(PennationAngle(l, p));
  const double f = (a * ActiveForceLength(ln, p) * ForceVelocity(a, vn, p) +
                    PassiveForceLength(ln, p)) * cos_phi;
  return l * cos_phi + p.tendon_slack_length * (1.0 + TendonStrainFromForce(f, p));
}

// Eq. 4 residual [N] recomputed from the public curves.
double Residual(double a, double l, double mt_length, double fv, const ThelenParameters& p) {
  const double ln = l / p.optimal_fiber_length;
  const double cos_phi = std::cos(PennationAngle(l, p));
  const double eps = (mt_length - l * cos_phi) / p.tendon_slack_length - 1.0;
  return p.max_isometric_force *
         ((a * ActiveForceLength(ln, p) * fv + PassiveForceLength(ln, p)) * cos_phi -
          TendonForceStrain(eps, p));
}

TEST_F(ThelenEquilibrium, EvaluateRecoversPlantedFiberVelocity) {
  int n = 0;
  for (const ThelenParameters& p : muscles()) {
    for (double a : {0.01, 0.3, 1.0}) {
      const double c = 0.25 + 0.75 * a;
      for (double lam : {0.6, 0.9, 1.0, 1.2, 1.45}) {
        const double l = lam * p.optimal_fiber_length;
        for (double vn : {-0.6 * c, -0.1 * c, 0.0, 0.01, 0.03, 0.2}) {
          const double lmt = PlantedMtLength(a, l, vn, p);
          const MuscleDynamics m = EvaluateMuscle(a, l, lmt, p);
          ASSERT_FALSE(m.fiber_state_clamped);
          EXPECT_NEAR(m.norm_fiber_velocity, vn, 1e-9) << p.name << " a=" << a << " l~=" << lam;
          EXPECT_NEAR(m.fiber_velocity, vn * 10.0 * p.optimal_fiber_length, 1e-9);
          EXPECT_NEAR(m.force_velocity, ForceVelocity(a, vn, p), 1e-9);
          // Eq. 4 holds by construction and Eq. 3's parts add up.
          EXPECT_NEAR(m.fiber_force_along_tendon, m.tendon_force, 1e-9 * p.max_isometric_force);
          EXPECT_NEAR(m.fiber_force, m.active_fiber_force + m.passive_fiber_force,
                      1e-12 * p.max_isometric_force);
          EXPECT_NEAR(m.tendon_length, lmt - l * m.cos_pennation, 1e-15);
          EXPECT_NEAR(m.tendon_strain, m.tendon_length / p.tendon_slack_length - 1, 1e-15);
          EXPECT_NEAR(l * std::sin(m.pennation_angle), p.parallelogram_height(), 1e-15);
          // Kinematics of the constant-thickness parallelogram.
          EXPECT_NEAR(m.fiber_velocity_along_tendon * m.cos_pennation, m.fiber_velocity, 1e-12);
          EXPECT_NEAR(m.pennation_angular_velocity,
                      -m.fiber_velocity / l * std::tan(m.pennation_angle), 1e-12);
          ++n;
        }
      }
    }
  }
  EXPECT_EQ(n, 16 * 3 * 5 * 6);
}

TEST_F(ThelenEquilibrium, StiffnessesMatchFiniteDifferences) {
  for (const ThelenParameters& p : muscles()) {
    const double a = 0.4, l = 1.1 * p.optimal_fiber_length;
    for (double vn : {-0.05, 0.0, 0.05}) {
      const double lmt = PlantedMtLength(a, l, vn, p);
      const MuscleDynamics m = EvaluateMuscle(a, l, lmt, p);
      // Tendon: vary l_mt at fixed l, so l_t moves by the same amount.
      const double d = 1e-7;
      const double kt = (EvaluateMuscle(a, l, lmt + d, p).tendon_force -
                         EvaluateMuscle(a, l, lmt - d, p).tendon_force) / (2 * d);
      EXPECT_NEAR(m.tendon_stiffness, kt, 1e-5 * kt) << p.name;
      // Fiber along the tendon at frozen f_V: F0 (a f_L f_V + f_PE) cos φ vs l cos φ.
      auto fiber_at = [&](double x, double* lat) {
        const double cphi = std::cos(PennationAngle(x, p));
        *lat = x * cphi;
        const double xn = x / p.optimal_fiber_length;
        return p.max_isometric_force *
               (a * ActiveForceLength(xn, p) * m.force_velocity + PassiveForceLength(xn, p)) * cphi;
      };
      const double dl = 1e-8;
      double lat_p, lat_m;
      const double fp = fiber_at(l + dl, &lat_p), fm = fiber_at(l - dl, &lat_m);
      const double kf = (fp - fm) / (lat_p - lat_m);
      EXPECT_NEAR(m.fiber_stiffness_along_tendon, kf, 1e-5 * std::abs(kf) + 1e-3) << p.name;
      EXPECT_NEAR(m.musculotendon_stiffness,
                  m.fiber_stiffness_along_tendon * m.tendon_stiffness /
                      (m.fiber_stiffness_along_tendon + m.tendon_stiffness),
                  1e-9 * m.tendon_stiffness);
    }
  }
}

TEST_F(ThelenEquilibrium, FiberLengthGuardAtMinimum) {
  for (const ThelenParameters& p : muscles()) {
    const double lmin = p.minimum_fiber_length();
    EXPECT_GE(lmin, 0.01 * p.optimal_fiber_length - 1e-18) << p.name;
    // Tendon slack: the fiber is asked to shorten at −c·v_max; it may not.
    const MuscleDynamics slack = EvaluateMuscle(0.5, 0.5 * lmin, p.tendon_slack_length, p);
    EXPECT_TRUE(slack.fiber_state_clamped) << p.name;
    EXPECT_EQ(slack.fiber_length, lmin);
    EXPECT_EQ(slack.fiber_velocity, 0.0);
    EXPECT_EQ(slack.force_velocity, 1.0);
    EXPECT_EQ(slack.tendon_force, 0.0);
    // Tendon stretched: the fiber at l_min lengthens, so the state is not clamped.
    const double lmt = lmin * std::cos(PennationAngle(lmin, p)) + 1.03 * p.tendon_slack_length;
    const MuscleDynamics taut = EvaluateMuscle(0.5, lmin, lmt, p);
    EXPECT_FALSE(taut.fiber_state_clamped) << p.name;
    EXPECT_GT(taut.fiber_velocity, 0.0);
    EXPECT_GT(taut.tendon_force, 0.0);
  }
}

TEST_F(ThelenEquilibrium, InitialEquilibriumRecoversPlantedFiberLength) {
  int solved = 0, max_iterations = 0;
  for (const ThelenParameters& p : muscles()) {
    for (double a : {0.01, 0.1, 0.5, 1.0}) {
      for (double lam : {0.5, 0.75, 1.0, 1.25, 1.5, 1.8}) {
        const double l_true = lam * p.optimal_fiber_length;
        if (l_true < 1.05 * p.minimum_fiber_length()) continue;
        const double lmt = PlantedMtLength(a, l_true, 0.0, p);
        const EquilibriumSolution s = SolveEquilibriumFiberLength(a, lmt, 0.0, p);
        ASSERT_TRUE(s.converged()) << p.name << " a=" << a << " l~=" << lam << ": " << s.message;
        EXPECT_LE(std::abs(Residual(a, s.fiber_length, lmt, 1.0, p)),
                  1e-8 * p.max_isometric_force) << p.name;
        EXPECT_NEAR(s.fiber_length, l_true, 1e-6 * p.optimal_fiber_length)
            << p.name << " a=" << a << " l~=" << lam;
        EXPECT_EQ(s.fiber_velocity, 0.0);
        EXPECT_EQ(s.force_velocity, 1.0);
        // The state then has (almost) zero fiber velocity in EvaluateMuscle: a
        // force residual δ (<= 1e-8 F0) maps to v̂ = δ/(F0 cos φ)·dv̂/dF, which
        // is largest at low activation (dv̂/dF ∝ 1/(a f_L)).
        const MuscleDynamics m = EvaluateMuscle(a, s.fiber_length, lmt, p);
        const double afl = a * m.active_force_length;
        const double v_bound = 1e-8 / m.cos_pennation *
                               ForceVelocityInverseDerivative(a, m.active_force_length, afl, p) *
                               p.max_contraction_velocity * p.optimal_fiber_length;
        EXPECT_LE(std::abs(m.fiber_velocity), 1.01 * v_bound) << p.name << " a=" << a;
        EXPECT_NEAR(m.tendon_force, s.tendon_force, 1e-12 * p.max_isometric_force);
        max_iterations = std::max(max_iterations, s.iterations);
        ++solved;
      }
    }
  }
  EXPECT_GT(solved, 16 * 4 * 5);
  EXPECT_LE(max_iterations, 20);  // safeguarded Newton with an exact slope
  RecordProperty("max_iterations", max_iterations);
}

TEST_F(ThelenEquilibrium, TighterToleranceGivesQuieterInitialState) {
  EquilibriumOptions o;
  o.tolerance = 1e-13;
  for (const ThelenParameters& p : muscles()) {
    const double lmt = PlantedMtLength(0.01, 0.9 * p.optimal_fiber_length, 0.0, p);
    const EquilibriumSolution s = SolveEquilibriumFiberLength(0.01, lmt, 0.0, p, o);
    ASSERT_TRUE(s.converged()) << p.name << ": " << s.message;
    EXPECT_LE(std::abs(s.residual), 1e-13 * p.max_isometric_force);
    EXPECT_NEAR(EvaluateMuscle(0.01, s.fiber_length, lmt, p).fiber_velocity, 0.0,
                1e-10 * p.optimal_fiber_length) << p.name;
  }
}

TEST_F(ThelenEquilibrium, InitialEquilibriumAtSeveralMusculotendonLengths) {
  for (const ThelenParameters& p : muscles()) {
    const double span = p.optimal_fiber_length * std::cos(p.pennation_angle_at_optimal);
    for (double kappa : {0.4, 0.7, 1.0, 1.3, 1.6}) {
      const double lmt = p.tendon_slack_length + kappa * span;
      for (double a : {0.01, 0.2, 0.6, 1.0}) {
        const EquilibriumSolution s = SolveEquilibriumFiberLength(a, lmt, 0.0, p);
        ASSERT_TRUE(s.converged()) << p.name << " kappa=" << kappa << " a=" << a << ": "
                                   << s.message;
        EXPECT_LE(std::abs(Residual(a, s.fiber_length, lmt, 1.0, p)),
                  1e-8 * p.max_isometric_force) << p.name << " kappa=" << kappa << " a=" << a;
        EXPECT_LE(std::abs(s.residual), 1e-8 * p.max_isometric_force);
        EXPECT_GT(s.tendon_force, 0.0);
        EXPECT_GE(s.fiber_length, p.minimum_fiber_length());
      }
    }
  }
}

TEST_F(ThelenEquilibrium, SweepNeverFailsToConverge) {
  // Every (l_mt, a, l̇_mt) either converges to Eq. 4 within 1e-8·F0 or, when no
  // root exists above l_min, says so; never kNotConverged.
  int converged = 0, lower = 0;
  for (const ThelenParameters& p : muscles()) {
    for (double k = -0.2; k <= 2.5; k += 0.05) {
      const double lmt = p.tendon_slack_length + k * p.optimal_fiber_length;
      for (double a : {0.01, 0.3, 0.7, 1.0}) {
        for (double speed : {0.0, -0.3, -0.1, -0.01, 0.01, 0.1, 0.3}) {
          const EquilibriumSolution s = SolveEquilibriumFiberLength(a, lmt, speed, p);
          ASSERT_NE(s.status, EquilibriumStatus::kNotConverged)
              << p.name << " k=" << k << " a=" << a << " speed=" << speed << ": " << s.message;
          // Shorter than the slack tendon: no equilibrium; well above: always one.
          if (k <= 0.0) {
            EXPECT_EQ(s.status, EquilibriumStatus::kFiberAtLowerBound) << p.name;
          }
          if (k >= 0.3) {
            EXPECT_TRUE(s.converged()) << p.name << " k=" << k;
          }
          if (s.converged()) {
            ++converged;
            EXPECT_LE(std::abs(Residual(a, s.fiber_length, lmt, s.force_velocity, p)),
                      1e-8 * p.max_isometric_force);
          } else {
            ++lower;
            EXPECT_EQ(s.fiber_length, p.minimum_fiber_length());
            EXPECT_GT(Residual(a, s.fiber_length, lmt, s.force_velocity, p), 0.0);
          }
        }
      }
    }
  }
  EXPECT_EQ(converged + lower, 16 * 55 * 4 * 7);
}

TEST_F(ThelenEquilibrium, SlackMusculotendonReportsLowerBound) {
  for (const ThelenParameters& p : muscles()) {
    const double lmin = p.minimum_fiber_length();
    const double lmt = p.tendon_slack_length + 0.5 * lmin * std::cos(PennationAngle(lmin, p));
    const EquilibriumSolution s = SolveEquilibriumFiberLength(0.3, lmt, 0.0, p);
    EXPECT_EQ(s.status, EquilibriumStatus::kFiberAtLowerBound) << p.name;
    EXPECT_FALSE(s.converged());
    EXPECT_EQ(s.fiber_length, lmin);
    EXPECT_EQ(s.tendon_force, 0.0);
    EXPECT_GT(s.residual, 0.0);
    EXPECT_FALSE(s.message.empty());
  }
}

TEST_F(ThelenEquilibrium, InitialEquilibriumWithMusculotendonSpeed) {
  for (const ThelenParameters& p : muscles()) {
    const double lmt = p.tendon_slack_length +
                       1.05 * p.optimal_fiber_length * std::cos(p.pennation_angle_at_optimal);
    const double a = 0.5;
    const EquilibriumSolution rest = SolveEquilibriumFiberLength(a, lmt, 0.0, p);
    ASSERT_TRUE(rest.converged());
    for (double speed : {-0.05, -0.01, 0.01, 0.05}) {
      const EquilibriumSolution s = SolveEquilibriumFiberLength(a, lmt, speed, p);
      ASSERT_TRUE(s.converged()) << p.name << " speed=" << speed << ": " << s.message;
      EXPECT_LE(std::abs(Residual(a, s.fiber_length, lmt, s.force_velocity, p)),
                1e-8 * p.max_isometric_force) << p.name << " speed=" << speed;
      // The fiber takes part of the stretch, in the same direction, never more
      // (all of it where its isometric stiffness is <= 0, e.g. BRA and PQ here).
      const double cos_phi = std::cos(PennationAngle(s.fiber_length, p));
      EXPECT_GT(s.fiber_velocity * speed, 0.0) << p.name;
      EXPECT_LE(std::abs(s.fiber_velocity / cos_phi), std::abs(speed) * (1 + 1e-12)) << p.name;
      // Force rises when lengthening, drops when shortening.
      EXPECT_EQ(s.tendon_force > rest.tendon_force, speed > 0) << p.name;
      // EvaluateMuscle at the solution returns the velocity the solve assumed.
      ASSERT_GT(s.force_velocity, 0.0);
      const MuscleDynamics m = EvaluateMuscle(a, s.fiber_length, lmt, p);
      EXPECT_NEAR(m.fiber_velocity, s.fiber_velocity, 1e-6 * std::abs(s.fiber_velocity) + 1e-9)
          << p.name << " speed=" << speed;
      // The isometric assumption ignores the speed.
      EquilibriumOptions iso;
      iso.velocity_assumption = FiberVelocityAssumption::kIsometric;
      const EquilibriumSolution si = SolveEquilibriumFiberLength(a, lmt, speed, p, iso);
      EXPECT_EQ(si.fiber_length, rest.fiber_length);
      EXPECT_EQ(si.fiber_velocity, 0.0);
    }
  }
}

TEST_F(ThelenEquilibrium, ActuationIsAffineInActivationAtFrozenState) {
  for (const ThelenParameters& p : muscles()) {
    const double l = 1.1 * p.optimal_fiber_length;
    const double cos_phi = std::cos(PennationAngle(l, p));
    const double ln = l / p.optimal_fiber_length;
    const double f0 = p.max_isometric_force;
    // Isometric frozen state: f_V = 1 whatever a, so the affine model is exact:
    // F(a') equals the equilibrium tendon force of the state planted at a'.
    const MuscleActuation iso = ActuationAtState(0.3, l, 0.0, PlantedMtLength(0.3, l, 0.0, p), p);
    EXPECT_NEAR(iso.slope, f0 * ActiveForceLength(ln, p) * cos_phi, 1e-12 * f0);
    EXPECT_NEAR(iso.offset, f0 * PassiveForceLength(ln, p) * cos_phi, 1e-12 * f0);
    EXPECT_EQ(iso.force_velocity, 1.0);
    for (double a : {0.02, 0.3, 0.77, 1.0}) {
      const double lmt = PlantedMtLength(a, l, 0.0, p);
      EXPECT_NEAR(iso.force(a), EvaluateMuscle(a, l, lmt, p).tendon_force, 1e-9 * f0) << p.name;
    }
    // Moving state: exact at a = a_ref (f_V frozen there).
    for (double vn : {-0.2, 0.04}) {
      const double v = vn * p.max_contraction_velocity * p.optimal_fiber_length;
      const double lmt = PlantedMtLength(0.6, l, vn, p);
      const MuscleActuation act = ActuationAtState(0.6, l, v, lmt, p);
      EXPECT_NEAR(act.force_velocity, ForceVelocity(0.6, vn, p), 1e-14);
      EXPECT_NEAR(act.force(0.6), act.tendon_force, 1e-9 * f0) << p.name;
      EXPECT_NEAR(act.tendon_force, EvaluateMuscle(0.6, l, lmt, p).tendon_force, 1e-12 * f0);
    }
    // Shortening faster than c·v_max: f_V clamps at 0, activation has no effect.
    const double fast = -0.9 * p.max_contraction_velocity * p.optimal_fiber_length;
    const MuscleActuation f = ActuationAtState(0.2, l, fast, p.tendon_slack_length, p);
    EXPECT_EQ(f.force_velocity, 0.0);
    EXPECT_EQ(f.slope, 0.0);
  }
}

TEST(ThelenEquilibriumErrors, NonFiniteInputsAndBadOptions) {
  ThelenParameters p;
  p.name = "X";
  p.max_isometric_force = 100;
  p.optimal_fiber_length = 0.1;
  p.tendon_slack_length = 0.2;
  p.pennation_angle_at_optimal = 0.1;
  const double nan = std::nan("");
  EXPECT_THROW(EvaluateMuscle(0.5, nan, 0.3, p), NumericalError);
  EXPECT_THROW(EvaluateMuscle(0.5, 0.1, std::numeric_limits<double>::infinity(), p),
               NumericalError);
  EXPECT_THROW(SolveEquilibriumFiberLength(nan, 0.3, 0.0, p), NumericalError);
  EXPECT_THROW(ActuationAtState(0.5, 0.1, nan, 0.3, p), NumericalError);
  EquilibriumOptions o;
  o.tolerance = 0;
  try {
    SolveEquilibriumFiberLength(0.5, 0.3, 0.0, p, o);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "/tolerance");
  }
  o = EquilibriumOptions{};
  o.max_iterations = 0;
  EXPECT_THROW(o.validate(), InputError);
}

}  // namespace
}  // namespace msk
