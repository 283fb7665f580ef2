// Thelen 2003 equilibrium musculotendon model, as OpenSim 4's Thelen2003Muscle,
// written as pure functions (no Simbody, no state objects). docs/method.md §1,
// Eq. 1–5; docs/muscle.md lists every constant and every difference from OpenSim.
//
// Notation (all forces normalised by F0 unless the name says [N]):
//   l      fiber length [m]                    l̃ = l / l_opt            [-]
//   v      fiber velocity [m/s], + lengthening  v̂ = v / (v_max·l_opt)    [-]
//   l_mt   musculotendon (path) length [m]      ε = l_t / l_s − 1        [-]
//   φ      pennation angle [rad], l·sin φ = h = l_opt·sin α0 (constant thickness)
//   l_t    tendon length = l_mt − l·cos φ [m]
//   a      activation [-],  u  excitation [-]
//
// How a Simbody arm uses this (z-states a and l per muscle):
//   ȧ  = ActivationDerivative(u, a, p)                               (Eq. 1–2)
//   l̇  = EvaluateMuscle(a, l, l_mt, p).fiber_velocity                (Eq. 3–5)
//   tension applied along the path = EvaluateMuscle(...).tendon_force [N]
//   initial l: SolveEquilibriumFiberLength(a, l_mt, l̇_mt, p).fiber_length
// CMC / static optimisation: ActuationAtState(...) gives F(a) = offset + slope·a.
//
// Thread safety: every function is pure (reads its arguments only), so any
// number of threads may call them concurrently; results are deterministic.
#pragma once

#include <limits>
#include <string>

namespace msk {

// Tendon toe-region constants of Thelen 2003 (hard-coded in OpenSim's
// Thelen2003Muscle::calcfse, not properties): k_toe and F_toe.
inline constexpr double kThelenToeShape = 3.0;   // k_toe [-]
inline constexpr double kThelenToeForce = 0.33;  // F_toe [-] (normalised force at ε_toe)

// Parameters of one Thelen 2003 muscle. The first block is per muscle and has
// no usable default (NaN until set, which validate() rejects); the second block
// holds the curve constants shared by all muscles, with OpenSim 4
// Thelen2003Muscle defaults (OpenSim property names in brackets).
struct ThelenParameters {
  std::string name;  // used only in error messages

  // --- per muscle
  double max_isometric_force = std::numeric_limits<double>::quiet_NaN();   // F0 [N]
  double optimal_fiber_length = std::numeric_limits<double>::quiet_NaN();  // l_opt [m]
  double tendon_slack_length = std::numeric_limits<double>::quiet_NaN();   // l_s [m]
  double pennation_angle_at_optimal = std::numeric_limits<double>::quiet_NaN();  // α0 [rad]
  double max_contraction_velocity = 10.0;  // v_max [l_opt/s]

  // --- shared curve constants (OpenSim 4 Thelen2003Muscle defaults)
  double activation_time_constant = 0.015;    // τ_act [s]   (activation_time_constant)
  double deactivation_time_constant = 0.050;  // τ_deact [s] (deactivation_time_constant)
  double minimum_activation = 0.01;           // a_min [-]   (minimum_activation)
  double fmax_tendon_strain = 0.04;           // e0T [-]     (FmaxTendonStrain)
  double fmax_muscle_strain = 0.6;            // e0M [-]     (FmaxMuscleStrain)
  double kshape_active = 0.45;                // γ [-]       (KshapeActive)
  double kshape_passive = 5.0;                // k_PE [-]    (KshapePassive)
  double af = 0.25;                           // A_f [-]     (Af)
  double flen = 1.4;                          // F_len [-]   (Flen)
  double fv_linear_extrap_threshold = 0.95;   // [-]         (fv_linear_extrap_threshold)
  double maximum_pennation_angle = 1.4706289056333368;  // acos(0.1) [rad] (maximum_pennation_angle)

  // Throws InputError(file, field_prefix + "/<field>", what) for the first
  // field out of range: F0, l_opt, l_s, v_max, τ's, e0T, e0M, γ, k_PE, A_f > 0
  // and finite; F_len > 1; 1/F_len < threshold < 1; 0.01 <= a_min < 1
  // (OpenSim's bound); 0 <= α0 < α_max <= π/2.
  void validate(const std::string& file = {}, const std::string& field_prefix = {}) const;

