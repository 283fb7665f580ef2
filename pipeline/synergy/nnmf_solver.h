// One restart of the NNMF (internal to the synergy room; Nnmf in nnmf.h is the
// public entry point that validates input and runs the restarts).
#pragma once

#include "pipeline/synergy/nnmf.h"

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace msk {
namespace nnmf_detail {

struct RunOutput {
  Eigen::MatrixXd W;               // m×l, unit-norm columns
  Eigen::MatrixXd H;               // l×n
  double objective = 0.0;          // ‖A − WH‖²_F, computed directly
  Eigen::VectorXd row_residuals;   // m, ‖A_i − W_i H‖² (sum = objective)
  double initial_objective = 0.0;
  std::vector<double> history;     // f after each iteration
  int iterations = 0;
  int coarse_iterations = 0;       // iterations of the coarse start(s), all levels
  Eigen::Index coarse_columns = 0; // columns of the first coarse level (0: none)
  int gram_iterations = 0;         // inner iterations of the Gram start(s), all levels
  double gram_passes = 0.0;        // their cost in passes over A (coarse levels scaled down)
  int rejected_updates = 0;
  int rejected_extrapolations = 0;
  Outcome outcome;
};

// Runs one restart: from the random start drawn from `seed`, or from the
// NNDSVDa start when svd_start. `a_norm2` = ‖A‖²_F.
// Options must be valid and A checked (Nnmf does both).
RunOutput RunOnce(const Eigen::MatrixXd& A, double a_norm2, const NnmfOptions& options,
                  uint64_t seed, bool svd_start);

// Name of the algorithm the options select, e.g. "hoyer-pg+mu".
std::string AlgorithmName(const NnmfOptions& options);

}  // namespace nnmf_detail
}  // namespace msk
