// Oracles for the Thelen 2003 force–length, tendon and pennation curves
// (docs/method.md §1): closed forms, known points, continuity, analytic derivatives
// against central finite differences, parameter validation.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "pipeline/core/error.h"
#include "pipeline/model/thelen_muscle.h"
#include "tests/common/thelen_sample.h"

namespace msk {
namespace {

ThelenParameters PennatedSample() {
  ThelenParameters p = testing::SampleMuscle(0.2);
  p.name = "TEST";
  return p;
}

double CentralDifference(const std::function<double(double)>& f, double x, double h) {
  return (f(x + h) - f(x - h)) / (2.0 * h);
}

TEST(ThelenParameters, DefaultsAreOpenSim4Thelen2003Muscle) {
  ThelenParameters p;
  EXPECT_EQ(p.activation_time_constant, 0.015);
  EXPECT_EQ(p.deactivation_time_constant, 0.050);
  EXPECT_EQ(p.minimum_activation, 0.01);
  EXPECT_EQ(p.fmax_tendon_strain, 0.04);
  EXPECT_EQ(p.fmax_muscle_strain, 0.6);
  EXPECT_EQ(p.kshape_active, 0.45);
  EXPECT_EQ(p.kshape_passive, 5.0);
  EXPECT_EQ(p.af, 0.25);
  EXPECT_EQ(p.flen, 1.4);
  EXPECT_EQ(p.fv_linear_extrap_threshold, 0.95);
  EXPECT_EQ(p.maximum_pennation_angle, std::acos(0.1));
  EXPECT_EQ(p.max_contraction_velocity, 10.0);
  EXPECT_TRUE(std::isnan(p.max_isometric_force));  // per-muscle values must be set
}

TEST(ThelenParameters, ValidAcceptsSample) { EXPECT_NO_THROW(PennatedSample().validate()); }

TEST(ThelenParameters, ValidateNamesTheBadField) {
  struct Case {
    std::string field;
    std::function<void(ThelenParameters&)> spoil;
  };
  const double nan = std::nan("");
  const std::vector<Case> cases = {
      {"max_isometric_force", [&](ThelenParameters& p) { p.max_isometric_force = nan; }},
      {"max_isometric_force", [](ThelenParameters& p) { p.max_isometric_force = -1; }},
      {"optimal_fiber_length", [](ThelenParameters& p) { p.optimal_fiber_length = 0; }},
      {"tendon_slack_length", [](ThelenParameters& p) { p.tendon_slack_length = -0.1; }},
      {"pennation_angle_at_optimal", [&](ThelenParameters& p) { p.pennation_angle_at_optimal = nan; }},
      {"pennation_angle_at_optimal", [](ThelenParameters& p) { p.pennation_angle_at_optimal = -0.1; }},
      {"pennation_angle_at_optimal", [](ThelenParameters& p) { p.pennation_angle_at_optimal = 1.5; }},
      {"max_contraction_velocity", [](ThelenParameters& p) { p.max_contraction_velocity = 0; }},
      {"activation_time_constant", [](ThelenParameters& p) { p.activation_time_constant = 0; }},
      {"deactivation_time_constant", [](ThelenParameters& p) { p.deactivation_time_constant = -1; }},
      {"minimum_activation", [](ThelenParameters& p) { p.minimum_activation = 0.0; }},
      {"minimum_activation", [](ThelenParameters& p) { p.minimum_activation = 1.0; }},
      {"fmax_tendon_strain", [](ThelenParameters& p) { p.fmax_tendon_strain = 0; }},
      {"fmax_muscle_strain", [](ThelenParameters& p) { p.fmax_muscle_strain = 0; }},
      {"kshape_active", [](ThelenParameters& p) { p.kshape_active = 0; }},
      {"kshape_passive", [](ThelenParameters& p) { p.kshape_passive = 0; }},
      {"af", [](ThelenParameters& p) { p.af = 0; }},
      {"flen", [](ThelenParameters& p) { p.flen = 1.0; }},
      {"fv_linear_extrap_threshold", [](ThelenParameters& p) { p.fv_linear_extrap_threshold = 1.0; }},
      {"fv_linear_extrap_threshold", [](ThelenParameters& p) { p.fv_linear_extrap_threshold = 0.7; }},
      {"maximum_pennation_angle", [](ThelenParameters& p) { p.maximum_pennation_angle = 1.6; }},
      {"maximum_pennation_angle", [](ThelenParameters& p) { p.maximum_pennation_angle = 0.0; }},
  };
  for (const Case& c : cases) {
    ThelenParameters p = PennatedSample();
    c.spoil(p);
    try {
      p.validate("arm16.json", "/muscles/3");
      ADD_FAILURE() << "no throw for " << c.field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "arm16.json");
      EXPECT_EQ(e.field(), "/muscles/3/" + c.field) << e.what();
    }
  }
}

TEST(ThelenCurves, ActiveForceLengthClosedFormAndKnownPoints) {
  const ThelenParameters p = PennatedSample();
  EXPECT_EQ(ActiveForceLength(1.0, p), 1.0);
  // f_L(1 ± sqrt(γ)) = 1/e.
  EXPECT_NEAR(ActiveForceLength(1.0 + std::sqrt(0.45), p), std::exp(-1.0), 1e-15);
  EXPECT_NEAR(ActiveForceLength(1.0 - std::sqrt(0.45), p), std::exp(-1.0), 1e-15);
  for (double x = 0.2; x <= 2.0; x += 0.05) {
    EXPECT_NEAR(ActiveForceLength(x, p), std::exp(-(x - 1) * (x - 1) / 0.45), 1e-15) << x;
    EXPECT_NEAR(ActiveForceLength(x, p), ActiveForceLength(2.0 - x, p), 1e-15);  // symmetric
  }
  EXPECT_EQ(ActiveForceLengthDerivative(1.0, p), 0.0);
}

TEST(ThelenCurves, PassiveForceLengthClosedFormAndKnownPoints) {
  const ThelenParameters p = PennatedSample();
  EXPECT_EQ(PassiveForceLength(1.0, p), 0.0);
  EXPECT_EQ(PassiveForceLength(0.7, p), 0.0);
  EXPECT_NEAR(PassiveForceLength(1.0 + 0.6, p), 1.0, 1e-14);  // f_PE(1 + e0M) = 1
  for (double x = 1.01; x <= 1.9; x += 0.03) {
    const double closed = (std::exp(5.0 * (x - 1) / 0.6) - 1) / (std::exp(5.0) - 1);
    EXPECT_NEAR(PassiveForceLength(x, p), closed, 1e-13 * (1 + closed)) << x;
  }
  // Slope jumps at l̃ = 1 from 0 to k_PE/(e0M(e^k_PE − 1)).
  EXPECT_EQ(PassiveForceLengthDerivative(1.0, p), 0.0);
  EXPECT_NEAR(PassiveForceLengthDerivative(1.0 + 1e-12, p), 5.0 / (0.6 * (std::exp(5.0) - 1)), 1e-10);
}

TEST(ThelenCurves, TendonForceStrainKnownPoints) {
  const ThelenParameters p = PennatedSample();
  const double e0 = 0.04, e3 = std::exp(3.0);
  const double etoe = 99 * e0 * e3 / (166 * e3 - 67);
  const double klin = 0.67 / (e0 - etoe);
  EXPECT_NEAR(p.tendon_toe_strain(), etoe, 1e-17);
  EXPECT_NEAR(p.tendon_linear_stiffness(), klin, 1e-12);
  // Thelen's paper rounds ε_toe to 0.609·e0T.
  EXPECT_NEAR(p.tendon_toe_strain() / e0, 0.609, 5e-4);
  EXPECT_EQ(TendonForceStrain(0.0, p), 0.0);
  EXPECT_EQ(TendonForceStrain(-0.01, p), 0.0);
  EXPECT_NEAR(TendonForceStrain(e0, p), 1.0, 1e-14);        // f_SE(e0T) = 1
  EXPECT_NEAR(TendonForceStrain(etoe, p), 0.33, 1e-15);     // toe ends at F_toe
  for (double e = 0.0005; e < 0.08; e += 0.0011) {
    const double closed = e > etoe ? klin * (e - etoe) + 0.33
                                   : 0.33 / (e3 - 1) * (std::exp(3 * e / etoe) - 1);
    EXPECT_NEAR(TendonForceStrain(e, p), closed, 1e-14) << e;
  }
}

TEST(ThelenCurves, TendonIsC1AtToeStrain) {
  const ThelenParameters p = PennatedSample();
  const double etoe = p.tendon_toe_strain();
  const double d = 1e-9;
  // Value: both sides meet (difference is the O(d) slope term only).
  const double left = TendonForceStrain(etoe - d, p), right = TendonForceStrain(etoe + d, p);
  const double slope = p.tendon_linear_stiffness();
  EXPECT_NEAR(right - left, 2 * d * slope, 1e-14);
  // Slope: toe slope at ε_toe equals k_lin (the ε_toe formula is chosen for that).
  const double toe_slope = 0.33 / (std::exp(3.0) - 1) * (3.0 / etoe) * std::exp(3.0);
  EXPECT_NEAR(toe_slope, slope, 1e-11 * slope);
  EXPECT_NEAR(TendonForceStrainDerivative(etoe, p), slope, 1e-11 * slope);        // toe side
  EXPECT_NEAR(TendonForceStrainDerivative(etoe + 1e-15, p), slope, 1e-12 * slope);  // linear side
}

TEST(ThelenCurves, TendonStrainFromForceRoundTrip) {
  const ThelenParameters p = PennatedSample();
  EXPECT_EQ(TendonStrainFromForce(0.0, p), 0.0);
  EXPECT_EQ(TendonStrainFromForce(-3.0, p), 0.0);
  for (double f = 1e-6; f < 3.0; f *= 1.37) {
    const double e = TendonStrainFromForce(f, p);
    EXPECT_NEAR(TendonForceStrain(e, p), f, 1e-13 * (1 + f)) << f;
  }
  EXPECT_NEAR(TendonStrainFromForce(1.0, p), 0.04, 1e-15);
}

TEST(ThelenCurves, AnalyticDerivativesMatchCentralDifferences) {
  ThelenParameters p = PennatedSample();
  const double h = 1e-6;
  for (double x = 0.3; x < 1.9; x += 0.0371) {
    const double fd = CentralDifference([&](double s) { return ActiveForceLength(s, p); }, x, h);
    EXPECT_NEAR(ActiveForceLengthDerivative(x, p), fd, 1e-8) << x;
    if (std::abs(x - 1.0) > 10 * h) {
      const double fdp =
          CentralDifference([&](double s) { return PassiveForceLength(s, p); }, x, h);
      EXPECT_NEAR(PassiveForceLengthDerivative(x, p), fdp, 1e-7 * (1 + std::abs(fdp))) << x;
    }
  }
  const double etoe = p.tendon_toe_strain();
  for (double e = -0.01; e < 0.1; e += 0.00173) {
    if (std::abs(e) < 1e-6 || std::abs(e - etoe) < 1e-6) continue;  // the two joints
    const double hs = 1e-8;
    const double fd = CentralDifference([&](double s) { return TendonForceStrain(s, p); }, e, hs);
    EXPECT_NEAR(TendonForceStrainDerivative(e, p), fd, 1e-6 * (1 + std::abs(fd))) << e;
  }
  // Different shape constants: the derivatives follow the parameters.
  p.kshape_active = 0.3;
  p.kshape_passive = 4.0;
  p.fmax_muscle_strain = 0.5;
  p.fmax_tendon_strain = 0.033;
  for (double x : {0.6, 1.2, 1.45}) {
    EXPECT_NEAR(ActiveForceLengthDerivative(x, p),
                CentralDifference([&](double s) { return ActiveForceLength(s, p); }, x, h), 1e-8);
    EXPECT_NEAR(PassiveForceLengthDerivative(x, p),
                CentralDifference([&](double s) { return PassiveForceLength(s, p); }, x, h),
                1e-6 * (1 + PassiveForceLengthDerivative(x, p)));
  }
  EXPECT_NEAR(TendonForceStrain(0.033, p), 1.0, 1e-14);
}

TEST(ThelenPennation, ConstantThicknessAndClamp) {
  ThelenParameters p = PennatedSample();
  const double h = p.optimal_fiber_length * std::sin(0.2);
  EXPECT_NEAR(p.parallelogram_height(), h, 1e-17);
  EXPECT_NEAR(PennationAngle(p.optimal_fiber_length, p), 0.2, 1e-15);
  const double lmin = h / std::sin(std::acos(0.1));
  EXPECT_NEAR(p.minimum_fiber_length(), lmin, 1e-17);
  for (double l = lmin * 1.0001; l < 0.3; l *= 1.1) {
    EXPECT_NEAR(l * std::sin(PennationAngle(l, p)), h, 1e-15) << l;
  }
  EXPECT_EQ(PennationAngle(lmin, p), std::acos(0.1));
  EXPECT_EQ(PennationAngle(0.5 * lmin, p), std::acos(0.1));
  EXPECT_NEAR(PennationAngle(lmin * (1 + 1e-12), p), std::acos(0.1), 1e-5);  // continuous
  // Straight muscle: φ = 0 everywhere, and l_min is 1% of l_opt (not 0 as in OpenSim).
  p.pennation_angle_at_optimal = 0.0;
  EXPECT_EQ(PennationAngle(0.05, p), 0.0);
  EXPECT_EQ(PennationAngle(0.0005, p), 0.0);
  EXPECT_NEAR(p.minimum_fiber_length(), 0.01 * p.optimal_fiber_length, 1e-18);
}

}  // namespace
}  // namespace msk
