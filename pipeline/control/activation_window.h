// Activation after one CMC window: how a constant excitation u over [t, t+T] maps to the
// activation a(t+T), in closed form (docs/method.md Eq. 1–2).
//
// Eq. 1–2: ȧ = (u − a)/τ,  τ = τ_act(0.5 + 1.5a) if u > a,  τ_deact/(0.5 + 1.5a) otherwise.
// With u constant, a(t) moves monotonically from a₀ towards u and never crosses it, so one
// branch holds for the whole window and the ODE separates. Writing Δ = |u − a₀| and
// r = |u − a₁|/Δ ∈ (0, 1], s = −ln r:
//   activation   (u ≥ a₀):  ∫ τ_act(0.5 + 1.5a)/(u − a) da = T
//                 ⇔ f(s) = (0.5 + 1.5u)·s − 1.5Δ(1 − e^{−s}) − T/τ_act = 0,   a₁ = u − Δe^{−s}
//   deactivation (u < a₀):  ∫ (0.5 + 1.5a)⁻¹(u − a)⁻¹ τ_deact da = T
//                 ⇔ g(s) = s + ln[(0.5 + 1.5a₁)/(0.5 + 1.5a₀)] − (0.5 + 1.5u)·T/τ_deact = 0,
//                   a₁ = u + Δe^{−s}
// f and g are convex and increasing in s, negative at s = 0 and have closed-form upper
// bounds on the root, so Newton from that bound converges monotonically (to 1e-15 in a
// handful of steps). ∂a₁/∂u follows from the implicit-function theorem. As Δ → 0 both reduce
// to the linear first-order response a₁ = u − (u − a₀)e^{−T/τ(a₀)}.
// T = +∞ gives the steady state a₁ = u (∂a₁/∂u = 1).
//
// Clamping, as thelen_muscle.h ActivationDerivative (OpenSim 4): a₀ and u are clamped to
// [a_min, 1] before use, so the map is the exact solution of the plant's own ODE. With
// `clamp_excitation = false` u is not clamped (the same formulas, continued smoothly to any
// u > −1/3): the static optimisation's subproblems use that so that their free excitations
// see no kink at a_min or 1 (the box [u_min, u_max] ⊂ [a_min, 1] is enforced outside).
// The map is continuous in u with a kink at u = a₀ (the two branches' time constants differ),
// where the activation-side slope is returned.
// Units: u, a [-]; T, τ [s].
#pragma once

namespace msk {

struct ActivationDynamics {
  double activation_time_constant = 0.015;    // τ_act [s]
  double deactivation_time_constant = 0.050;  // τ_deact [s]
  double minimum_activation = 0.01;           // a_min [-]
  // Throws InputError naming the field (τ's > 0, 0 ≤ a_min < 1).
  void validate() const;
};

struct WindowActivation {
  double activation = 0;  // a(t+T) [-]
  double slope = 0;       // ∂a(t+T)/∂u [-]
};

// a(t+T) for excitation u held over a window of T ≥ 0 s (T = +∞ → steady state) from a₀.
WindowActivation ActivationAfterWindow(double excitation, double activation, double horizon,
                                       const ActivationDynamics& dynamics,
                                       bool clamp_excitation = true);

// The inverse map: the excitation u ∈ [u_lo, u_hi] that, held over T (finite, > 0), takes
// the activation from a₀ to `target` (T = +∞: u = target). a(t+T; u) is continuous and
// strictly increasing in u (unclamped form), so u is found by Newton steps safeguarded by
// bisection, to |a(t+T; u) − target| ≤ 1e-14. A target outside [a(u_lo), a(u_hi)] returns
// the nearer bound. a₀ = target gives u = a₀ exactly.
double ExcitationForActivation(double target, double activation, double horizon,
                               const ActivationDynamics& dynamics, double u_lo, double u_hi);

}  // namespace msk
