// Thelen 2003 muscle (docs/method.md §1, Eq. 1–5) as pure functions; see the header
// for the equations and docs/muscle.md for the differences from OpenSim 4.
#include "pipeline/model/thelen_muscle.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "pipeline/core/error.h"
#include "pipeline/core/require.h"
#include "pipeline/core/units.h"

namespace msk {
namespace {


std::string Describe(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

std::string MuscleLabel(const ThelenParameters& p) {
  return p.name.empty() ? std::string("muscle") : "muscle '" + p.name + "'";
}

// Constants of the force–velocity curve written in q = F/(a f_L) = f_V, where
// Thelen's Eq. 6–7 depend on a only through c = 0.25 + 0.75a (f_L cancels).
struct FvCurve {
  double c;   // 0.25 + 0.75a: v̂ at F = 0 is −c
  double af;  // A_f
  double flen;
  double k;   // (2 + 2/A_f)/(F_len − 1), lengthening b = k·a f_L (F_len − q)
  double q1;  // threshold·F_len: start of the lengthening extrapolation
  double v1;  // v̂ at q1
  double s0;  // dv̂/dq at q = 0 (start of the shortening extrapolation)
  double s1;  // dv̂/dq at q1
};

FvCurve MakeFvCurve(double a, const ThelenParameters& p) {
  FvCurve f;
  f.c = 0.25 + 0.75 * a;
  f.af = p.af;
  f.flen = p.flen;
  f.k = (2.0 + 2.0 / p.af) / (p.flen - 1.0);
  f.q1 = p.fv_linear_extrap_threshold * p.flen;
  f.v1 = f.c * (f.q1 - 1.0) / (f.k * (f.flen - f.q1));
  f.s0 = f.c * (1.0 + 1.0 / p.af);
  const double gap = f.flen - f.q1;
  f.s1 = f.c * (f.flen - 1.0) / (f.k * gap * gap);
  return f;
}

// v̂(q) and dv̂/dq: OpenSim's calcdlceN / calcDdlceDaFalFv divided through by a f_L.
// Branch boundaries follow OpenSim: extrapolate for F <= 0 and F >= q1·a f_L.
double FvInverseOfQ(const FvCurve& f, double q) {
  if (q <= 0.0) return -f.c + f.s0 * q;
  if (q <= 1.0) return f.c * (q - 1.0) / (1.0 + q / f.af);
  if (q < f.q1) return f.c * (q - 1.0) / (f.k * (f.flen - q));
  return f.v1 + f.s1 * (q - f.q1);
}

double FvInverseSlopeOfQ(const FvCurve& f, double q) {
  if (q <= 0.0) return f.s0;
  if (q <= 1.0) {
    const double b = 1.0 + q / f.af;
    return f.c * (1.0 + 1.0 / f.af) / (b * b);
  }
  if (q < f.q1) {
    const double b = f.flen - q;
    return f.c * (f.flen - 1.0) / (f.k * b * b);
  }
  return f.s1;
}

// The same branches solved for q (each Thelen branch is a Möbius map in q).
double FvOfV(const FvCurve& f, double v) {
  if (v <= -f.c) return (v + f.c) / f.s0;
  if (v <= 0.0) return (f.c + v) / (f.c - v / f.af);
  if (v < f.v1) return (f.c + v * f.k * f.flen) / (f.c + v * f.k);
  return f.q1 + (v - f.v1) / f.s1;
}

double FvSlopeOfV(const FvCurve& f, double v) {
  if (v <= -f.c) return 1.0 / f.s0;
  if (v <= 0.0) {
    const double d = f.c - v / f.af;
    return f.c * (1.0 + 1.0 / f.af) / (d * d);
  }
  if (v < f.v1) {
    const double d = f.c + v * f.k;
    return f.k * f.c * (f.flen - 1.0) / (d * d);
  }
  return 1.0 / f.s1;
}

double ClampActivation(double a, const ThelenParameters& p) {
  return std::min(1.0, std::max(p.minimum_activation, a));
}

// The curves with the constants of p precomputed (ThelenConstants); the
// public functions below call these with ThelenConstants(p).
double PennationAngleWith(double l, const ThelenParameters& p, const ThelenConstants& c) {
  // As MuscleFixedWidthPennationModel::calcPennationAngle (with our l_min).
  if (!(p.pennation_angle_at_optimal > 0.0)) return 0.0;
  if (!(l > c.min_fiber_length)) return p.maximum_pennation_angle;
  const double s = c.height / l;
  return (s < c.sin_max_pennation) ? std::asin(s) : p.maximum_pennation_angle;
}

double PassiveForceLengthWith(double ln, const ThelenParameters& p, const ThelenConstants& c) {
  if (!(ln > 1.0)) return 0.0;
  return std::expm1(p.kshape_passive * (ln - 1.0) / p.fmax_muscle_strain) / c.passive_scale;
}

double PassiveForceLengthDerivativeWith(double ln, const ThelenParameters& p, const ThelenConstants& c) {
  if (!(ln > 1.0)) return 0.0;
  const double k = p.kshape_passive / p.fmax_muscle_strain;
  return k * std::exp(k * (ln - 1.0)) / c.passive_scale;
}

double TendonForceStrainWith(double eps, const ThelenConstants& c) {
  const double etoe = c.toe_strain;
  if (eps > etoe) return c.linear_stiffness * (eps - etoe) + kThelenToeForce;
  if (eps > 0.0) return c.toe_scale * std::expm1(kThelenToeShape * eps / etoe);
  return 0.0;
}

double TendonForceStrainDerivativeWith(double eps, const ThelenConstants& c) {
  const double etoe = c.toe_strain;
  if (eps > etoe) return c.linear_stiffness;
  if (eps > 0.0) return c.toe_scale * (kThelenToeShape / etoe) * std::exp(kThelenToeShape * eps / etoe);
  return 0.0;
}

// Geometry of the constant-thickness pennation model at fiber length l (l >= l_min).
struct Pennation {
  double phi = 0, cos_phi = 1, sin_phi = 0;
  double dcos_dl = 0;     // d cos φ / dl [1/m]
  double dlat_dl = 1;     // d(l cos φ)/dl [-]
  bool regular = false;   // φ = asin(h/l) (not 0, not clamped at α_max)
};

Pennation PennationAt(double l, const ThelenParameters& p, const ThelenConstants& c) {
  Pennation g;
  g.phi = PennationAngleWith(l, p, c);
  g.cos_phi = std::cos(g.phi);
  g.sin_phi = std::sin(g.phi);
  const double h = c.height;
  // At l = l_min itself the derivatives are the one-sided ones from above (the
  // only direction the clamped fiber may move), so l_min counts as regular.
  g.regular = p.pennation_angle_at_optimal > 0.0 && l >= c.min_fiber_length;
  if (g.regular) {
    // cos φ = sqrt(1 − h²/l²); l cos φ = sqrt(l² − h²) so d(l cos φ)/dl = 1/cos φ.
    g.dcos_dl = h * h / (l * l * l * g.cos_phi);
    g.dlat_dl = 1.0 / g.cos_phi;
  } else {
    g.dcos_dl = 0.0;
    g.dlat_dl = g.cos_phi;
  }
  return g;
}

void RequireFinite(double x, const char* what, const char* where, const ThelenParameters& p) {
  if (!std::isfinite(x)) {
    throw NumericalError(std::string(where) + ": " + MuscleLabel(p) + ": " + what +
                         " is not finite (" + Describe(x) + ")");
  }
}

// Eq. 4 residual at a candidate fiber length, with its slope at frozen f_V.
struct EquilibriumPoint {
  double l = 0;
  double r = 0;      // F_m cos φ − F_t [N]
  double drdl = 0;   // [N/m]
  double v = 0;      // fiber velocity assumed [m/s]
  double fv = 1;     // force–velocity multiplier assumed [-]
  double tendon_force = 0;  // [N]
};

EquilibriumPoint EvaluateEquilibrium(double a, double l, double mt_length, double mt_speed,
                                     const ThelenParameters& p, FiberVelocityAssumption va) {
  const double f0 = p.max_isometric_force, lopt = p.optimal_fiber_length;
  const double ls = p.tendon_slack_length;
  const ThelenConstants c(p);
  const Pennation g = PennationAt(l, p, c);
  const double ln = l / lopt;
  const double eps = (mt_length - l * g.cos_phi) / ls - 1.0;
  const double fl = ActiveForceLength(ln, p), dfl = ActiveForceLengthDerivative(ln, p);
  const double fpe = PassiveForceLengthWith(ln, p, c), dfpe = PassiveForceLengthDerivativeWith(ln, p, c);
  const double fse = TendonForceStrainWith(eps, c), dfse = TendonForceStrainDerivativeWith(eps, c);
  const double kt = f0 * dfse / ls;  // tendon stiffness [N/m]

  EquilibriumPoint e;
  e.l = l;
  if (va == FiberVelocityAssumption::kShareByStiffness && mt_speed != 0.0) {
    // Isometric along-tendon fiber stiffness d(F_m cos φ)/d(l cos φ) at f_V = 1,
    // as a secant over l ± 1e-3·l_opt: unlike the analytic slope (which jumps
    // with f_PE's slope at l̃ = 1 and with the pennation clamp at l_min) it is
    // continuous in l, so the residual is too and the bracketed solve converges.
    auto along_tendon = [&](double x, double* lat) {
      const double cx = std::cos(PennationAngleWith(x, p, c));
      const double xn = x / lopt;
      *lat = x * cx;
      return f0 * (a * ActiveForceLength(xn, p) + PassiveForceLengthWith(xn, p, c)) * cx;
    };
    const double d = 1e-3 * lopt;  // l >= l_min >= 0.01·l_opt, so l − d > 0
    double lat_p = 0, lat_m = 0;
    const double fp = along_tendon(l + d, &lat_p), fm_ = along_tendon(l - d, &lat_m);
    const double kf = std::max(0.0, (fp - fm_) / (lat_p - lat_m));
    // Series springs: the tendon takes the share kf/(kf + kt) of the stretch.
    const double tendon_speed = (kf + kt > 0.0) ? mt_speed * kf / (kf + kt) : mt_speed;
    e.v = (mt_speed - tendon_speed) * g.cos_phi;
    e.fv = std::max(0.0, ForceVelocity(a, e.v / (p.max_contraction_velocity * lopt), p));
  }
  const double fm = f0 * (a * fl * e.fv + fpe);
  const double dfm = f0 * (a * e.fv * dfl + dfpe) / lopt;
  e.tendon_force = f0 * fse;
  e.r = fm * g.cos_phi - e.tendon_force;
  // dF_t/dl = −kt·d(l cos φ)/dl, so the residual slope adds it back.
  e.drdl = dfm * g.cos_phi + fm * g.dcos_dl + kt * g.dlat_dl;
  return e;
}

}  // namespace

// ------------------------------------------------------------ parameters
void ThelenParameters::validate(const std::string& file, const std::string& prefix) const {
  const auto positive = [&](double x, const char* field) {
    RequireInput(x > 0, prefix + "/" + field, "a finite number > 0", x, file);
  };
  positive(max_isometric_force, "max_isometric_force");
  positive(optimal_fiber_length, "optimal_fiber_length");
  positive(tendon_slack_length, "tendon_slack_length");
  positive(max_contraction_velocity, "max_contraction_velocity");
  positive(activation_time_constant, "activation_time_constant");
  positive(deactivation_time_constant, "deactivation_time_constant");
  positive(fmax_tendon_strain, "fmax_tendon_strain");
  positive(fmax_muscle_strain, "fmax_muscle_strain");
  positive(kshape_active, "kshape_active");
  positive(kshape_passive, "kshape_passive");
  positive(af, "af");
  RequireInput(minimum_activation >= 0.01 && minimum_activation < 1.0, prefix + "/minimum_activation",
               "a number in [0.01, 1) (OpenSim's Thelen2003Muscle bound)", minimum_activation, file);
  RequireInput(flen > 1.0, prefix + "/flen", "a finite number > 1", flen, file);
  RequireInput(fv_linear_extrap_threshold > 1.0 / flen && fv_linear_extrap_threshold < 1.0,
               prefix + "/fv_linear_extrap_threshold",
               "a number in (1/flen, 1) = (" + FormatNumber(1.0 / flen) + ", 1)", fv_linear_extrap_threshold, file);
  RequireInput(maximum_pennation_angle > 0.0 && maximum_pennation_angle <= kPi / 2,
               prefix + "/maximum_pennation_angle", "an angle in (0, pi/2] rad", maximum_pennation_angle, file);
  RequireInput(pennation_angle_at_optimal >= 0.0 && pennation_angle_at_optimal < maximum_pennation_angle,
               prefix + "/pennation_angle_at_optimal",
               "an angle in [0, maximum_pennation_angle = " + FormatNumber(maximum_pennation_angle) + ") rad",
               pennation_angle_at_optimal, file);
}

double ThelenParameters::parallelogram_height() const {
  return optimal_fiber_length * std::sin(pennation_angle_at_optimal);
}

double ThelenParameters::minimum_fiber_length() const {
  return std::max(parallelogram_height() / std::sin(maximum_pennation_angle),
                  0.01 * optimal_fiber_length);
}

double ThelenParameters::tendon_toe_strain() const {
  const double e3 = std::exp(3.0);
  return 99.0 * fmax_tendon_strain * e3 / (166.0 * e3 - 67.0);
}

double ThelenParameters::tendon_linear_stiffness() const {
  return (1.0 - kThelenToeForce) / (fmax_tendon_strain - tendon_toe_strain());
}

ThelenConstants::ThelenConstants(const ThelenParameters& p)
    : height(p.parallelogram_height()),
      min_fiber_length(p.minimum_fiber_length()),
      sin_max_pennation(std::sin(p.maximum_pennation_angle)),
      toe_strain(p.tendon_toe_strain()),
      linear_stiffness(p.tendon_linear_stiffness()),
      toe_scale(kThelenToeForce / std::expm1(kThelenToeShape)),
      passive_scale(std::expm1(p.kshape_passive)) {}

// ------------------------------------------------------------ activation
double ActivationTimeConstant(double excitation, double activation, const ThelenParameters& p) {
  const double u = ClampActivation(excitation, p);
  const double a = ClampActivation(activation, p);
  return (u > a) ? p.activation_time_constant * (0.5 + 1.5 * a)
                 : p.deactivation_time_constant / (0.5 + 1.5 * a);
}

double ActivationDerivative(double excitation, double activation, const ThelenParameters& p) {
  const double u = ClampActivation(excitation, p);
  const double a = ClampActivation(activation, p);
  return (u - a) / ActivationTimeConstant(u, a, p);
}

// ------------------------------------------------------------ force–length curves
double ActiveForceLength(double ln, const ThelenParameters& p) {
  const double x = ln - 1.0;
  return std::exp(-x * x / p.kshape_active);
}

double ActiveForceLengthDerivative(double ln, const ThelenParameters& p) {
  const double x = ln - 1.0;
  return -2.0 * x / p.kshape_active * std::exp(-x * x / p.kshape_active);
}

double PassiveForceLength(double ln, const ThelenParameters& p) {
  return PassiveForceLengthWith(ln, p, ThelenConstants(p));
}

double PassiveForceLengthDerivative(double ln, const ThelenParameters& p) {
  return PassiveForceLengthDerivativeWith(ln, p, ThelenConstants(p));
}

double TendonForceStrain(double eps, const ThelenParameters& p) {
  return TendonForceStrainWith(eps, ThelenConstants(p));
}

double TendonForceStrainDerivative(double eps, const ThelenParameters& p) {
  return TendonForceStrainDerivativeWith(eps, ThelenConstants(p));
}

double TendonStrainFromForce(double f, const ThelenParameters& p) {
  const double etoe = p.tendon_toe_strain();
  if (!(f > 0.0)) return 0.0;
  if (f <= kThelenToeForce) {
    return etoe / kThelenToeShape *
           std::log1p(f * std::expm1(kThelenToeShape) / kThelenToeForce);
  }
  return etoe + (f - kThelenToeForce) / p.tendon_linear_stiffness();
}

// ------------------------------------------------------------ force–velocity
double ForceVelocityInverse(double a, double fl, double active_force, const ThelenParameters& p) {
  MSK_DEMAND(a > 0.0 && fl > 0.0, "force-velocity needs a > 0 and f_L > 0");
  return FvInverseOfQ(MakeFvCurve(a, p), active_force / (a * fl));
}

double ForceVelocityInverseDerivative(double a, double fl, double active_force,
                                      const ThelenParameters& p) {
  MSK_DEMAND(a > 0.0 && fl > 0.0, "force-velocity needs a > 0 and f_L > 0");
  const double afl = a * fl;
  return FvInverseSlopeOfQ(MakeFvCurve(a, p), active_force / afl) / afl;
}

double ForceVelocity(double a, double vn, const ThelenParameters& p) {
  MSK_DEMAND(a > 0.0, "force-velocity needs a > 0");
  return FvOfV(MakeFvCurve(a, p), vn);
}

double ForceVelocityDerivative(double a, double vn, const ThelenParameters& p) {
  MSK_DEMAND(a > 0.0, "force-velocity needs a > 0");
  return FvSlopeOfV(MakeFvCurve(a, p), vn);
}

// ------------------------------------------------------------ pennation
double PennationAngle(double l, const ThelenParameters& p) {
  return PennationAngleWith(l, p, ThelenConstants(p));
}

// ------------------------------------------------------------ equilibrium state
MuscleDynamics EvaluateMuscle(double activation, double fiber_length, double mt_length,
                              const ThelenParameters& p) {
  return EvaluateMuscle(activation, fiber_length, mt_length, p, ThelenConstants(p));
}

MuscleDynamics EvaluateMuscle(double activation, double fiber_length, double mt_length,
                              const ThelenParameters& p, const ThelenConstants& c) {
  RequireFinite(activation, "activation", "EvaluateMuscle", p);
  RequireFinite(fiber_length, "fiber length", "EvaluateMuscle", p);
  RequireFinite(mt_length, "musculotendon length", "EvaluateMuscle", p);

  const double f0 = p.max_isometric_force, lopt = p.optimal_fiber_length;
  const double ls = p.tendon_slack_length, lmin = c.min_fiber_length;
  MuscleDynamics m;
  m.activation = ClampActivation(activation, p);
  m.fiber_length = std::max(fiber_length, lmin);
  m.norm_fiber_length = m.fiber_length / lopt;

  const Pennation g = PennationAt(m.fiber_length, p, c);
  m.pennation_angle = g.phi;
  m.cos_pennation = g.cos_phi;
  m.fiber_length_along_tendon = m.fiber_length * g.cos_phi;
  m.tendon_length = mt_length - m.fiber_length_along_tendon;
  m.tendon_strain = m.tendon_length / ls - 1.0;

  const double a = m.activation, ln = m.norm_fiber_length;
  m.active_force_length = ActiveForceLength(ln, p);
  m.passive_force_length = PassiveForceLengthWith(ln, p, c);
  m.norm_tendon_force = TendonForceStrainWith(m.tendon_strain, c);
  m.tendon_force = f0 * m.norm_tendon_force;
  m.tendon_stiffness = f0 * TendonForceStrainDerivativeWith(m.tendon_strain, c) / ls;

  const double afl = a * m.active_force_length;
  if (!(afl > 1e-200)) {
    throw NumericalError("EvaluateMuscle: " + MuscleLabel(p) + ": normalised fiber length " +
                         Describe(ln) + " makes a*f_L underflow; the fiber state is broken");
  }
  // Eq. 4 solved for the active force, then Eq. 5 inverted for the velocity.
  const double active = m.norm_tendon_force / g.cos_phi - m.passive_force_length;
  const FvCurve fv_curve = MakeFvCurve(a, p);
  m.force_velocity = active / afl;
  m.norm_fiber_velocity = FvInverseOfQ(fv_curve, m.force_velocity);

  if (fiber_length <= lmin && m.norm_fiber_velocity <= 0.0) {
    // OpenSim's isFiberStateClamped: the fiber may not shorten below l_min. As
    // there, the fiber then develops no force and has no stiffness; the tendon
    // force still follows from geometry.
    m.fiber_state_clamped = true;
    m.force_velocity = 1.0;
    m.norm_fiber_velocity = 0.0;
    return m;  // velocities, fiber forces and fiber stiffness stay 0
  }

  m.fiber_velocity = m.norm_fiber_velocity * p.max_contraction_velocity * lopt;
  m.fiber_velocity_along_tendon = m.fiber_velocity * g.dlat_dl;
  m.pennation_angular_velocity =
      g.regular ? -(m.fiber_velocity / m.fiber_length) * (g.sin_phi / g.cos_phi) : 0.0;
  m.active_fiber_force = f0 * afl * m.force_velocity;
  m.passive_fiber_force = f0 * m.passive_force_length;
  m.fiber_force = m.active_fiber_force + m.passive_fiber_force;
  m.fiber_force_along_tendon = m.fiber_force * g.cos_phi;

  const double dfm = f0 *
                     (a * m.force_velocity * ActiveForceLengthDerivative(ln, p) +
                      PassiveForceLengthDerivativeWith(ln, p, c)) /
                     lopt;
  m.fiber_stiffness_along_tendon = (dfm * g.cos_phi + m.fiber_force * g.dcos_dl) / g.dlat_dl;
  const double ksum = m.fiber_stiffness_along_tendon + m.tendon_stiffness;
  m.musculotendon_stiffness =
      (ksum != 0.0) ? m.fiber_stiffness_along_tendon * m.tendon_stiffness / ksum : 0.0;
  return m;
}

// ------------------------------------------------------------ initial equilibrium
void EquilibriumOptions::validate() const {
  if (!(std::isfinite(tolerance) && tolerance > 0.0 && tolerance < 1.0)) {
    throw InputError("", "/tolerance", "expected a number in (0, 1), got " + Describe(tolerance));
  }
  if (max_iterations < 1) {
    throw InputError("", "/max_iterations",
                     "expected an integer >= 1, got " + std::to_string(max_iterations));
  }
}

EquilibriumSolution SolveEquilibriumFiberLength(double activation, double mt_length,
                                                double mt_speed, const ThelenParameters& p,
                                                const EquilibriumOptions& options) {
  options.validate();
  RequireFinite(activation, "activation", "SolveEquilibriumFiberLength", p);
  RequireFinite(mt_length, "musculotendon length", "SolveEquilibriumFiberLength", p);
  RequireFinite(mt_speed, "musculotendon speed", "SolveEquilibriumFiberLength", p);

  const double a = ClampActivation(activation, p);
  const double tol = options.tolerance * p.max_isometric_force;
  const double h = p.parallelogram_height();
  const FiberVelocityAssumption va = options.velocity_assumption;
  auto eval = [&](double l) { return EvaluateEquilibrium(a, l, mt_length, mt_speed, p, va); };

  EquilibriumSolution sol;
  auto finish = [&](const EquilibriumPoint& e, EquilibriumStatus status, const std::string& msg) {
    sol.status = status;
    sol.message = msg;
    sol.fiber_length = e.l;
    sol.fiber_velocity = e.v;
    sol.force_velocity = e.fv;
    sol.tendon_force = e.tendon_force;
    sol.residual = e.r;
    return sol;
  };

  double lo = p.minimum_fiber_length();
  EquilibriumPoint e_lo = eval(lo);
  if (std::abs(e_lo.r) <= tol) return finish(e_lo, EquilibriumStatus::kConverged, "converged at l_min");
  if (e_lo.r > 0.0) {
    return finish(e_lo, EquilibriumStatus::kFiberAtLowerBound,
                  "fiber force exceeds tendon force at the minimum fiber length " + Describe(lo) +
                      " m (musculotendon length " + Describe(mt_length) + " m)");
  }
  // r(lo) < 0 means the tendon is taut at l_min, so the slack point lies above it;
  // there the tendon force is 0 and the residual >= 0: a sign change is bracketed.
  const double lat_slack = mt_length - p.tendon_slack_length;
  double hi = std::max(lo, std::sqrt(lat_slack * lat_slack + h * h));
  EquilibriumPoint e_hi = eval(hi);
  if (std::abs(e_hi.r) <= tol) return finish(e_hi, EquilibriumStatus::kConverged, "converged at the tendon slack point");
  MSK_DEMAND(e_hi.r > 0.0, "equilibrium residual must be >= 0 where the tendon is slack");

  // Initial guess: tendon carrying the isometric force at l_opt.
  double x;
  {
    const double eps_guess =
        TendonStrainFromForce(a * std::cos(p.pennation_angle_at_optimal), p);
    const double lat = mt_length - p.tendon_slack_length * (1.0 + eps_guess);
    x = (lat > 0.0) ? std::sqrt(lat * lat + h * h) : 0.5 * (lo + hi);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
  }

  EquilibriumPoint best = (std::abs(e_lo.r) < std::abs(e_hi.r)) ? e_lo : e_hi;
  double r_prev = std::numeric_limits<double>::infinity();
  for (int it = 1; it <= options.max_iterations; ++it) {
    const EquilibriumPoint e = eval(x);
    sol.iterations = it;
    if (std::abs(e.r) < std::abs(best.r)) best = e;
    if (std::abs(e.r) <= tol) return finish(e, EquilibriumStatus::kConverged, "converged");
    if (e.r < 0.0) lo = x; else hi = x;
    if (!(hi - lo > 4.0 * std::numeric_limits<double>::epsilon() * hi)) {
      return finish(best, EquilibriumStatus::kNotConverged,
                    "bracket collapsed at l = " + Describe(x) + " m with residual " +
                        Describe(e.r) + " N (the residual jumps across zero there)");
    }
    // Newton step if it stays inside the bracket and the last step at least
    // halved the residual; otherwise bisect (always makes progress).
    double next = 0.5 * (lo + hi);
    if (e.drdl > 0.0 && std::abs(e.r) <= 0.5 * r_prev) {
      const double newton = x - e.r / e.drdl;
      if (newton > lo && newton < hi) next = newton;
    }
    r_prev = std::abs(e.r);
    x = next;
  }
  return finish(best, EquilibriumStatus::kNotConverged,
                "no convergence in " + std::to_string(options.max_iterations) +
                    " iterations; best residual " + Describe(best.r) + " N");
}

// ------------------------------------------------------------ CMC / static optimisation
MuscleActuation ActuationAtState(double reference_activation, double fiber_length,
                                 double fiber_velocity, double mt_length,
                                 const ThelenParameters& p) {
  RequireFinite(reference_activation, "reference activation", "ActuationAtState", p);
  RequireFinite(fiber_length, "fiber length", "ActuationAtState", p);
  RequireFinite(fiber_velocity, "fiber velocity", "ActuationAtState", p);
  RequireFinite(mt_length, "musculotendon length", "ActuationAtState", p);
  const double f0 = p.max_isometric_force, lopt = p.optimal_fiber_length;
  const double a_ref = ClampActivation(reference_activation, p);
  const double l = std::max(fiber_length, p.minimum_fiber_length());
  const double cos_phi = std::cos(PennationAngle(l, p));
  const double ln = l / lopt;
  const double vn = fiber_velocity / (p.max_contraction_velocity * lopt);

  MuscleActuation out;
  out.force_velocity = std::max(0.0, ForceVelocity(a_ref, vn, p));
  out.slope = f0 * ActiveForceLength(ln, p) * out.force_velocity * cos_phi;
  out.offset = f0 * PassiveForceLength(ln, p) * cos_phi;
  const double eps = (mt_length - l * cos_phi) / p.tendon_slack_length - 1.0;
  out.tendon_force = f0 * TendonForceStrain(eps, p);
  return out;
}

}  // namespace msk