  // h = l_opt·sin α0 [m], the constant fiber "thickness" of the pennation model.
  double parallelogram_height() const;
  // l_min [m]: the fiber length at the maximum pennation angle, h / sin α_max,
  // but never below 0.01·l_opt (OpenSim gives 0 for α0 = 0; see docs/muscle.md).
  double minimum_fiber_length() const;
  // ε_toe = 99·e0T·e³/(166·e³ − 67) [-] and k_lin = 0.67/(e0T − ε_toe) [-]
  // (docs/method.md §1; the exact values behind Thelen's rounded ε_toe = 0.609·e0T).
  double tendon_toe_strain() const;
  double tendon_linear_stiffness() const;
};

// Constants derived from one parameter set: the sines and exponentials of
// parameters that the curves below use. Computing them once per muscle (the
// Arm does) instead of in every call removes ~10 sin/exp per EvaluateMuscle;
// the values are the same bits as the inline expressions. Stale once p changes.
struct ThelenConstants {
  ThelenConstants() = default;
  explicit ThelenConstants(const ThelenParameters& p);
  double height = 0;             // h = l_opt·sin α0 [m]
  double min_fiber_length = 0;   // l_min [m]
  double sin_max_pennation = 0;  // sin α_max [-]
  double toe_strain = 0;         // ε_toe [-]
  double linear_stiffness = 0;   // k_lin [-]
  double toe_scale = 0;          // F_toe/(e^k_toe − 1) [-]
  double passive_scale = 0;      // e^k_PE − 1 [-]
};

// ------------------------------------------------------------ activation
// Eq. 1–2: ȧ = (u − a)/τ, τ = τ_act(0.5 + 1.5a) if u > a, else τ_deact/(0.5 + 1.5a).
// Clamping: a is clamped to [a_min, 1] exactly as OpenSim 4's
// MuscleFirstOrderActivationDynamicModel::calcDerivative does; u is clamped to
// [a_min, 1], the control bounds OpenSim's Thelen2003Muscle sets
// (min_control = minimum_activation, max_control = 1), so u = 0 cannot drive
// the state below a_min. Inputs [-]; returns ȧ [1/s].
double ActivationDerivative(double excitation, double activation, const ThelenParameters& p);
// The τ [s] used above (after the same clamping).
double ActivationTimeConstant(double excitation, double activation, const ThelenParameters& p);

// ------------------------------------------------------------ force–length curves
// f_L(l̃) = exp(−(l̃ − 1)²/γ) [-]; derivative d f_L / d l̃ [-].
double ActiveForceLength(double norm_fiber_length, const ThelenParameters& p);
double ActiveForceLengthDerivative(double norm_fiber_length, const ThelenParameters& p);
// f_PE(l̃) = (exp(k_PE(l̃ − 1)/e0M) − 1)/(exp(k_PE) − 1) for l̃ > 1, else 0 [-];
// derivative d f_PE / d l̃ (jumps at l̃ = 1, from 0 to k_PE/(e0M(e^k_PE − 1))).
double PassiveForceLength(double norm_fiber_length, const ThelenParameters& p);
double PassiveForceLengthDerivative(double norm_fiber_length, const ThelenParameters& p);
// Tendon f_SE(ε) [-]: k_lin(ε − ε_toe) + F_toe for ε > ε_toe;
// F_toe/(e^k_toe − 1)·(exp(k_toe ε/ε_toe) − 1) for 0 < ε <= ε_toe; 0 otherwise.
// C¹ at ε_toe. Derivative d f_SE / d ε [-].
double TendonForceStrain(double tendon_strain, const ThelenParameters& p);
double TendonForceStrainDerivative(double tendon_strain, const ThelenParameters& p);
// Inverse of f_SE on its increasing part: ε such that f_SE(ε) = f for f > 0;
// returns 0 for f <= 0 (the slack tendon carries no force) [-].
double TendonStrainFromForce(double norm_tendon_force, const ThelenParameters& p);

// ------------------------------------------------------------ force–velocity (Eq. 5)
// Thelen 2003 Eq. 6–7 as OpenSim's Thelen2003Muscle::calcdlceN. With the active
// fiber force F = a·f_L·f_V [-] and c = 0.25 + 0.75a:
//   v̂ = c(F − a f_L)/b,  b = a f_L + F/A_f                          (shortening, F <= a f_L)
//                        b = (2 + 2/A_f)(a f_L F_len − F)/(F_len − 1) (lengthening)
// and v̂ is continued linearly (value and slope of the curve at the joint) for
// F <= 0 and for F >= threshold·a·f_L·F_len. Requires a > 0 and f_L > 0.
// Returns v̂ [-] (fiber velocity / (v_max·l_opt)), + lengthening.
double ForceVelocityInverse(double activation, double active_force_length, double active_force,
                            const ThelenParameters& p);
// d v̂ / d F [-], F as above (> 0 everywhere: the curve is strictly increasing).
double ForceVelocityInverseDerivative(double activation, double active_force_length,
                                      double active_force, const ThelenParameters& p);
// The force–velocity multiplier f_V(v̂; a) = F/(a f_L): the exact inverse of
// ForceVelocityInverse, extrapolated branches included, in closed form (both
// branches are Möbius maps). f_V does not depend on f_L. f_V(0) = 1; f_V = 0 at
// v̂ = −c; f_V < 0 beyond (extrapolated branch; not clamped here). Input v̂ [-].
double ForceVelocity(double activation, double norm_fiber_velocity, const ThelenParameters& p);
// d f_V / d v̂ [-].
double ForceVelocityDerivative(double activation, double norm_fiber_velocity,
                               const ThelenParameters& p);

// ------------------------------------------------------------ pennation
// Constant-thickness pennation: φ = asin(h/l) for l > l_min and h/l < sin α_max,
// else α_max; φ = 0 when α0 = 0. Input l [m]; returns φ [rad].
double PennationAngle(double fiber_length, const ThelenParameters& p);

// ------------------------------------------------------------ equilibrium state
// Everything a z-state derivative needs, evaluated at one (a, l, l_mt).
struct MuscleDynamics {
  double activation = 0;                  // a after clamping to [a_min, 1] [-]
  double fiber_length = 0;                // l used: max(l, l_min) [m]
  double norm_fiber_length = 0;           // l̃ [-]
  double pennation_angle = 0;             // φ [rad]
  double cos_pennation = 1;               // cos φ [-]
  double fiber_length_along_tendon = 0;   // l cos φ [m]
  double tendon_length = 0;               // l_t [m]
  double tendon_strain = 0;               // ε [-]
  double active_force_length = 0;         // f_L(l̃) [-]
  double passive_force_length = 0;        // f_PE(l̃) [-]
  double force_velocity = 1;              // f_V [-] (from equilibrium, Eq. 4)
  double norm_tendon_force = 0;           // f_SE(ε) [-]
  double fiber_velocity = 0;              // v = l̇ [m/s], the fiber-length z-state derivative
  double norm_fiber_velocity = 0;         // v̂ [-]
  double fiber_velocity_along_tendon = 0; // d(l cos φ)/dt = v / cos φ [m/s]
  double pennation_angular_velocity = 0;  // φ̇ = −(v/l) tan φ [rad/s]
  double active_fiber_force = 0;          // F0·a·f_L·f_V [N]
  double passive_fiber_force = 0;         // F0·f_PE [N]
  double fiber_force = 0;                 // F0·(a f_L f_V + f_PE) [N] (Eq. 3)
  double fiber_force_along_tendon = 0;    // fiber_force·cos φ [N] (= tendon_force)
  double tendon_force = 0;                // F0·f_SE(ε) [N]: apply this along the path
  double tendon_stiffness = 0;            // dF_t/dl_t [N/m]
  double fiber_stiffness_along_tendon = 0;  // d(F_m cos φ)/d(l cos φ) at frozen f_V [N/m]
  double musculotendon_stiffness = 0;     // the two in series [N/m] (0 if their sum is 0)
  // True when l <= l_min and the equilibrium asks the fiber to shorten: as in
  // OpenSim (isFiberStateClamped) the velocity is then 0 and f_V = 1, so the
  // fiber-length state cannot go below l_min.
  bool fiber_state_clamped = false;
};

// Eq. 3–5 at one state: tendon strain and force from geometry, then
// f_V = (f_SE/cos φ − f_PE)/(a f_L) from Eq. 4 and v from ForceVelocityInverse.
// Inputs: activation [-] (clamped to [a_min, 1]), fiber_length [m] (clamped to
// >= l_min), mt_length [m]. Throws NumericalError on a non-finite input or when
// a·f_L underflows (l̃ beyond ≈ 19, a broken state).
MuscleDynamics EvaluateMuscle(double activation, double fiber_length, double mt_length,
                              const ThelenParameters& p);
// The same with the constants of p computed beforehand (c = ThelenConstants(p)).
MuscleDynamics EvaluateMuscle(double activation, double fiber_length, double mt_length,
                              const ThelenParameters& p, const ThelenConstants& c);

// ------------------------------------------------------------ initial equilibrium
// Which fiber velocity the initial equilibrium assumes.
enum class FiberVelocityAssumption {
  // Share the musculotendon speed between fiber and tendon in proportion to
  // their compliances (OpenSim's initMuscleState heuristic): tendon speed =
  // l̇_mt·k_f/(k_f + k_t), fiber velocity v = (l̇_mt − l̇_t)·cos φ, with k_f the
  // along-tendon fiber stiffness at f_V = 1 (a secant over l ± 1e-3·l_opt, so
  // that it is continuous in l; clamped at >= 0) and k_t the tendon stiffness;
  // f_V = max(0, ForceVelocity(a, v̂)). Equals kIsometric when l̇_mt = 0.
  kShareByStiffness,
  // v = 0, f_V = 1: the fiber is isometric whatever l̇_mt.
  kIsometric,
};

struct EquilibriumOptions {
  double tolerance = 1e-8;  // |F_m cos φ − F0 f_SE| <= tolerance·F0 (OpenSim uses 1e-8·F0)
  int max_iterations = 200; // safeguarded Newton steps (bisection alone needs < 64)
  FiberVelocityAssumption velocity_assumption = FiberVelocityAssumption::kShareByStiffness;
  void validate() const;    // throws InputError naming the field
};

enum class EquilibriumStatus {
  kConverged,          // |residual| <= tolerance·F0
  kFiberAtLowerBound,  // no root with l >= l_min: fiber force exceeds tendon force even at
                       // l_min (e.g. the tendon is slack there); fiber_length = l_min
                       // (OpenSim's Warning_FiberAtLowerBound)
  kNotConverged,       // iteration limit hit or the bracket collapsed onto a jump of the
                       // residual before the tolerance was met; best iterate returned
};

struct EquilibriumSolution {
  EquilibriumStatus status = EquilibriumStatus::kNotConverged;
  std::string message;
  double fiber_length = 0;    // l [m]
  double fiber_velocity = 0;  // v assumed by the solve [m/s]
  double force_velocity = 1;  // f_V assumed by the solve [-]
  double tendon_force = 0;    // F0·f_SE [N]
  double residual = 0;        // F0·(a f_L f_V + f_PE) cos φ − F0·f_SE [N]
  int iterations = 0;
  bool converged() const { return status == EquilibriumStatus::kConverged; }
};

// Eq. 4 solved for l: F0·(a f_L(l̃) f_V + f_PE(l̃))·cos φ(l) = F0·f_SE(ε(l)),
// ε(l) = (l_mt − l cos φ)/l_s − 1, f_V per options.velocity_assumption.
// Bracket: [l_min, l_slack] where l_slack·cos φ = l_mt − l_s (tendon just slack);
// the residual is >= 0 at l_slack, so a sign change exists iff it is < 0 at
// l_min. Safeguarded Newton (analytic slope at frozen f_V) inside the bracket,
// bisection whenever a Newton step leaves it or does not halve the residual.
// Inputs: activation [-] (clamped to [a_min, 1]), mt_length [m], mt_speed [m/s].
// Never throws for non-convergence (see status); throws NumericalError on a
// non-finite input and InputError if options are invalid.
EquilibriumSolution SolveEquilibriumFiberLength(double activation, double mt_length,
                                                double mt_speed, const ThelenParameters& p,
                                                const EquilibriumOptions& options = {});

// ------------------------------------------------------------ CMC / static optimisation
// Tendon force as an affine function of activation at a frozen fiber state:
//   F(a) = F0·(a·f_L(l̃)·f_V(v̂; a_ref) + f_PE(l̃))·cos φ = offset + slope·a   [N]
// Approximations (docs/muscle.md): (1) the fiber state (l, v) is held fixed
// over the control interval and the muscle is assumed in equilibrium, so the
// along-tendon fiber force is the tendon force; (2) f_V depends on a through
// Thelen's c = 0.25 + 0.75a; it is frozen at a_ref (use the current
// activation), which makes F affine in a; (3) f_V is clamped at >= 0 as in
// OpenSim's calcfvInv, so a fiber shortening faster than c·v_max gives slope 0.
// Valid for a in [a_min, 1]; bounds are the caller's job.
struct MuscleActuation {
  double slope = 0;           // ∂F/∂a = F0·f_L·f_V·cos φ [N]
  double offset = 0;          // F0·f_PE·cos φ [N]
  double force_velocity = 1;  // f_V(v̂; a_ref) after clamping [-]
  double tendon_force = 0;    // F0·f_SE(ε) at (l, l_mt) [N], for checking the equilibrium
  double force(double activation) const { return offset + slope * activation; }
};
// Inputs: reference_activation a_ref [-] (clamped to [a_min, 1]), fiber_length
// [m] (clamped to >= l_min), fiber_velocity [m/s], mt_length [m].
MuscleActuation ActuationAtState(double reference_activation, double fiber_length,
                                 double fiber_velocity, double mt_length,
                                 const ThelenParameters& p);

}  // namespace msk
