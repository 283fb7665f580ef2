// Input checks shared by the synergy algorithms. They throw msk::InputError
// naming the offending field, e.g. "A(3,17): expected a finite value >= 0, got -0.2"
// (indices are 0-based row, column, as in Eigen and HDF5).
#pragma once

#include <Eigen/Core>

#include <string>

namespace msk {

// A must be non-empty (rows >= 1, cols >= 1) with every entry finite and >= 0.
void CheckNonNegativeMatrix(const Eigen::Ref<const Eigen::MatrixXd>& A, const std::string& name);

// Every entry finite (signs free).
void CheckFiniteMatrix(const Eigen::Ref<const Eigen::MatrixXd>& A, const std::string& name);

}  // namespace msk
