// Hoyer sparseness and the sparseness-enforcing projection (docs/method.md §4).
//
//   Sparseness(x) = (√n − ‖x‖₁/‖x‖₂) / (√n − 1)                         (Eq. 21)
//   1 for a vector with one non-zero entry, 0 for a vector with all entries equal.
//
//   The projection (Eq. 23–24) of x ∈ Rⁿ onto
//     D(l1, l2) = { s ∈ Rⁿ : s ≥ 0, ‖s‖₁ = l1, ‖s‖₂ = l2 }
//   is the point of D closest to x in the Euclidean norm. For a target
//   sparseness S at L2 norm l2 the L1 norm is l1 = [√n − (√n − 1)S]·l2 (Eq. 24).
//
// Two algorithms give the same point (tests/unit/synergy_sparseness_test.cpp
// checks they agree to 1e-10 on random inputs):
//   ProjectSparse       exact closed form (Thom & Palm 2013, JMLR 14): the
//                       projection is s = β·max(x − α, 0) with α the unique root of
//                       ‖(x−α)₊‖₁/‖(x−α)₊‖₂ = l1/l2 and β = l2/‖(x−α)₊‖₂; the
//                       root is found by one sort and one quadratic, O(n log n).
//                       This is what Nnmf uses.
//   ProjectSparseHoyer  Hoyer's (2004) iterative algorithm (alternating
//                       projections onto the hyperplane, the sphere and the
//                       orthant), kept as an independent reference.
// The projection onto this non-convex set is unique except on a null set
// (e.g. ties among the largest entries when the target needs fewer non-zeros
// than there are tied maxima); there ProjectSparse breaks ties towards the
// lowest index, deterministically.
//
// All quantities are dimensionless (the functions are scale-equivariant:
// ProjectSparse(c·x, c·l1, c·l2) = c·ProjectSparse(x, l1, l2), c > 0).
#pragma once

#include <Eigen/Core>

namespace msk {

// Eq. 21. x: any sign, n = x.size() ≥ 2, x ≠ 0; otherwise InputError (field "x").
double Sparseness(const Eigen::Ref<const Eigen::VectorXd>& x);

// Eq. 24: the L1 norm that a vector of n ≥ 2 entries with L2 norm l2 ≥ 0 has at
// sparseness s ∈ [0, 1]. InputError for n < 2, s ∉ [0, 1] or l2 < 0.
double L1ForSparseness(Eigen::Index n, double sparseness, double l2);

// Exact projection of x (finite, any sign, n ≥ 1) onto D(l1, l2).
// Requires l2 ≥ 0 and l2 ≤ l1 ≤ √n·l2 (relative slack 1e-12 for round-off),
// else InputError (field "l1" or "l2"). l2 = 0 (then l1 = 0) returns 0.
Eigen::VectorXd ProjectSparse(const Eigen::Ref<const Eigen::VectorXd>& x, double l1, double l2);

// Hoyer (2004) reference algorithm, same contract. Returns the same point as
// ProjectSparse except on the degenerate null set described above, where
// Hoyer's algorithm has no defined answer and this throws NumericalError.
Eigen::VectorXd ProjectSparseHoyer(const Eigen::Ref<const Eigen::VectorXd>& x, double l1,
                                   double l2);

// Projection onto the vectors with sparseness s that keep x's L2 norm
// (Eq. 23–24 as applied to each W column): ProjectSparse(x, L1ForSparseness(n, s, ‖x‖₂), ‖x‖₂).
Eigen::VectorXd ProjectToSparseness(const Eigen::Ref<const Eigen::VectorXd>& x, double sparseness);

}  // namespace msk
