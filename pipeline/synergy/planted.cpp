#include "pipeline/synergy/planted.h"

#include "pipeline/core/error.h"
#include "pipeline/synergy/random.h"
#include "pipeline/synergy/sparseness.h"
#include "pipeline/synergy/vaf.h"

#include <cmath>
#include <string>

namespace msk {

void PlantedNnmfOptions::validate() const {
  if (rows < 1) throw InputError("", "rows", "expected >= 1, got " + std::to_string(rows));
  if (cols < 1) throw InputError("", "cols", "expected >= 1, got " + std::to_string(cols));
  if (rank < 1 || rank > std::min(rows, cols)) {
    throw InputError("", "rank", "expected 1 <= rank <= min(rows, cols), got " + std::to_string(rank));
  }
  if (sparseness_w && (!(*sparseness_w >= 0.0 && *sparseness_w < 1.0) || rows < 2)) {
    throw InputError("", "sparseness_w", "expected a value in [0, 1) and rows >= 2");
  }
  if (!(h_zero_fraction >= 0.0 && h_zero_fraction < 1.0)) {
    throw InputError("", "h_zero_fraction", "expected a value in [0, 1)");
  }
  if (!(noise >= 0.0) || !std::isfinite(noise)) {
    throw InputError("", "noise", "expected a finite value >= 0");
  }
}

PlantedNnmf MakePlantedNnmf(const PlantedNnmfOptions& o) {
  o.validate();
  Rng rng(o.seed);
  PlantedNnmf p;
  p.W.resize(o.rows, o.rank);
  for (int k = 0; k < o.rank; ++k) {
    for (int i = 0; i < o.rows; ++i) p.W(i, k) = 1.0 - rng.Uniform();
    p.W.col(k).normalize();
    if (o.sparseness_w) p.W.col(k) = ProjectToSparseness(p.W.col(k), *o.sparseness_w);
  }
  p.H.resize(o.rank, o.cols);
  for (int j = 0; j < o.cols; ++j) {
    for (int k = 0; k < o.rank; ++k) {
      const double u = rng.Uniform();
      const double v = 1.0 - rng.Uniform();
      p.H(k, j) = u < o.h_zero_fraction ? 0.0 : v;
    }
  }
  const Eigen::MatrixXd clean = p.W * p.H;
  const double sigma = o.noise * std::sqrt(clean.squaredNorm() / static_cast<double>(clean.size()));
  p.A.resize(o.rows, o.cols);
  for (int j = 0; j < o.cols; ++j) {
    for (int i = 0; i < o.rows; ++i) p.A(i, j) = std::max(0.0, clean(i, j) + sigma * rng.Normal());
  }
  p.true_vaf = Vaf(p.A, p.W, p.H);
  return p;
}

}  // namespace msk
