// The H update of the NNMF solver (internal to the synergy room): one pass over A that
// updates every column of H given W and returns the statistics the W update needs.
// HPassFixed<L> is compiled in three translation units of its own (nnmf_h_pass*.cpp), for
// build time only: GCC's time for Eigen's fixed-size instantiations grows faster than
// their number when they share one unit (docs/benchmarks.md §6).
#pragma once

#include <Eigen/Core>

namespace msk {
namespace nnmf_detail {

enum class HKernel { kMultiplicative, kHals };

// Statistics of H that every W update and f need: AHt = A Hᵀ (m×l), HHt = H Hᵀ (l×l).
struct Stats {
  Eigen::MatrixXd AHt, HHt;
};

// Start of an H update extrapolated from the previous iterate:
// H_start = max(0, H + β(H − H_prev)), with H_true = Ht·diag(scale) as below.
struct Extrapolation {
  double beta = 0.0;                            // 0: start from H itself
  const Eigen::MatrixXd* Ht_prev = nullptr;     // n×l
  const Eigen::VectorXd* prev_scale = nullptr;  // l
};

// One pass over A, block by block of columns: updates every column h_j of H
// given W (independent l-dimensional problems), writing the updated H and its
// statistics. H is held transposed (Ht = Hᵀ, n×l), so row k of H is a
// contiguous column of Ht and every update below is a vector operation over
// the block's columns (no serial dependency chain per column).
// H_true = Htin·diag(scale) (pending row scaling, see RescaleRows).
//   kHals: `sweeps` Gauss–Seidel sweeps over k of exact coordinate minimisation
//          H_k ← max(0, H_k − (G_k·H − B_k)/G_kk),  B = WᵀA, G = WᵀW
//          (row-wise HALS restricted to the block: the rows only couple within
//          a column, so blockwise and whole-matrix HALS are the same update);
//   kMultiplicative: H ← H ⊙ B ⊘ (G H)  (Eq. 25).
// Each block of A is read once from memory and reused from cache for AHᵀ.
// L is the rank at compile time (fixed-size Eigen types) or Eigen::Dynamic.
// The block size is a constant, so results do not depend on the machine.
void HPass(const Eigen::MatrixXd& A, const Eigen::MatrixXd& W, const Eigen::VectorXd& scale,
           const Eigen::MatrixXd& Htin, const Extrapolation& ex, HKernel kernel, int sweeps,
           Eigen::MatrixXd* Htout, Stats* stats);

// HPass at rank L (fixed-size Eigen types; Eigen::Dynamic: any rank). Defined in
// nnmf_h_pass_impl.h, instantiated for L = 2…8 and Dynamic.
template <int L>
void HPassFixed(const Eigen::MatrixXd& A, const Eigen::MatrixXd& W, const Eigen::VectorXd& scale,
                const Eigen::MatrixXd& Htin, const Extrapolation& ex, HKernel kernel, int sweeps,
                Eigen::MatrixXd* Htout, Stats* stats);
// HPassFixed<L>'s signature, for its explicit instantiations: declared here for L = 2…8,
// defined in nnmf_h_pass_rank2_4.cpp and nnmf_h_pass_rank5_8.cpp (Dynamic in nnmf_h_pass.cpp).
#define MSK_NNMF_H_PASS_FIXED(L)                                                                \
  void HPassFixed<L>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::VectorXd&,    \
                     const Eigen::MatrixXd&, const Extrapolation&, HKernel, int, Eigen::MatrixXd*, \
                     Stats*)
extern template MSK_NNMF_H_PASS_FIXED(2);
extern template MSK_NNMF_H_PASS_FIXED(3);
extern template MSK_NNMF_H_PASS_FIXED(4);
extern template MSK_NNMF_H_PASS_FIXED(5);
extern template MSK_NNMF_H_PASS_FIXED(6);
extern template MSK_NNMF_H_PASS_FIXED(7);
extern template MSK_NNMF_H_PASS_FIXED(8);

}  // namespace nnmf_detail
}  // namespace msk
