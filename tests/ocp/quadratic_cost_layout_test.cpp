// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// QuadraticCost writing its derivatives into blocks of larger matrices (outer stride larger
// than the rows, as when a caller passes views): the same values as into plain matrices, and
// nothing outside the blocks touched; for zero, diagonal and dense weights.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdlib>

#include "tron/ocp/quadratic_cost.hpp"

namespace tron::ocp {
namespace {

Eigen::MatrixXd random_matrix(int rows, int cols, unsigned seed) {
  std::srand(seed);
  return Eigen::MatrixXd::Random(rows, cols);
}

void expect_block_matches_plain(const QuadraticCost& cost, int n, int m) {
  const Eigen::VectorXd x = random_matrix(n, 1, 31), u = random_matrix(m, 1, 32);
  // Plain matrices, starting from arbitrary values (the derivatives are added).
  Eigen::VectorXd lx = random_matrix(n, 1, 33), lu = random_matrix(m, 1, 34);
  Eigen::MatrixXd lxx = random_matrix(n, n, 35), lux = random_matrix(m, n, 36);
  Eigen::MatrixXd luu = random_matrix(m, m, 37);
  // The same start values in blocks of bigger matrices.
  Eigen::MatrixXd big_xx = random_matrix(n + 3, n + 2, 38), big_ux = random_matrix(m + 2, n + 1, 39);
  Eigen::MatrixXd big_uu = random_matrix(m + 3, m + 3, 40);
  big_xx.block(1, 1, n, n) = lxx;
  big_ux.block(2, 0, m, n) = lux;
  big_uu.block(1, 2, m, m) = luu;
  const Eigen::MatrixXd xx0 = big_xx, ux0 = big_ux, uu0 = big_uu;
  Eigen::VectorXd lx2 = lx, lu2 = lu;
  const double v1 = cost.add_derivatives(0, x, u, lx, lu, lxx, lux, luu);
  const double v2 = cost.add_derivatives(0, x, u, lx2, lu2, big_xx.block(1, 1, n, n),
                                         big_ux.block(2, 0, m, n), big_uu.block(1, 2, m, m));
  EXPECT_EQ(v1, v2);
  EXPECT_DOUBLE_EQ(v1, cost.value(0, x, u));
  EXPECT_EQ(lx, lx2);
  EXPECT_EQ(lu, lu2);
  EXPECT_EQ(lxx, Eigen::MatrixXd(big_xx.block(1, 1, n, n)));
  EXPECT_EQ(lux, Eigen::MatrixXd(big_ux.block(2, 0, m, n)));
  EXPECT_EQ(luu, Eigen::MatrixXd(big_uu.block(1, 2, m, m)));
  // Outside the blocks nothing changed.
  Eigen::MatrixXd d = big_xx - xx0;
  d.block(1, 1, n, n).setZero();
  EXPECT_TRUE(d.isZero(0.0));
  d = big_ux - ux0;
  d.block(2, 0, m, n).setZero();
  EXPECT_TRUE(d.isZero(0.0));
  d = big_uu - uu0;
  d.block(1, 2, m, m).setZero();
  EXPECT_TRUE(d.isZero(0.0));
}

TEST(QuadraticCostLayout, DerivativesIntoBlocksMatchPlainMatrices) {
  const int n = 4, m = 3;
  const Eigen::MatrixXd Qd = random_matrix(n, 1, 1).cwiseAbs().asDiagonal();
  const Eigen::MatrixXd Rd = random_matrix(m, 1, 2).cwiseAbs().asDiagonal();
  const Eigen::MatrixXd Q = random_matrix(n, n, 3), R = random_matrix(m, m, 4);
  {
    SCOPED_TRACE("diagonal");
    QuadraticCost cost(Qd, Rd);
    cost.set_state_reference(random_matrix(n, 1, 5)).set_scale(0.5);
    expect_block_matches_plain(cost, n, m);
  }
  {
    SCOPED_TRACE("dense with cross and linear terms");
    QuadraticCost cost(Q, R);
    cost.set_control_reference(random_matrix(m, 1, 6))
        .set_cross(random_matrix(m, n, 7))
        .set_linear(random_matrix(n, 1, 8), random_matrix(m, 1, 9))
        .set_scale(1.3);
    expect_block_matches_plain(cost, n, m);
  }
  {
    SCOPED_TRACE("zero state weight");
    QuadraticCost cost(Eigen::MatrixXd::Zero(n, n), Rd);
    expect_block_matches_plain(cost, n, m);
  }
}

}  // namespace
}  // namespace tron::ocp
