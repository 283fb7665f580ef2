#include "pipeline/model/coordinate_function.h"

#include <cmath>

namespace msk {

CoordinateFunction::CoordinateFunction(const CoordinateFunctionSpec& spec)
    : type_(spec.type), x_(spec.x), y_(spec.y), rounding_(spec.knot_rounding) {
  if (type_ == CoordinateFunctionType::kSimmSpline) spline_ = SimmSpline(x_, y_);
}

int CoordinateFunction::Segment(double q) const {
  const int last = static_cast<int>(x_.size()) - 2;
  int i = 0;
  while (i < last && q >= x_[i + 1]) ++i;
  return i;
}

int CoordinateFunction::RoundedKnot(double q) const {
  if (rounding_ <= 0) return -1;
  for (size_t i = 1; i + 1 < x_.size(); ++i)
    if (std::abs(q - x_[i]) < rounding_) return static_cast<int>(i);
  return -1;
}

double CoordinateFunction::Value(double q) const {
  if (type_ == CoordinateFunctionType::kSimmSpline) return spline_.Value(q);
  const int k = RoundedKnot(q);
  if (k >= 0) {
    const double s1 = Slope(k - 1), s2 = Slope(k), e = q - x_[k] + rounding_;
    return y_[k] + s1 * (q - x_[k]) + (s2 - s1) * e * e / (4 * rounding_);
  }
  const int i = Segment(q);
  return y_[i] + (q - x_[i]) * Slope(i);
}

double CoordinateFunction::Derivative(double q) const {
  if (type_ == CoordinateFunctionType::kSimmSpline) return spline_.Derivative(q);
  const int k = RoundedKnot(q);
  if (k >= 0) {
    const double s1 = Slope(k - 1), s2 = Slope(k);
    return s1 + (s2 - s1) * (q - x_[k] + rounding_) / (2 * rounding_);
  }
  return Slope(Segment(q));
}

}  // namespace msk
