#include "pipeline/synergy/sparseness.h"

#include "pipeline/core/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

namespace msk {
namespace {

void CheckFiniteVector(const Eigen::Ref<const Eigen::VectorXd>& x) {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      throw InputError("", "x(" + std::to_string(i) + ")",
                       "expected a finite value, got " + std::to_string(x[i]));
    }
  }
}

// Validates (l1, l2) for an n-vector and returns the ratio r = l1/l2 clamped to
// [1, √n] (the clamp only absorbs the 1e-12 relative slack).
double CheckedRatio(Eigen::Index n, double l1, double l2) {
  if (n < 1) throw InputError("", "x", "expected a non-empty vector");
  if (!std::isfinite(l2) || l2 < 0.0) {
    throw InputError("", "l2", "expected a finite L2 norm >= 0, got " + std::to_string(l2));
  }
  if (!std::isfinite(l1)) throw InputError("", "l1", "expected a finite L1 norm");
  const double sqrt_n = std::sqrt(static_cast<double>(n));
  const double slack = 1e-12;
  if (l1 < l2 * (1.0 - slack) || l1 > sqrt_n * l2 * (1.0 + slack)) {
    throw InputError("", "l1",
                     "no non-negative vector of " + std::to_string(n) + " entries has L1 norm " +
                         std::to_string(l1) + " and L2 norm " + std::to_string(l2) +
                         " (need l2 <= l1 <= sqrt(n) l2)");
  }
  if (l2 == 0.0) return 1.0;
  return std::clamp(l1 / l2, 1.0, sqrt_n);
}

// Indices of x sorted by decreasing value, ties by increasing index.
std::vector<Eigen::Index> DescendingOrder(const Eigen::Ref<const Eigen::VectorXd>& x) {
  std::vector<Eigen::Index> order(x.size());
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](Eigen::Index a, Eigen::Index b) { return x[a] > x[b]; });
  return order;
}

// The closed form of Thom & Palm: returns false when x is on the degenerate
// set (tied maxima), leaving s unspecified.
bool ProjectClosedForm(const Eigen::Ref<const Eigen::VectorXd>& x,
                       const std::vector<Eigen::Index>& order, double r, double l2,
                       Eigen::VectorXd* s) {
  const Eigen::Index n = x.size();
  const double r2 = r * r;
  const double scale = std::max(1.0, x.cwiseAbs().maxCoeff());
  // Round-off slack when comparing alpha with the next entry: at the boundary
  // between two active sets both give the same point, so either choice is right.
  const double slack = 64.0 * std::numeric_limits<double>::epsilon() * scale;
  double mean = 0.0, m2 = 0.0;  // Welford over the k largest entries
  double alpha = std::numeric_limits<double>::quiet_NaN();
  for (Eigen::Index k = 1; k <= n; ++k) {
    const double y = x[order[k - 1]];
    const double delta = y - mean;
    mean += delta / static_cast<double>(k);
    m2 += delta * (y - mean);
    const double kd = static_cast<double>(k);
    // With k active entries the ratio is at most √k: need k > r².
    if (kd <= r2) continue;
    // Ψ_k(α)² = k²t²/(M2 + k t²) = r², t = mean − α  ⇒  t = r·sqrt(M2/(k(k − r²))).
    const double t = r * std::sqrt(std::max(m2, 0.0) / (kd * (kd - r2)));
    const double a = mean - t;
    const double next = (k < n) ? x[order[k]] : -std::numeric_limits<double>::infinity();
    // The first k whose root leaves entry k+1 inactive is the active set (the
    // candidate roots of smaller k all fall below their next entry).
    if (a >= next - slack) {
      alpha = a;
      break;
    }
  }
  if (!std::isfinite(alpha)) return false;
  *s = (x.array() - alpha).cwiseMax(0.0).matrix();
  const double norm2 = s->norm();
  if (!(norm2 > 0.0)) return false;
  *s *= l2 / norm2;
  // Tied maxima with a target needing fewer non-zeros give a root that does
  // not realise the ratio; detect it instead of returning a wrong point.
  const double ratio = s->sum() / l2;
  return std::abs(ratio - r) <= 1e-9 * r;
}

}  // namespace

double Sparseness(const Eigen::Ref<const Eigen::VectorXd>& x) {
  const Eigen::Index n = x.size();
  if (n < 2) {
    throw InputError("", "x", "sparseness needs at least 2 entries, got " + std::to_string(n));
  }
  const double l2 = x.norm();
  if (!(l2 > 0.0) || !std::isfinite(l2)) {
    throw InputError("", "x", "sparseness of a zero or non-finite vector is undefined");
  }
  const double sqrt_n = std::sqrt(static_cast<double>(n));
  return (sqrt_n - x.lpNorm<1>() / l2) / (sqrt_n - 1.0);
}

