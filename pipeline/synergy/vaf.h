// Uncentered variance accounted for (VAF) of a factorisation A ≈ W H.
//
//   VAF   = 1 − ‖A − WH‖²_F / ‖A‖²_F                       (global)
//   VAF_i = 1 − ‖A_i − W_i H‖²₂ / ‖A_i‖²₂                  (row i = muscle i)
// "Uncentered": the row means are not removed (the usual convention in
// muscle-synergy work, and what makes VAF comparable with ‖A − WH‖²_F, Eq. 19).
// Dimensionless; 1 is a perfect fit, it can be negative for a bad one.
//   A: m×n, W: m×l, H: l×n (any values; the NNMF gives non-negative ones).
#pragma once

#include <Eigen/Core>

namespace msk {

// InputError on mismatched dimensions (fields "W", "H") or A = 0 (field "A").
double Vaf(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& W,
           const Eigen::Ref<const Eigen::MatrixXd>& H);

// m values; NaN for an all-zero row of A (nothing to account for).
Eigen::VectorXd VafPerRow(const Eigen::Ref<const Eigen::MatrixXd>& A,
                          const Eigen::Ref<const Eigen::MatrixXd>& W,
                          const Eigen::Ref<const Eigen::MatrixXd>& H);

// ‖A_i − W_i H‖²₂ for every row i (m values), computed directly.
Eigen::VectorXd RowResidualSquaredNorms(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                        const Eigen::Ref<const Eigen::MatrixXd>& W,
                                        const Eigen::Ref<const Eigen::MatrixXd>& H);

// VAF per row from the row residuals of RowResidualSquaredNorms (NaN for a zero row).
Eigen::VectorXd VafPerRowFromResiduals(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                       const Eigen::VectorXd& row_residuals);

// ‖A − WH‖²_F computed directly (the NNMF objective, Eq. 19), column by column
// so no m×n temporary is formed.
double ResidualSquaredNorm(const Eigen::Ref<const Eigen::MatrixXd>& A,
                           const Eigen::Ref<const Eigen::MatrixXd>& W,
                           const Eigen::Ref<const Eigen::MatrixXd>& H);

}  // namespace msk
