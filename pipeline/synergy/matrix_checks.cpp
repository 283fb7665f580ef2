#include "pipeline/synergy/matrix_checks.h"

#include "pipeline/core/error.h"

#include <cmath>
#include <sstream>

namespace msk {
namespace {

std::string Entry(const std::string& name, Eigen::Index i, Eigen::Index j) {
  return name + "(" + std::to_string(i) + "," + std::to_string(j) + ")";
}

std::string Number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

void CheckNotEmpty(const Eigen::Ref<const Eigen::MatrixXd>& A, const std::string& name) {
  if (A.rows() == 0 || A.cols() == 0) {
    throw InputError("", name,
                     "expected a non-empty matrix, got " + std::to_string(A.rows()) + "x" +
                         std::to_string(A.cols()));
  }
}

}  // namespace

void CheckFiniteMatrix(const Eigen::Ref<const Eigen::MatrixXd>& A, const std::string& name) {
  CheckNotEmpty(A, name);
  if (std::isfinite(A.sum())) return;
  // Column-major scan so the first bad entry reported is the first in memory order.
  for (Eigen::Index j = 0; j < A.cols(); ++j) {
    for (Eigen::Index i = 0; i < A.rows(); ++i) {
      if (!std::isfinite(A(i, j))) {
        throw InputError("", Entry(name, i, j), "expected a finite value, got " + Number(A(i, j)));
      }
    }
  }
}

void CheckNonNegativeMatrix(const Eigen::Ref<const Eigen::MatrixXd>& A, const std::string& name) {
  CheckNotEmpty(A, name);
  // Fast vectorised test first: a finite sum rules out NaN and ±Inf, then the
  // minimum decides the sign. The entry is located only on failure (and a sum
  // that overflowed with all entries valid falls through the scan below).
  if (std::isfinite(A.sum()) && A.minCoeff() >= 0.0) return;
  for (Eigen::Index j = 0; j < A.cols(); ++j) {
    for (Eigen::Index i = 0; i < A.rows(); ++i) {
      const double v = A(i, j);
      if (!std::isfinite(v) || v < 0.0) {
        throw InputError("", Entry(name, i, j),
                         "expected a finite value >= 0, got " + Number(v));
      }
    }
  }
}

}  // namespace msk
