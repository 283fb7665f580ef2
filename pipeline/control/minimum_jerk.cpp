#include "pipeline/control/minimum_jerk.h"

#include <algorithm>
#include <iterator>
#include <utility>

#include "pipeline/core/error.h"

namespace msk {

ProfileSample MinimumJerkBlend(double sigma) {
  ProfileSample s;
  if (sigma <= 0) return s;  // at rest at the start
  if (sigma >= 1) {
    s.position = 1;
    return s;
  }
  const double s2 = sigma * sigma, s3 = s2 * sigma;
  const double one_minus = 1 - sigma;
  s.position = s3 * (10 + sigma * (-15 + 6 * sigma));
  s.velocity = 30 * s2 * one_minus * one_minus;
  s.acceleration = 60 * sigma * one_minus * (1 - 2 * sigma);
  return s;
}

ProfileSample MinimumJerk(double start, double end, double duration, double t) {
  MSK_DEMAND(duration > 0, "minimum-jerk segment needs a positive duration");
  const ProfileSample b = MinimumJerkBlend(t / duration);
  const double delta = end - start;
  ProfileSample out;
  out.position = start + delta * b.position;
  out.velocity = delta * b.velocity / duration;
  out.acceleration = delta * b.acceleration / (duration * duration);
  return out;
}

RestToRestPath::RestToRestPath(std::vector<double> waypoints, std::vector<double> durations)
    : waypoints_(std::move(waypoints)), durations_(std::move(durations)) {
  MSK_DEMAND(!durations_.empty() && waypoints_.size() == durations_.size() + 1,
             "a rest-to-rest path needs n+1 way-points for n segments");
  double t = 0;
  for (double d : durations_) {
    MSK_DEMAND(d > 0, "segment durations must be positive");
    starts_.push_back(t);
    t += d;
  }
  total_duration_ = t;
}

ProfileSample RestToRestPath::Evaluate(double t) const {
  if (t <= 0) return ProfileSample{waypoints_.front(), 0, 0};
  if (t >= total_duration_) return ProfileSample{waypoints_.back(), 0, 0};
  // Last segment whose start is <= t.
  const auto it = std::upper_bound(starts_.begin(), starts_.end(), t);
  const size_t i = static_cast<size_t>(std::distance(starts_.begin(), it)) - 1;
  return MinimumJerk(waypoints_[i], waypoints_[i + 1], durations_[i], t - starts_[i]);
}

BasicProfile ParseBasicProfile(const std::string& name, const std::string& file,
                               const std::string& field) {
  if (name == "swing") return BasicProfile::kSwing;
  if (name == "out_and_back") return BasicProfile::kOutAndBack;
  if (name == "double_out_and_back") return BasicProfile::kDoubleOutAndBack;
  throw InputError(file, field,
                   "expected \"swing\", \"out_and_back\" or \"double_out_and_back\", got \"" +
                       name + "\"");
}

std::string BasicProfileName(BasicProfile profile) {
  switch (profile) {
    case BasicProfile::kSwing: return "swing";
    case BasicProfile::kOutAndBack: return "out_and_back";
    case BasicProfile::kDoubleOutAndBack: return "double_out_and_back";
  }
  return "unknown";
}

RestToRestPath MakeBasicProfile(BasicProfile profile, double amplitude, double duration) {
  MSK_DEMAND(amplitude > 0 && duration > 0, "basic profile needs amplitude > 0 and duration > 0");
  const double a = amplitude, t = duration;
  switch (profile) {
    case BasicProfile::kSwing:
      return RestToRestPath({0, a, -a, 0}, {t / 4, t / 2, t / 4});
    case BasicProfile::kOutAndBack:
      return RestToRestPath({0, a, 0}, {t / 2, t / 2});
    case BasicProfile::kDoubleOutAndBack:
      return RestToRestPath({0, a, 0, -a, 0}, {t / 4, t / 4, t / 4, t / 4});
  }
  MSK_DEMAND(false, "unknown basic profile");
  return RestToRestPath({0, 0}, {1});
}

}  // namespace msk
