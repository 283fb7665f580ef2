// OpenSim's SimmSpline: the Forsythe–Malcolm–Moler cubic interpolating spline
// with divided-difference end conditions (for 3 knots it is the parabola
// through them; for 2 the line). Outside [x_0, x_{n−1}] it continues linearly
// with the end slope (C¹), as OpenSim does. Used for the wrist coupling
// wrist_hand_r1 = g(deviation) of the source model (docs/model.md).
#pragma once

#include <vector>

namespace msk {

class SimmSpline {
 public:
  SimmSpline() = default;
  // x strictly increasing, same size as y, at least 2 knots (else InputError).
  SimmSpline(std::vector<double> x, std::vector<double> y);
  double Value(double x) const;       // g(x)
  double Derivative(double x) const;  // g'(x)
  double SecondDerivative(double x) const;  // g''(x) (0 outside the knots)

 private:
  int Interval(double x) const;
  std::vector<double> x_, y_, b_, c_, d_;
};

}  // namespace msk
