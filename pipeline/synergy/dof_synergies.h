// Synergies of the pipeline (docs/method.md §4): l = 2 synergies per DoF from the
// activation matrices of the two basic movements θx and θy, ordered so that
// column 1 is the positive-direction synergy, and combined into the signed
// synergies the ILC drives (Eq. 27–29).
//
//   A_θ: 16×n activations of movement θ (rows = muscles, dimensionless ∈ [0, 1]),
//   q̈_θ: n samples of the DoF's desired acceleration (rad/s²; only the sign is used),
//   W_θ: 16×2 (unit-norm columns), H_θ: 2×n (units of A).
//
// Column order: s(t) = sign(q̈_θ(t)) ∈ {−1, 0, +1}; the synergy whose intensity
// H_k(t) has the larger Pearson correlation with s(t) is the positive-direction
// synergy and comes first ("the synergy intensities correlate with
// positive/negative acceleration", docs/method.md §4).
//
//   W^C_θ = W_θ(:,1)/‖W_θ(:,1)‖² − W_θ(:,2)/‖W_θ(:,2)‖²            (Eq. 29)
//   W^C   = [W^C_θx, W^C_θy] ∈ R^{16×2}                              (Eq. 27–28)
// so that u = W^C h with h = (h_θx, h_θy) (Eq. 26): a positive intensity
// recruits the positive-direction synergy, a negative one the other.
#pragma once

#include "pipeline/synergy/nnmf.h"

#include <Eigen/Core>

#include <vector>

namespace msk {

// Permutation of the synergies by decreasing correlation of their intensity
// (rows of H) with sign(acceleration); ties keep the NNMF order.
struct DirectionOrder {
  std::vector<int> order;        // order[p] = NNMF column placed at position p
  Eigen::VectorXd correlation;   // l, Pearson correlation of H row k with sign(q̈) (NNMF order)
  Eigen::VectorXd acceleration_sign;  // n, sign(q̈) ∈ {−1, 0, +1}
  Eigen::VectorXd effect;        // l, e·W_k when ordered by effect (NNMF order); empty otherwise
};

// The alternative rule ("effect"): the synergy whose recruitment turns the peg towards +θ
// comes first. effect [m] is the DoF's angular acceleration per unit activation of each muscle
// at the movement's start posture (orientation_effect.h, recorded by msk-cmc); column k's
// effect is effect·W_k, and columns are put in decreasing order of it. Why: in slow, gravity-
// dominated movements the activation follows the posture more than the acceleration, and the
// acceleration rule then names the synergy that holds +θ against gravity — which may turn the
// peg the other way (docs/synergies.md §7).
void OrderByEffect(const Eigen::MatrixXd& W, const Eigen::VectorXd& effect, DirectionOrder* order);

// H: l×n, acceleration: n. InputError when sizes differ, acceleration is not
// finite, or sign(q̈) is constant (no positive and negative phase to tell the
// directions apart). A constant row of H has correlation 0.
DirectionOrder OrderByAccelerationSign(const Eigen::MatrixXd& H,
                                       const Eigen::VectorXd& acceleration);

// Eq. 27–29. W_theta_x, W_theta_y: m×2, non-negative, no zero column. Returns m×2.
Eigen::MatrixXd CombineSignedSynergies(const Eigen::MatrixXd& W_theta_x,
                                       const Eigen::MatrixXd& W_theta_y);

// The NNMF of one basic movement with its columns put in direction order
// (nnmf.W, nnmf.H, nnmf.sparseness permuted consistently; nnmf.vaf,
// nnmf.vaf_per_row unchanged by the permutation).
struct DofSynergies {
  NnmfResult nnmf;
  DirectionOrder direction;
};

// effect: if non-null, the columns are ordered by OrderByEffect instead of the acceleration
// correlation (which is still reported).
DofSynergies ExtractDofSynergies(const Eigen::MatrixXd& A, const Eigen::VectorXd& acceleration,
                                 const NnmfOptions& options, const Eigen::VectorXd* effect = nullptr);

struct ArmSynergies {
  DofSynergies theta_x, theta_y;
  Eigen::MatrixXd W_C;  // m×2, Eq. 27–29
};

// Both DoFs with the same options (options.rank must be 2, the l of Eq. 29;
// InputError "rank" otherwise) and W^C.
ArmSynergies ExtractArmSynergies(const Eigen::MatrixXd& A_theta_x,
                                 const Eigen::VectorXd& acceleration_theta_x,
                                 const Eigen::MatrixXd& A_theta_y,
                                 const Eigen::VectorXd& acceleration_theta_y,
                                 const NnmfOptions& options,
                                 const Eigen::VectorXd* effect_theta_x = nullptr,
                                 const Eigen::VectorXd* effect_theta_y = nullptr);

}  // namespace msk
