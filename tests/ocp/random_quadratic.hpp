// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Random data for the QuadraticCost tests (tests/ocp and tests/solvers): Gaussian matrices,
// zero / diagonal / dense PSD weights, and a relative max-difference.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <random>

namespace tron::test {

inline Eigen::MatrixXd gaussian_matrix(std::mt19937& rng, Eigen::Index rows, Eigen::Index cols) {
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::MatrixXd M(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) M(i, j) = N(rng);
  return M;
}

/// kind: 0 zero, 1 diagonal (non-negative), 2 dense (symmetric PSD).
inline Eigen::MatrixXd random_weight(std::mt19937& rng, int size, int kind) {
  if (kind == 0) return Eigen::MatrixXd::Zero(size, size);
  if (kind == 1) return Eigen::MatrixXd(gaussian_matrix(rng, size, 1).cwiseAbs().asDiagonal());
  const Eigen::MatrixXd A = gaussian_matrix(rng, size, size);
  return A * A.transpose();
}

/// max |a - b| / max(1, max |b|); 0 for empty matrices.
inline double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.size() == 0) return 0.0;
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

}  // namespace tron::test
