// Definition of HPassFixed<L> (nnmf_h_pass.h), included only by the translation units that
// instantiate it.
#pragma once

#include "pipeline/synergy/nnmf_h_pass.h"

#include <algorithm>

namespace msk {
namespace nnmf_detail {

template <int L>
void HPassFixed(const Eigen::MatrixXd& A, const Eigen::MatrixXd& W, const Eigen::VectorXd& scale,
                const Eigen::MatrixXd& Htin, const Extrapolation& ex, HKernel kernel, int sweeps,
                Eigen::MatrixXd* Htout, Stats* stats) {
  using Eigen::Index;
  using Eigen::VectorXd;
  constexpr Index kBlock = 256;  // 16×256 doubles of A = 32 KiB: stays in L1/L2
  const Index m = A.rows(), n = A.cols(), l = W.cols();
  using Square = Eigen::Matrix<double, L, L>;
  using Panel = Eigen::Matrix<double, Eigen::Dynamic, L>;
  const Square G = W.transpose() * W;
  Eigen::Matrix<double, L, 1> inv_diag(l);
  for (Index k = 0; k < l; ++k) inv_diag[k] = G(k, k) > 0.0 ? 1.0 / G(k, k) : 0.0;
  const Panel Wf = W;
  const Index block = std::min(kBlock, n);
  Panel bt(block, l), t(block, l), d(block, l);
  // Column factors of the extrapolated start: (1 + β)·scale and β·prev_scale.
  VectorXd now = scale, before = VectorXd::Zero(l);
  if (ex.beta > 0.0) {
    now = (1.0 + ex.beta) * scale;
    before = ex.beta * *ex.prev_scale;
  }
  Panel aht = Panel::Zero(m, l);
  Square hht = Square::Zero(l, l);
  Htout->resize(n, l);
  for (Index j0 = 0; j0 < n; j0 += block) {
    const Index b = std::min(block, n - j0);
    const auto a_block = A.middleCols(j0, b);
    auto B = bt.topRows(b);
    auto T = t.topRows(b);
    B.noalias() = a_block.transpose() * Wf;
    if (ex.beta > 0.0) {
      // max(0, H + β(H − H_prev)) in one sweep over the block.
      T = (Htin.middleRows(j0, b) * now.asDiagonal() - ex.Ht_prev->middleRows(j0, b) * before.asDiagonal())
              .cwiseMax(0.0);
    } else {
      T = Htin.middleRows(j0, b) * scale.asDiagonal();
    }
    if (kernel == HKernel::kHals) {
      for (int s = 0; s < sweeps; ++s) {
        for (Index k = 0; k < l; ++k) {
          if (inv_diag[k] == 0.0) continue;  // zero column of W: H_k does not matter
          // Row j of the block only reads row j of T, so updating column k in
          // place while the lazy product reads T is the Gauss–Seidel step.
          T.col(k) = (T.col(k) - (T.lazyProduct(G.col(k)) - B.col(k)) * inv_diag[k]).cwiseMax(0.0);
        }
      }
    } else {
      auto D = d.topRows(b);
      D.noalias() = T * G;
      // Where (GH)_kj = 0 the entry (or W's column) is zero and stays as it is.
      T = (D.array() > 0.0).select(T.array() * B.array() / D.array(), T.array());
    }
    Htout->middleRows(j0, b) = T;
    aht.noalias() += a_block * T;
    hht.noalias() += T.transpose() * T;
  }
  stats->AHt = aht;
  stats->HHt = hht;
}


}  // namespace nnmf_detail
}  // namespace msk
