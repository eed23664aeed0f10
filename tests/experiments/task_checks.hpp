// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Checks shared by the task tests: every cost derivative of a problem against central
// differences at given points, through the public ocp interfaces.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "tron/ocp/problem.hpp"
#include "tron/testing/derivative_check.hpp"

namespace tron::experiments::test {

// Checks the smooth part and every max-term of the stage cost (t < T) or terminal cost
// (t == T, u empty) at (x, u): gradients, Hessians, piece Jacobians, weighted piece Hessians.
inline void check_cost_derivatives(const ocp::Problem& problem,
                                   int t,
                                   const Eigen::VectorXd& x,
                                   const Eigen::VectorXd& u) {
  const bool terminal = t == problem.horizon();
  const ocp::Cost& cost = terminal ? problem.terminal_cost() : problem.stage_cost();
  const int n = problem.state_dim();
  const int m = terminal ? 0 : problem.control_dim();
  Eigen::VectorXd y(n + m);
  y << x, u;
  const std::string where = "t=" + std::to_string(t);

  if (const ocp::SmoothCost* smooth = cost.smooth()) {
    auto gradient = [&](const Eigen::VectorXd& v) {
      Eigen::VectorXd lx = Eigen::VectorXd::Zero(n), lu = Eigen::VectorXd::Zero(m);
      Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(n, n), lux = Eigen::MatrixXd::Zero(m, n),
                      luu = Eigen::MatrixXd::Zero(m, m);
      smooth->add_derivatives(t, v.head(n), v.tail(m), lx, lu, lxx, lux, luu);
      Eigen::VectorXd g(n + m);
      g << lx, lu;
      return g;
    };
    Eigen::VectorXd lx = Eigen::VectorXd::Zero(n), lu = Eigen::VectorXd::Zero(m);
    Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(n, n), lux = Eigen::MatrixXd::Zero(m, n),
                    luu = Eigen::MatrixXd::Zero(m, m);
    const double f = smooth->add_derivatives(t, x, u, lx, lu, lxx, lux, luu);
    EXPECT_NEAR(f, smooth->value(t, x, u), 1e-12 * std::max(1.0, std::abs(f))) << where;
    Eigen::MatrixXd H(n + m, n + m);
    H << lxx, lux.transpose(), lux, luu;
    auto value = [&](const Eigen::VectorXd& v) { return smooth->value(t, v.head(n), v.tail(m)); };
    auto cg = testing::check_gradient(value, gradient(y), y, "smooth gradient " + where);
    auto ch = testing::check_hessian_from_gradient(gradient, H, y, "smooth hessian " + where);
    EXPECT_TRUE(cg.ok) << cg.log;
    EXPECT_TRUE(ch.ok) << ch.log;
  }

  for (int i = 0; i < cost.num_max_terms(); ++i) {
    const ocp::MaxTerm& term = cost.max_term(i);
    const int K = term.num_pieces();
    const std::string name = where + " term " + std::to_string(i);
    Eigen::VectorXd g(K);
    Eigen::MatrixXd gx(n, K), gu(m, K);
    term.jacobians(t, x, u, g, gx, gu);
    Eigen::VectorXd g2(K);
    term.values(t, x, u, g2);
    EXPECT_LT((g - g2).cwiseAbs().maxCoeff(), 1e-12) << name;
    auto pieces = [&](const Eigen::VectorXd& v) {
      Eigen::VectorXd out(K);
      term.values(t, v.head(n), v.tail(m), out);
      return out;
    };
    Eigen::MatrixXd J(K, n + m);
    J << gx.transpose(), gu.transpose();
    auto cj = testing::check_jacobian(pieces, J, y, "pieces jacobian " + name);
    EXPECT_TRUE(cj.ok) << cj.log;
    // sum_j w_j hess g_j against differences of sum_j w_j grad g_j.
    Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(K, 0.3, 0.7);
    auto weighted_gradient = [&](const Eigen::VectorXd& v) {
      Eigen::VectorXd gv(K);
      Eigen::MatrixXd gxv(n, K), guv(m, K);
      term.jacobians(t, v.head(n), v.tail(m), gv, gxv, guv);
      Eigen::VectorXd out(n + m);
      out << gxv * w, guv * w;
      return out;
    };
    Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(n, n), lux = Eigen::MatrixXd::Zero(m, n),
                    luu = Eigen::MatrixXd::Zero(m, m);
    term.add_weighted_hessians(t, x, u, w, lxx, lux, luu);
    Eigen::MatrixXd H(n + m, n + m);
    H << lxx, lux.transpose(), lux, luu;
    auto ch = testing::check_hessian_from_gradient(weighted_gradient, H, y,
                                                   "pieces hessian " + name);
    EXPECT_TRUE(ch.ok) << ch.log;
  }
}

}  // namespace tron::experiments::test
