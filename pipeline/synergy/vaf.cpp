#include "pipeline/synergy/vaf.h"

#include "pipeline/core/error.h"

#include <algorithm>
#include <limits>
#include <string>

namespace msk {
namespace {

std::string Dims(const Eigen::Ref<const Eigen::MatrixXd>& M) {
  return std::to_string(M.rows()) + "x" + std::to_string(M.cols());
}

void CheckDims(const Eigen::Ref<const Eigen::MatrixXd>& A,
               const Eigen::Ref<const Eigen::MatrixXd>& W,
               const Eigen::Ref<const Eigen::MatrixXd>& H) {
  if (W.rows() != A.rows()) {
    throw InputError("", "W", "expected " + std::to_string(A.rows()) + " rows (as A), got " + Dims(W));
  }
  if (H.cols() != A.cols() || H.rows() != W.cols()) {
    throw InputError("", "H",
                     "expected " + std::to_string(W.cols()) + "x" + std::to_string(A.cols()) +
                         " (W's columns x A's columns), got " + Dims(H));
  }
}

// Residual energy per row, accumulated over blocks of columns so no m×n
// temporary is formed and each block's product runs as one small GEMM.
Eigen::VectorXd RowResiduals(const Eigen::Ref<const Eigen::MatrixXd>& A,
                             const Eigen::Ref<const Eigen::MatrixXd>& W,
                             const Eigen::Ref<const Eigen::MatrixXd>& H) {
  constexpr Eigen::Index kBlock = 1024;
  Eigen::VectorXd acc = Eigen::VectorXd::Zero(A.rows());
  Eigen::MatrixXd r(A.rows(), std::min(kBlock, A.cols()));
  for (Eigen::Index j = 0; j < A.cols(); j += kBlock) {
    const Eigen::Index b = std::min(kBlock, A.cols() - j);
    r.leftCols(b).noalias() = W * H.middleCols(j, b);
    r.leftCols(b) -= A.middleCols(j, b);
    // Column by column: contiguous and vectorised (a rowwise reduction of a
    // column-major matrix strides through memory).
    for (Eigen::Index c = 0; c < b; ++c) acc += r.col(c).cwiseAbs2();
  }
  return acc;
}

}  // namespace

double ResidualSquaredNorm(const Eigen::Ref<const Eigen::MatrixXd>& A,
                           const Eigen::Ref<const Eigen::MatrixXd>& W,
                           const Eigen::Ref<const Eigen::MatrixXd>& H) {
  CheckDims(A, W, H);
  return RowResiduals(A, W, H).sum();
}

double Vaf(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& W,
           const Eigen::Ref<const Eigen::MatrixXd>& H) {
  CheckDims(A, W, H);
  const double total = A.squaredNorm();
  if (!(total > 0.0)) throw InputError("", "A", "VAF of an all-zero matrix is undefined");
  return 1.0 - RowResiduals(A, W, H).sum() / total;
}

Eigen::VectorXd RowResidualSquaredNorms(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                        const Eigen::Ref<const Eigen::MatrixXd>& W,
                                        const Eigen::Ref<const Eigen::MatrixXd>& H) {
  CheckDims(A, W, H);
  return RowResiduals(A, W, H);
}

Eigen::VectorXd VafPerRowFromResiduals(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                       const Eigen::VectorXd& row_residuals) {
  if (row_residuals.size() != A.rows()) {
    throw InputError("", "row_residuals", "expected one value per row of A");
  }
  Eigen::VectorXd energy = Eigen::VectorXd::Zero(A.rows());
  for (Eigen::Index j = 0; j < A.cols(); ++j) energy += A.col(j).cwiseAbs2();
  Eigen::VectorXd vaf(A.rows());
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    vaf[i] = energy[i] > 0.0 ? 1.0 - row_residuals[i] / energy[i]
                             : std::numeric_limits<double>::quiet_NaN();
  }
  return vaf;
}

Eigen::VectorXd VafPerRow(const Eigen::Ref<const Eigen::MatrixXd>& A,
                          const Eigen::Ref<const Eigen::MatrixXd>& W,
                          const Eigen::Ref<const Eigen::MatrixXd>& H) {
  CheckDims(A, W, H);
  return VafPerRowFromResiduals(A, RowResiduals(A, W, H));
}

}  // namespace msk
