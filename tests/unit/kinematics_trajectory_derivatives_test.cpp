#include "pipeline/kinematics/trajectory_derivatives.h"

#include <gtest/gtest.h>

#include <cmath>

namespace msk {
namespace {

TEST(TrajectoryDerivatives, ExactForQuadraticVelocityAndCubicAcceleration) {
  const int n = 11;
  const double h = 0.01;
  Eigen::MatrixXd quad(n, 1), cubic(n, 1);
  for (int k = 0; k < n; ++k) {
    const double t = k * h;
    quad(k, 0) = 1 + 2 * t - 3 * t * t;
    cubic(k, 0) = 0.5 - t + 4 * t * t * t;
  }
  Eigen::MatrixXd v, a;
  DifferentiateSamples(quad, h, &v, &a);
  for (int k = 0; k < n; ++k) {
    EXPECT_NEAR(v(k, 0), 2 - 6 * k * h, 1e-11) << k;
    EXPECT_NEAR(a(k, 0), -6, 1e-8) << k;
  }
  DifferentiateSamples(cubic, h, &v, &a);
  for (int k = 0; k < n; ++k) EXPECT_NEAR(a(k, 0), 24 * k * h, 1e-7) << k;
}

TEST(TrajectoryDerivatives, SecondOrderConvergenceOnASine) {
  auto max_errors = [](double h) {
    const int n = static_cast<int>(std::round(1.0 / h)) + 1;
    Eigen::MatrixXd q(n, 2);
    for (int k = 0; k < n; ++k) {
      q(k, 0) = std::sin(3 * k * h);
      q(k, 1) = std::cos(2 * k * h);
    }
    Eigen::MatrixXd v, a;
    DifferentiateSamples(q, h, &v, &a);
    double ev = 0, ea = 0;
    for (int k = 0; k < n; ++k) {
      const double t = k * h;
      ev = std::max(ev, std::abs(v(k, 0) - 3 * std::cos(3 * t)));
      ea = std::max(ea, std::abs(a(k, 0) + 9 * std::sin(3 * t)));
      ea = std::max(ea, std::abs(a(k, 1) + 4 * std::cos(2 * t)));
    }
    return std::make_pair(ev, ea);
  };
  const auto coarse = max_errors(0.01), fine = max_errors(0.005);
  EXPECT_NEAR(coarse.first / fine.first, 4.0, 0.4);
  EXPECT_NEAR(coarse.second / fine.second, 4.0, 0.4);
  EXPECT_LT(fine.second, 5e-3);
}

}  // namespace
}  // namespace msk
