#include "pipeline/model/simm_spline.h"

#include "pipeline/core/error.h"

namespace msk {

SimmSpline::SimmSpline(std::vector<double> x, std::vector<double> y) : x_(std::move(x)), y_(std::move(y)) {
  const int n = static_cast<int>(x_.size());
  if (n < 2 || y_.size() != x_.size()) throw InputError("SimmSpline: need >= 2 knots and as many y as x");
  for (int i = 1; i < n; ++i)
    if (!(x_[i] > x_[i - 1])) throw InputError("SimmSpline: knots must be strictly increasing");
  b_.assign(n, 0.0);
  c_.assign(n, 0.0);
  d_.assign(n, 0.0);
  if (n == 2) {
    b_[0] = b_[1] = (y_[1] - y_[0]) / (x_[1] - x_[0]);
    return;
  }
  const int nm1 = n - 1, nm2 = n - 2;
  // Tridiagonal system: b diagonal, d off-diagonal, c right-hand side.
  d_[0] = x_[1] - x_[0];
  c_[1] = (y_[1] - y_[0]) / d_[0];
  for (int i = 1; i < nm1; ++i) {
    d_[i] = x_[i + 1] - x_[i];
    b_[i] = 2.0 * (d_[i - 1] + d_[i]);
    c_[i + 1] = (y_[i + 1] - y_[i]) / d_[i];
    c_[i] = c_[i + 1] - c_[i];
  }
  // End conditions: third derivatives at the ends from divided differences.
  b_[0] = -d_[0];
  b_[nm1] = -d_[nm2];
  c_[0] = c_[nm1] = 0.0;
  if (n > 3) {
    c_[0] = c_[2] / (x_[3] - x_[1]) - c_[1] / (x_[2] - x_[0]);
    c_[nm1] = c_[nm2] / (x_[nm1] - x_[n - 3]) - c_[n - 3] / (x_[nm2] - x_[n - 4]);
    c_[0] = c_[0] * d_[0] * d_[0] / (x_[3] - x_[0]);
    c_[nm1] = -c_[nm1] * d_[nm2] * d_[nm2] / (x_[nm1] - x_[n - 4]);
  }
  for (int i = 1; i < n; ++i) {
    const double t = d_[i - 1] / b_[i - 1];
    b_[i] -= t * d_[i - 1];
    c_[i] -= t * c_[i - 1];
  }
  c_[nm1] /= b_[nm1];
  for (int j = 0; j < nm1; ++j) {
    const int i = nm2 - j;
    c_[i] = (c_[i] - d_[i] * c_[i + 1]) / b_[i];
  }
  b_[nm1] = (y_[nm1] - y_[nm2]) / d_[nm2] + d_[nm2] * (c_[nm2] + 2.0 * c_[nm1]);
  for (int i = 0; i < nm1; ++i) {
    b_[i] = (y_[i + 1] - y_[i]) / d_[i] - d_[i] * (c_[i + 1] + 2.0 * c_[i]);
    d_[i] = (c_[i + 1] - c_[i]) / d_[i];
    c_[i] = 3.0 * c_[i];
  }
  c_[nm1] = 3.0 * c_[nm1];
  d_[nm1] = d_[nm2];
}

int SimmSpline::Interval(double x) const {
  const int n = static_cast<int>(x_.size());
  int i = 0;
  while (i < n - 2 && x > x_[i + 1]) ++i;
  return i;
}

double SimmSpline::Value(double x) const {
  MSK_DEMAND(!x_.empty(), "SimmSpline used before construction");
  if (x < x_.front()) return y_.front() + b_.front() * (x - x_.front());
  if (x > x_.back()) return y_.back() + b_.back() * (x - x_.back());
  const int i = Interval(x);
  const double h = x - x_[i];
  return y_[i] + h * (b_[i] + h * (c_[i] + h * d_[i]));
}

double SimmSpline::Derivative(double x) const {
  MSK_DEMAND(!x_.empty(), "SimmSpline used before construction");
  if (x < x_.front()) return b_.front();
  if (x > x_.back()) return b_.back();
  const int i = Interval(x);
  const double h = x - x_[i];
  return b_[i] + h * (2.0 * c_[i] + 3.0 * h * d_[i]);
}

double SimmSpline::SecondDerivative(double x) const {
  MSK_DEMAND(!x_.empty(), "SimmSpline used before construction");
  if (x < x_.front() || x > x_.back()) return 0.0;
  const int i = Interval(x);
  return 2.0 * c_[i] + 6.0 * (x - x_[i]) * d_[i];
}

}  // namespace msk
