// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// QuadraticCost::write_derivatives_to (the blocks by reference) gives exactly what
// write_derivatives gives (same entries, bit for bit), and both match the closed form
// gradient s (2Qd + 2N'e + q, 2Re + 2Nd + r) and Hessian 2s [[Q, N'], [N, R]], on random costs
// with zero, diagonal and dense weights, cross and linear terms, written into blocks of larger
// matrices (outer strides) pre-filled with 9, with and without the Hessians.
#include <gtest/gtest.h>

#include <random>

#include "ocp/random_quadratic.hpp"
#include "tron/ocp/quadratic_cost.hpp"

namespace tron::ocp {
namespace {

using test::gaussian_matrix;
using test::random_weight;

struct Blocks {
  Eigen::MatrixXd big;  // every block lives in here, with outer stride big.rows()
  Blocks(Eigen::Index n, Eigen::Index m) : big(Eigen::MatrixXd::Constant(n + m + 3, 2 * n + 2 * m + 2, 9.0)) {}
};

TEST(QuadraticCostWriteTo, SameAsWriteDerivativesAndTheClosedForm) {
  std::mt19937 rng(11);
  const int n = 5, m = 3;
  for (int trial = 0; trial < 18; ++trial) {
    QuadraticCost cost(random_weight(rng, n, trial % 3), random_weight(rng, m, (trial / 3) % 3));
    if (trial % 2 == 1) cost.set_cross(0.1 * gaussian_matrix(rng, m, n));
    if (trial % 4 >= 2) cost.set_linear(gaussian_matrix(rng, n, 1), gaussian_matrix(rng, m, 1));
    cost.set_scale(0.5 + trial);
    const Eigen::VectorXd x = gaussian_matrix(rng, n, 1), u = gaussian_matrix(rng, m, 1);
    for (const bool hessians : {true, false}) {
      Blocks a(n, m), b(n, m);
      auto views = [&](Eigen::MatrixXd& big, auto&& call) {
        Eigen::Ref<Eigen::VectorXd> lx = big.col(0).head(n);
        Eigen::Ref<Eigen::VectorXd> lu = big.col(1).head(m);
        Eigen::Ref<Eigen::MatrixXd> lxx = big.block(1, 2, n, n);
        Eigen::Ref<Eigen::MatrixXd> lux = big.block(2, 2 + n, m, n);
        Eigen::Ref<Eigen::MatrixXd> luu = big.block(0, 2 + 2 * n, m, m);
        return call(lx, lu, lxx, lux, luu);
      };
      const double va = views(a.big, [&](auto& lx, auto& lu, auto& lxx, auto& lux, auto& luu) {
        return cost.write_derivatives_to(0, x, u, lx, lu, lxx, lux, luu, hessians);
      });
      const double vb = views(b.big, [&](auto& lx, auto& lu, auto& lxx, auto& lux, auto& luu) {
        return cost.write_derivatives(0, x, u, lx, lu, lxx, lux, luu, hessians);
      });
      EXPECT_EQ(va, vb) << "trial " << trial;
      EXPECT_TRUE((a.big.array() == b.big.array()).all()) << "trial " << trial;

      const double s = cost.scale();
      const Eigen::VectorXd gx = s * (2.0 * cost.Q() * x + 2.0 * cost.N().transpose() * u + cost.q());
      const Eigen::VectorXd gu = s * (2.0 * cost.R() * u + 2.0 * cost.N() * x + cost.r());
      const double value =
          s * (x.dot(cost.Q() * x) + u.dot(cost.R() * u) + 2.0 * u.dot(cost.N() * x) +
               cost.q().dot(x) + cost.r().dot(u));
      const double scale = 1.0 + std::abs(value);
      EXPECT_NEAR(va, value, 1e-12 * scale) << "trial " << trial;
      EXPECT_LE((a.big.col(0).head(n) - gx).cwiseAbs().maxCoeff(), 1e-12 * scale);
      EXPECT_LE((a.big.col(1).head(m) - gu).cwiseAbs().maxCoeff(), 1e-12 * scale);
      if (hessians) {
        EXPECT_LE((a.big.block(1, 2, n, n) - 2.0 * s * cost.Q()).cwiseAbs().maxCoeff(), 1e-12 * scale);
        EXPECT_LE((a.big.block(2, 2 + n, m, n) - 2.0 * s * cost.N()).cwiseAbs().maxCoeff(), 1e-12 * scale);
        EXPECT_LE((a.big.block(0, 2 + 2 * n, m, m) - 2.0 * s * cost.R()).cwiseAbs().maxCoeff(), 1e-12 * scale);
      } else {
        EXPECT_TRUE((a.big.block(1, 2, n, n).array() == 9.0).all());  // left as they were
      }
    }
  }
}

}  // namespace
}  // namespace tron::ocp
