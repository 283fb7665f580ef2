// Minimum-jerk profiles (docs/method.md Eq. 13–14) and rest-to-rest chains of them.
//
// One segment from θI to θF in t_F seconds (Eq. 13–14):
//   θd(t) = θI + (θF − θI)·s(σ),  s(σ) = 10σ³ − 15σ⁴ + 6σ⁵,  σ = t / t_F ∈ [0, 1]
//   θ̇d(t) = (θF − θI)·s'(σ)/t_F,   s'(σ) = 30σ²(1 − σ)²
//   θ̈d(t) = (θF − θI)·s''(σ)/t_F², s''(σ) = 60σ(1 − σ)(1 − 2σ)
// s minimises ∫ jerk² among all paths with zero velocity and acceleration at both ends,
// so a chain of such segments through way-points is C² (position, velocity, acceleration
// continuous; jerk jumps at the way-points).
//
// The basic movements of docs/method.md §3 ("a rotation with a minimum-jerk profile that accelerates
// in both directions") use `BasicProfile::kSwing`: 0 → +A → −A → 0 with segment durations
// T/4, T/2, T/4. Every segment then has the same peak speed 7.5·A/T (s'max = 1.875), the
// peg swings to both sides of the start pose by A, and the acceleration takes both signs
// twice, so both synergy directions (+θ, −θ) are exercised symmetrically.
// `kOutAndBack` (0 → +A → 0, halves) and `kDoubleOutAndBack` (0 → +A → 0 → −A → 0, quarters)
// are kept for experiments that prefer them.
//
// Units: whatever the way-points are in (rad for the basic movements); time in s.
#pragma once

#include <string>
#include <vector>

namespace msk {

// Position, velocity and acceleration of a profile at one instant.
struct ProfileSample {
  double position = 0;      // [unit]
  double velocity = 0;      // [unit/s]
  double acceleration = 0;  // [unit/s²]
};

// s(σ), s'(σ), s''(σ) of Eq. 13 for σ clamped to [0, 1] (derivatives are 0 outside).
ProfileSample MinimumJerkBlend(double sigma);

// One rest-to-rest segment (Eq. 13–14); t is clamped to [0, duration] (rest before and after).
// duration > 0 [s].
ProfileSample MinimumJerk(double start, double end, double duration, double t);

// A chain of minimum-jerk segments through way-points, at rest at every way-point.
class RestToRestPath {
 public:
  // waypoints.size() == durations.size() + 1, every duration > 0 (MSK_DEMAND).
  RestToRestPath(std::vector<double> waypoints, std::vector<double> durations);

  double duration() const { return total_duration_; }
  // Sample at t [s]; before 0 and after duration() the path rests at its end points.
  ProfileSample Evaluate(double t) const;

 private:
  std::vector<double> waypoints_;
  std::vector<double> durations_;
  std::vector<double> starts_;  // start time of each segment
  double total_duration_ = 0;
};

enum class BasicProfile {
  kSwing,             // 0 → +A → −A → 0, durations T/4, T/2, T/4 (default)
  kOutAndBack,        // 0 → +A → 0, durations T/2, T/2
  kDoubleOutAndBack,  // 0 → +A → 0 → −A → 0, durations T/4 each
};

// Parses "swing" | "out_and_back" | "double_out_and_back"; anything else → InputError
// naming `file` and `field`.
BasicProfile ParseBasicProfile(const std::string& name, const std::string& file,
                               const std::string& field);
std::string BasicProfileName(BasicProfile profile);

// The basic-movement offset profile θ(t) − θ(0) of amplitude A (> 0) and duration T (> 0).
RestToRestPath MakeBasicProfile(BasicProfile profile, double amplitude, double duration);

}  // namespace msk