double L1ForSparseness(Eigen::Index n, double sparseness, double l2) {
  if (n < 2) {
    throw InputError("", "n", "sparseness needs at least 2 entries, got " + std::to_string(n));
  }
  if (!(sparseness >= 0.0 && sparseness <= 1.0)) {
    throw InputError("", "sparseness",
                     "expected a value in [0, 1], got " + std::to_string(sparseness));
  }
  if (!(l2 >= 0.0) || !std::isfinite(l2)) {
    throw InputError("", "l2", "expected a finite L2 norm >= 0, got " + std::to_string(l2));
  }
  const double sqrt_n = std::sqrt(static_cast<double>(n));
  return (sqrt_n - (sqrt_n - 1.0) * sparseness) * l2;
}

Eigen::VectorXd ProjectSparse(const Eigen::Ref<const Eigen::VectorXd>& x, double l1, double l2) {
  const Eigen::Index n = x.size();
  const double r = CheckedRatio(n, l1, l2);
  CheckFiniteVector(x);
  Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
  if (l2 == 0.0) return s;
  const double sqrt_n = std::sqrt(static_cast<double>(n));
  const std::vector<Eigen::Index> order = DescendingOrder(x);
  // Extreme targets have one feasible point up to permutation; the general
  // formula divides by (k − r²) → 0 there.
  if (r >= sqrt_n * (1.0 - 1e-15)) {
    s.setConstant(l2 / sqrt_n);
    return s;
  }
  if (r <= 1.0 + 1e-15) {
    s[order[0]] = l2;
    return s;
  }
  if (ProjectClosedForm(x, order, r, l2, &s)) return s;
  // Degenerate input: t tied maxima but a target that needs fewer than t
  // non-zeros, so the closest point is not unique. Break the tie towards the
  // lowest index by lowering the tied entries in steps of δ (δ small against
  // the scale but large against round-off, and keeping them above the next
  // value, so the order of the other entries is untouched), then project again.
  const double top = x[order[0]];
  Eigen::Index tied = 1;
  while (tied < n && x[order[tied]] == top) ++tied;
  const double scale = std::max(1.0, x.cwiseAbs().maxCoeff());
  double delta = 1e-6 * scale;
  if (tied < n) delta = std::min(delta, (top - x[order[tied]]) / (2.0 * static_cast<double>(tied)));
  Eigen::VectorXd perturbed = x;
  for (Eigen::Index p = 1; p < tied; ++p) perturbed[order[p]] -= delta * static_cast<double>(p);
  if (ProjectClosedForm(perturbed, order, r, l2, &s)) return s;
  throw InternalError("ProjectSparse: no active set found for a feasible target");
}

Eigen::VectorXd ProjectSparseHoyer(const Eigen::Ref<const Eigen::VectorXd>& x, double l1,
                                   double l2) {
  const Eigen::Index n = x.size();
  CheckedRatio(n, l1, l2);
  CheckFiniteVector(x);
  if (l2 == 0.0) return Eigen::VectorXd::Zero(n);
  // Start on the hyperplane sum(s) = l1.
  Eigen::VectorXd s = x.array() + (l1 - x.sum()) / static_cast<double>(n);
  std::vector<bool> zeroed(n, false);
  Eigen::Index n_zeroed = 0;
  Eigen::VectorXd mid(n);
  for (Eigen::Index iteration = 0; iteration <= n; ++iteration) {
    // Midpoint of the hyperplane ∩ (free coordinates).
    const double m = l1 / static_cast<double>(n - n_zeroed);
    for (Eigen::Index i = 0; i < n; ++i) mid[i] = zeroed[i] ? 0.0 : m;
    // s ← mid + a(s − mid) with a ≥ 0 such that ‖s‖₂ = l2.
    const Eigen::VectorXd w = s - mid;
    const double qa = w.squaredNorm();
    const double qb = 2.0 * mid.dot(w);
    const double qc = mid.squaredNorm() - l2 * l2;
    if (!(qa > 0.0)) {
      throw NumericalError("ProjectSparseHoyer: degenerate input (s equals the midpoint)");
    }
    const double disc = std::max(qb * qb - 4.0 * qa * qc, 0.0);
    const double a = (-qb + std::sqrt(disc)) / (2.0 * qa);
    s = mid + a * w;
    bool all_nonnegative = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (s[i] < 0.0) all_nonnegative = false;
    }
    if (all_nonnegative) return s;
    // Clip the negative entries and move the rest back onto the hyperplane.
    for (Eigen::Index i = 0; i < n; ++i) {
      if (s[i] < 0.0 && !zeroed[i]) {
        zeroed[i] = true;
        ++n_zeroed;
      }
      if (zeroed[i]) s[i] = 0.0;
    }
    const double c = (s.sum() - l1) / static_cast<double>(n - n_zeroed);
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!zeroed[i]) s[i] -= c;
    }
  }
  throw NumericalError("ProjectSparseHoyer: did not terminate within n iterations");
}

Eigen::VectorXd ProjectToSparseness(const Eigen::Ref<const Eigen::VectorXd>& x, double sparseness) {
  const double l2 = x.norm();
  return ProjectSparse(x, L1ForSparseness(x.size(), sparseness, l2), l2);
}

}  // namespace msk
