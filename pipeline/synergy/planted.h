// Synthetic NNMF problems with a known answer (planted synergies), for oracle
// tests, benchmarks and for users checking what the NNMF can recover.
//
//   W_true: m×l, columns drawn U(0, 1], scaled to unit L2 norm, then (if
//           sparseness_w is set) projected to that sparseness (Eq. 21–24);
//   H_true: l×n, each entry 0 with probability h_zero_fraction, else U(0, 1];
//   A     = max(0, W_true H_true + σ N),  N i.i.d. standard normal,
//           σ = noise · RMS(W_true H_true)  (so noise = 0.05 is "5 % noise").
// Dimensionless. Deterministic for a seed (random.h).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <optional>

namespace msk {

struct PlantedNnmfOptions {
  int rows = 16;                          // m
  int cols = 1000;                        // n
  int rank = 4;                           // l
  std::optional<double> sparseness_w = 0.5;
  double h_zero_fraction = 0.3;           // ∈ [0, 1)
  double noise = 0.05;                    // ≥ 0, relative to RMS(W H)
  uint64_t seed = 1;
  void validate() const;                  // InputError naming the field
};

struct PlantedNnmf {
  Eigen::MatrixXd A;       // m×n, ≥ 0
  Eigen::MatrixXd W;       // m×l, unit-norm columns
  Eigen::MatrixXd H;       // l×n
  double true_vaf = 1.0;   // VAF of (W, H) on A: the noise floor
};

PlantedNnmf MakePlantedNnmf(const PlantedNnmfOptions& options);

}  // namespace msk
