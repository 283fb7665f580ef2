// A coordinate function of a moving path point (the source's MovingPathPoint,
// docs/model.md §4): the point's x, y and z in its body are each a function
// of one coordinate q, either OpenSim's SimmSpline (simm_spline.h) or its
// PiecewiseLinearFunction:
//   f(q) = y_i + (q − x_i)·(y_{i+1} − y_i)/(x_{i+1} − x_i),  x_i ≤ q < x_{i+1},
// continued outside the knots with the end segments' slopes. A piecewise-
// linear f is C⁰ only: at an inner knot its derivative, and so the path's
// moment arm about q, would step (BIClong's y at pro_sup = 0: 1.1–1.3 mm).
// With a knot rounding δ > 0 each inner knot is rounded by the parabola that
// is tangent to both chords at x_i ∓ δ (C¹; it leaves the chords by at most
// |s₂ − s₁|·δ/4, s the chords' slopes):
//   f(q) = y_i + s₁(q − x_i) + (s₂ − s₁)(q − x_i + δ)²/(4δ),  |q − x_i| ≤ δ.
#pragma once

#include <vector>

#include "pipeline/model/model_spec.h"
#include "pipeline/model/simm_spline.h"

namespace msk {

class CoordinateFunction {
 public:
  CoordinateFunction() = default;
  // Knots as CoordinateFunctionSpec says (validated by LoadModelSpec).
  explicit CoordinateFunction(const CoordinateFunctionSpec& spec);
  double Value(double q) const;       // [m]
  double Derivative(double q) const;  // [m/rad]

 private:
  int Segment(double q) const;  // piecewise linear: i with x_i ≤ q < x_{i+1}, clamped to the end segments
  double Slope(int i) const { return (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]); }
  int RoundedKnot(double q) const;  // inner knot i with |q − x_i| < δ, or −1
  CoordinateFunctionType type_ = CoordinateFunctionType::kPiecewiseLinear;
  std::vector<double> x_, y_;
  double rounding_ = 0;  // δ [rad]
  SimmSpline spline_;
};

}  // namespace msk
