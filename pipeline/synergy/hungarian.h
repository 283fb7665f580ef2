// Optimal assignment (Hungarian / Kuhn–Munkres, O(r²c)) and synergy matching.
//
// HungarianMinCost: for an r×c cost matrix C with r ≤ c, the injective map
// σ: rows → columns minimising Σ_i C(i, σ(i)). Ties are broken
// deterministically (lowest column index first).
//
// MatchSynergies: pairs each reference synergy (column of W_ref, m×r) with a
// distinct column of W (m×c, c ≥ r) so that the total cosine similarity
//   cos(a, b) = aᵀb / (‖a‖₂‖b‖₂)
// is maximal (cost = −cos). Used by tests (planted synergies) and by users
// comparing synergy sets (e.g. across subjects or conditions).
#pragma once

#include <Eigen/Core>

#include <vector>

namespace msk {

// C: finite, 1 ≤ rows ≤ cols; InputError (field "cost") otherwise.
// Returns σ with σ[i] = column assigned to row i.
std::vector<int> HungarianMinCost(const Eigen::MatrixXd& cost);

// Cosine similarity of two non-zero vectors of equal size (InputError otherwise).
double CosineSimilarity(const Eigen::Ref<const Eigen::VectorXd>& a,
                        const Eigen::Ref<const Eigen::VectorXd>& b);

struct SynergyMatch {
  std::vector<int> column_of;  // column_of[i] = column of W matched to W_ref column i
  Eigen::VectorXd cosine;      // r, cosine similarity of each matched pair
  double min_cosine = 0.0;
  double mean_cosine = 0.0;
};

// W_ref: m×r, W: m×c with c ≥ r, no zero columns (InputError otherwise).
SynergyMatch MatchSynergies(const Eigen::MatrixXd& W_ref, const Eigen::MatrixXd& W);

}  // namespace msk
