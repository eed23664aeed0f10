// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// QuadraticCost::write_derivatives (gradient written in place, constant Hessian copied from a
// cache) against the closed form f = s [d'Qd + e'Re + 2 e'Nd + q'x + r'u], gradient
// s (2Qd + 2N'e + q, 2Re + 2Nd + r), Hessian 2s [[Q, N'], [N, R]] (d = x - xr_t, e = u - ur_t)
// computed here with Eigen products, and against add_derivatives on zeroed blocks, on random
// costs with every feature (dense, diagonal and zero Q and R, cross term, linear terms, per-step
// references, scale, a stage cost without R); the cache after later setters and in clones; and
// blocks of larger matrices.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <string>

#include "ocp/random_quadratic.hpp"
#include "tron/ocp/quadratic_cost.hpp"

namespace tron::ocp {
namespace {

using test::gaussian_matrix;
using test::random_weight;
using test::relative_difference;

struct Derivatives {
  double value = 0.0;
  Eigen::VectorXd lx, lu;
  Eigen::MatrixXd lxx, lux, luu;
};

// The closed form for a control of size mu (mu > m = 0: the control part is zero).
Derivatives closed_form(const QuadraticCost& c, int t, const Eigen::VectorXd& x,
                        const Eigen::VectorXd& u) {
  const Eigen::Index n = x.size(), mu = u.size(), m = c.control_dim();
  const double s = c.scale();
  const Eigen::MatrixXd& xr = c.state_reference();
  const Eigen::VectorXd d = x - xr.col(xr.cols() == 1 ? 0 : t);
  Derivatives r;
  r.value = s * (d.dot(c.Q() * d) + c.q().dot(x));
  r.lx = s * (2.0 * c.Q() * d + c.q());
  r.lxx = 2.0 * s * c.Q();
  r.lu = Eigen::VectorXd::Zero(mu);
  r.lux = Eigen::MatrixXd::Zero(mu, n);
  r.luu = Eigen::MatrixXd::Zero(mu, mu);
  if (m > 0) {
    const Eigen::MatrixXd& ur = c.control_reference();
    const Eigen::VectorXd e = u - ur.col(ur.cols() == 1 ? 0 : t);
    r.value += s * (e.dot(c.R() * e) + 2.0 * e.dot(c.N() * d) + c.r().dot(u));
    r.lx += 2.0 * s * c.N().transpose() * e;
    r.lu = s * (2.0 * c.R() * e + 2.0 * c.N() * d + c.r());
    r.lux = 2.0 * s * c.N();
    r.luu = 2.0 * s * c.R();
  }
  return r;
}

// add_derivatives on zeroed blocks (the general path of the solvers' objectives).
Derivatives added(const QuadraticCost& c, int t, const Eigen::VectorXd& x,
                  const Eigen::VectorXd& u) {
  const Eigen::Index n = x.size(), mu = u.size();
  Derivatives r;
  r.lx = Eigen::VectorXd::Zero(n);
  r.lu = Eigen::VectorXd::Zero(mu);
  r.lxx = Eigen::MatrixXd::Zero(n, n);
  r.lux = Eigen::MatrixXd::Zero(mu, n);
  r.luu = Eigen::MatrixXd::Zero(mu, mu);
  r.value = c.add_derivatives(t, x, u, r.lx, r.lu, r.lxx, r.lux, r.luu);
  return r;
}

// write_derivatives into blocks pre-filled with 9 (they must not be added to).
Derivatives written(const QuadraticCost& c, int t, const Eigen::VectorXd& x,
                    const Eigen::VectorXd& u, bool hessians) {
  const Eigen::Index n = x.size(), mu = u.size();
  Derivatives r;
  r.lx = Eigen::VectorXd::Constant(n, 9.0);
  r.lu = Eigen::VectorXd::Constant(mu, 9.0);
  r.lxx = Eigen::MatrixXd::Constant(n, n, 9.0);
  r.lux = Eigen::MatrixXd::Constant(mu, n, 9.0);
  r.luu = Eigen::MatrixXd::Constant(mu, mu, 9.0);
  r.value = c.write_derivatives(t, x, u, r.lx, r.lu, r.lxx, r.lux, r.luu, hessians);
  return r;
}

// Value and gradient to `tol` (relative), Hessian blocks to 1e-15 when `hessians`.
void expect_near(const Derivatives& a, const Derivatives& b, bool hessians, double tol,
                 const std::string& where) {
  EXPECT_NEAR(a.value, b.value, tol * std::max(1.0, std::abs(b.value))) << where;
  EXPECT_LE(relative_difference(a.lx, b.lx), tol) << where;
  EXPECT_LE(relative_difference(a.lu, b.lu), tol) << where;
  if (hessians) {
    EXPECT_LE(relative_difference(a.lxx, b.lxx), 1e-15) << where;
    EXPECT_LE(relative_difference(a.lux, b.lux), 1e-15) << where;
    EXPECT_LE(relative_difference(a.luu, b.luu), 1e-15) << where;
  }
}

TEST(QuadraticCostWrite, MatchesClosedFormAndAddDerivativesOnRandomCosts) {
  std::mt19937 rng(21);
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = trial % 2 == 0 ? 6 : 3;
    const int m = trial % 3;  // 0: terminal-style (no R)
    const int horizon = 5;
    std::unique_ptr<QuadraticCost> cost;
    if (m == 0) {
      cost = std::make_unique<QuadraticCost>(random_weight(rng, n, trial % 3));
    } else {
      cost = std::make_unique<QuadraticCost>(random_weight(rng, n, trial % 3),
                                             random_weight(rng, m, (trial / 3) % 3));
      if (trial % 4 == 1) cost->set_cross(0.1 * gaussian_matrix(rng, m, n));
      if (trial % 5 == 2) {
        cost->set_control_reference(gaussian_matrix(rng, m, trial % 2 ? 1 : horizon + 1));
      }
    }
    if (trial % 4 == 2) {
      cost->set_linear(gaussian_matrix(rng, n, 1),
                       m > 0 ? Eigen::VectorXd(gaussian_matrix(rng, m, 1)) : Eigen::VectorXd());
    }
    if (trial % 3 == 1) {
      cost->set_state_reference(gaussian_matrix(rng, n, trial % 2 ? horizon + 1 : 1));
    }
    if (trial % 2 == 0) cost->set_scale(0.7);  // with the linear terms too (trial % 4 == 2)
    // A stage of size mu with a cost that has no R (m = 0, mu = 2) must give lu = 0.
    const int mu = m == 0 && trial % 2 == 1 ? 2 : m;
    for (int t : {0, 3, horizon}) {
      const Eigen::VectorXd x = gaussian_matrix(rng, n, 1), u = gaussian_matrix(rng, mu, 1);
      const Derivatives exact = closed_form(*cost, t, x, u);
      EXPECT_NEAR(cost->value(t, x, u), exact.value, 1e-12 * std::max(1.0, std::abs(exact.value)));
      const Derivatives general = added(*cost, t, x, u);  // with m = 0 it leaves lu = 0
      for (bool hessians : {true, false}) {
        const std::string where = "trial " + std::to_string(trial) + " t " + std::to_string(t) +
                                  (hessians ? " with" : " without") + " Hessians";
        const Derivatives w = written(*cost, t, x, u, hessians);
        expect_near(w, exact, hessians, 1e-12, where + " (closed form)");
        expect_near(w, general, hessians, 1e-13, where + " (add_derivatives)");
        if (!hessians) {  // left as they were
          EXPECT_TRUE((w.lxx.array() == 9.0).all()) << where;
          EXPECT_TRUE((w.lux.array() == 9.0).all()) << where;
          EXPECT_TRUE((w.luu.array() == 9.0).all()) << where;
        }
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 60 * 3 * 2);
}

// The Hessian cache follows set_scale and set_cross after a first evaluation, and clones
// carry it.
TEST(QuadraticCostWrite, CacheFollowsLaterSettersAndClones) {
  std::mt19937 rng(5);
  const int n = 4, m = 2;
  QuadraticCost cost(random_weight(rng, n, 2), random_weight(rng, m, 1));
  const Eigen::VectorXd x = gaussian_matrix(rng, n, 1), u = gaussian_matrix(rng, m, 1);
  expect_near(written(cost, 1, x, u, true), closed_form(cost, 1, x, u), true, 1e-12, "initial");
  cost.set_scale(2.5);
  expect_near(written(cost, 1, x, u, true), closed_form(cost, 1, x, u), true, 1e-12, "scale");
  cost.set_cross(gaussian_matrix(rng, m, n));
  expect_near(written(cost, 1, x, u, true), closed_form(cost, 1, x, u), true, 1e-12, "cross");
  EXPECT_NE(written(cost, 1, x, u, true).lux.norm(), 0.0);
  cost.set_cross(Eigen::MatrixXd::Zero(m, n));
  expect_near(written(cost, 1, x, u, true), closed_form(cost, 1, x, u), true, 1e-12, "no cross");
  cost.set_scale(0.0);
  const Derivatives zero = written(cost, 1, x, u, true);
  EXPECT_EQ(zero.value, 0.0);
  EXPECT_EQ(zero.lxx.norm() + zero.luu.norm() + zero.lx.norm() + zero.lu.norm(), 0.0);
  cost.set_scale(0.3).set_cross(gaussian_matrix(rng, m, n));
  const std::unique_ptr<SmoothCost> copy = cost.clone();
  const auto& clone = dynamic_cast<const QuadraticCost&>(*copy);
  expect_near(written(clone, 1, x, u, true), closed_form(cost, 1, x, u), true, 1e-12, "clone");
}

// Blocks of larger matrices (outer stride above the rows): the same values as plain matrices
// and nothing outside the blocks written.
TEST(QuadraticCostWrite, WritesIntoBlocksOfLargerMatrices) {
  std::mt19937 rng(8);
  for (int kind : {0, 1, 2}) {
    const int n = 5, m = 3;
    QuadraticCost cost(random_weight(rng, n, kind), random_weight(rng, m, 2 - kind));
    cost.set_cross(0.2 * gaussian_matrix(rng, m, n)).set_scale(0.5);
    const Eigen::VectorXd x = gaussian_matrix(rng, n, 1), u = gaussian_matrix(rng, m, 1);
    Eigen::MatrixXd big_xx = Eigen::MatrixXd::Constant(n + 2, n + 1, 7.0);
    Eigen::MatrixXd big_ux = Eigen::MatrixXd::Constant(m + 2, n + 2, 7.0);
    Eigen::MatrixXd big_uu = Eigen::MatrixXd::Constant(m + 1, m + 2, 7.0);
    Eigen::VectorXd lx(n), lu(m);
    Derivatives w;
    w.value = cost.write_derivatives(2, x, u, lx, lu, big_xx.block(1, 0, n, n),
                                     big_ux.block(2, 1, m, n), big_uu.block(0, 1, m, m), true);
    w.lx = lx;
    w.lu = lu;
    w.lxx = big_xx.block(1, 0, n, n);
    w.lux = big_ux.block(2, 1, m, n);
    w.luu = big_uu.block(0, 1, m, m);
    const std::string where = "kind " + std::to_string(kind);
    expect_near(w, closed_form(cost, 2, x, u), true, 1e-12, where);
    big_xx.block(1, 0, n, n).setConstant(7.0);
    big_ux.block(2, 1, m, n).setConstant(7.0);
    big_uu.block(0, 1, m, m).setConstant(7.0);
    EXPECT_TRUE((big_xx.array() == 7.0).all()) << where;
    EXPECT_TRUE((big_ux.array() == 7.0).all()) << where;
    EXPECT_TRUE((big_uu.array() == 7.0).all()) << where;
  }
}

}  // namespace
}  // namespace tron::ocp
