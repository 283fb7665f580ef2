#include "pipeline/synergy/hungarian.h"

#include "pipeline/core/error.h"
#include "pipeline/synergy/matrix_checks.h"

#include <limits>
#include <string>

namespace msk {

std::vector<int> HungarianMinCost(const Eigen::MatrixXd& cost) {
  CheckFiniteMatrix(cost, "cost");
  const int r = static_cast<int>(cost.rows()), c = static_cast<int>(cost.cols());
  if (r > c) {
    throw InputError("", "cost",
                     "expected rows <= cols for an assignment of every row, got " +
                         std::to_string(r) + "x" + std::to_string(c));
  }
  // Shortest augmenting paths with potentials u (rows), v (columns); index 0
  // is a virtual column, rows and columns are 1-based inside.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(r + 1, 0.0), v(c + 1, 0.0);
  std::vector<int> row_of(c + 1, 0), way(c + 1, 0);
  for (int i = 1; i <= r; ++i) {
    row_of[0] = i;
    int j0 = 0;
    std::vector<double> minv(c + 1, inf);
    std::vector<bool> used(c + 1, false);
    do {
      used[j0] = true;
      const int i0 = row_of[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= c; ++j) {
        if (used[j]) continue;
        const double reduced = cost(i0 - 1, j - 1) - u[i0] - v[j];
        if (reduced < minv[j]) {
          minv[j] = reduced;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= c; ++j) {
        if (used[j]) {
          u[row_of[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_of[j0] != 0);
    do {
      const int j1 = way[j0];
      row_of[j0] = row_of[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> assignment(r, -1);
  for (int j = 1; j <= c; ++j) {
    if (row_of[j] != 0) assignment[row_of[j] - 1] = j - 1;
  }
  return assignment;
}

double CosineSimilarity(const Eigen::Ref<const Eigen::VectorXd>& a,
                        const Eigen::Ref<const Eigen::VectorXd>& b) {
  if (a.size() != b.size()) {
    throw InputError("", "b", "expected " + std::to_string(a.size()) + " entries (as a), got " +
                                  std::to_string(b.size()));
  }
  const double na = a.norm(), nb = b.norm();
  if (!(na > 0.0) || !(nb > 0.0)) {
    throw InputError("", na > 0.0 ? "b" : "a", "cosine similarity of a zero vector is undefined");
  }
  return a.dot(b) / (na * nb);
}

SynergyMatch MatchSynergies(const Eigen::MatrixXd& W_ref, const Eigen::MatrixXd& W) {
  CheckFiniteMatrix(W_ref, "W_ref");
  CheckFiniteMatrix(W, "W");
  if (W_ref.rows() != W.rows()) {
    throw InputError("", "W", "expected " + std::to_string(W_ref.rows()) +
                                  " rows (as W_ref), got " + std::to_string(W.rows()));
  }
  if (W_ref.cols() > W.cols()) {
    throw InputError("", "W", "expected at least as many columns as W_ref (" +
                                  std::to_string(W_ref.cols()) + "), got " +
                                  std::to_string(W.cols()));
  }
  const Eigen::Index r = W_ref.cols(), c = W.cols();
  Eigen::MatrixXd cosine(r, c);
  for (Eigen::Index i = 0; i < r; ++i) {
    for (Eigen::Index j = 0; j < c; ++j) {
      if (!(W_ref.col(i).norm() > 0.0)) {
        throw InputError("", "W_ref(:," + std::to_string(i) + ")", "zero column");
      }
      if (!(W.col(j).norm() > 0.0)) throw InputError("", "W(:," + std::to_string(j) + ")", "zero column");
      cosine(i, j) = CosineSimilarity(W_ref.col(i), W.col(j));
    }
  }
  SynergyMatch match;
  match.column_of = HungarianMinCost(-cosine);
  match.cosine.resize(r);
  for (Eigen::Index i = 0; i < r; ++i) match.cosine[i] = cosine(i, match.column_of[i]);
  match.min_cosine = match.cosine.minCoeff();
  match.mean_cosine = match.cosine.mean();
  return match;
}

}  // namespace msk
