// HPass: the rank dispatch, and HPassFixed at Eigen::Dynamic (rank 1 and above 8).
#include "pipeline/synergy/nnmf_h_pass.h"

#include "pipeline/synergy/nnmf_h_pass_impl.h"

namespace msk {
namespace nnmf_detail {

void HPass(const Eigen::MatrixXd& A, const Eigen::MatrixXd& W, const Eigen::VectorXd& scale,
           const Eigen::MatrixXd& Htin, const Extrapolation& ex, HKernel kernel, int sweeps,
           Eigen::MatrixXd* Htout, Stats* stats) {
  switch (W.cols()) {
    case 2: return HPassFixed<2>(A, W, scale, Htin, ex, kernel, sweeps, Htout, stats);
    case 3: return HPassFixed<3>(A, W, scale, Htin, ex, kernel, sweeps, Htout, stats);
    case 4: return HPassFixed<4>(A, W, scale, Htin, ex, kernel, sweeps, Htout, stats);
    case 5: return HPassFixed<5>(A, W, scale, Htin, ex, kernel, sweeps, Htout, stats);
    case 6: return HPassFixed<6>(A, W, scale, Htin, ex, kernel, sweeps, Htout, stats);
    case 7: return HPassFixed<7>(A, W, scale, Htin, ex, kernel, sweeps, Htout, stats);
    case 8: return HPassFixed<8>(A, W, scale, Htin, ex, kernel, sweeps, Htout, stats);
    // Rank 1 goes the dynamic way: GCC mis-diagnoses Eigen's 1×1 fixed-size
    // products (-Warray-bounds), and rank 1 is no hot path.
    default: return HPassFixed<Eigen::Dynamic>(A, W, scale, Htin, ex, kernel, sweeps, Htout, stats);
  }
}

template MSK_NNMF_H_PASS_FIXED(Eigen::Dynamic);

}  // namespace nnmf_detail
}  // namespace msk
