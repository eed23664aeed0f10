// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
#include "tron/ocp/quadratic_cost.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "tron/ocp/linear_dynamics.hpp"
#include "tron/ocp/problem.hpp"

namespace tron::ocp {
namespace {

struct Derivatives {
  Eigen::VectorXd lx, lu;
  Eigen::MatrixXd lxx, lux, luu;
  double value;
};

Derivatives derivatives(const SmoothCost& cost,
                        int t,
                        const Eigen::VectorXd& x,
                        const Eigen::VectorXd& u) {
  Derivatives d;
  d.lx = Eigen::VectorXd::Zero(x.size());
  d.lu = Eigen::VectorXd::Zero(u.size());
  d.lxx = Eigen::MatrixXd::Zero(x.size(), x.size());
  d.lux = Eigen::MatrixXd::Zero(u.size(), x.size());
  d.luu = Eigen::MatrixXd::Zero(u.size(), u.size());
  d.value = cost.add_derivatives(t, x, u, d.lx, d.lu, d.lxx, d.lux, d.luu);
  return d;
}

Eigen::MatrixXd random_matrix(int rows, int cols, unsigned seed) {
  std::srand(seed);
  return Eigen::MatrixXd::Random(rows, cols);
}

TEST(QuadraticCost, ValueMatchesDirectFormula) {
  const int n = 3, m = 2;
  const Eigen::MatrixXd Q = random_matrix(n, n, 1), R = random_matrix(m, m, 2);
  const Eigen::MatrixXd N = random_matrix(m, n, 3);
  const Eigen::VectorXd q = random_matrix(n, 1, 4), r = random_matrix(m, 1, 5);
  const Eigen::MatrixXd xr = random_matrix(n, 1, 6), ur = random_matrix(m, 1, 7);
  QuadraticCost cost(Q, R);
  cost.set_state_reference(xr).set_control_reference(ur).set_cross(N).set_linear(q, r);
  cost.set_scale(0.5);
  const Eigen::VectorXd x = random_matrix(n, 1, 8), u = random_matrix(m, 1, 9);
  const Eigen::VectorXd d = x - xr, e = u - ur;
  const double expected = 0.5 * (d.dot(Q * d) + e.dot(R * e) + 2.0 * e.dot(N * d) + q.dot(x) +
                                 r.dot(u));
  EXPECT_NEAR(cost.value(0, x, u), expected, 1e-14);
  EXPECT_NEAR(derivatives(cost, 0, x, u).value, expected, 1e-14);
}

TEST(QuadraticCost, DerivativesAreExact) {
  // For a quadratic, f(z + h) = f(z) + g'h + h'Hh/2 exactly: check with a large random step,
  // which tests gradient and Hessian together, then the symmetric difference for the gradient.
  const int n = 4, m = 2;
  Eigen::MatrixXd Q = random_matrix(n, n, 11), R = random_matrix(m, m, 12);
  QuadraticCost cost(Q, R);
  cost.set_state_reference(random_matrix(n, 1, 13))
      .set_control_reference(random_matrix(m, 1, 14))
      .set_cross(random_matrix(m, n, 15))
      .set_linear(random_matrix(n, 1, 16), random_matrix(m, 1, 17))
      .set_scale(1.7);
  const Eigen::VectorXd x = random_matrix(n, 1, 18), u = random_matrix(m, 1, 19);
  const Eigen::VectorXd hx = random_matrix(n, 1, 20), hu = random_matrix(m, 1, 21);
  const Derivatives d = derivatives(cost, 0, x, u);
  const double quadratic = hx.dot(d.lxx * hx) + 2.0 * hu.dot(d.lux * hx) + hu.dot(d.luu * hu);
  const double predicted = d.value + d.lx.dot(hx) + d.lu.dot(hu) + 0.5 * quadratic;
  EXPECT_NEAR(cost.value(0, x + hx, u + hu), predicted, 1e-12);
  const double fd = (cost.value(0, x + hx, u + hu) - cost.value(0, x - hx, u - hu)) / 2.0;
  EXPECT_NEAR(fd, d.lx.dot(hx) + d.lu.dot(hu), 1e-12);
  EXPECT_TRUE(d.lxx.isApprox(d.lxx.transpose()));
  EXPECT_TRUE(d.luu.isApprox(d.luu.transpose()));
}

TEST(QuadraticCost, DerivativesAccumulate) {
  QuadraticCost cost(Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1));
  Eigen::VectorXd x = Eigen::Vector2d(1.0, 2.0), u = Eigen::VectorXd::Constant(1, 3.0);
  Eigen::VectorXd lx = Eigen::Vector2d::Ones(), lu = Eigen::VectorXd::Ones(1);
  Eigen::MatrixXd lxx = Eigen::Matrix2d::Ones(), lux = Eigen::MatrixXd::Ones(1, 2);
  Eigen::MatrixXd luu = Eigen::MatrixXd::Ones(1, 1);
  cost.add_derivatives(0, x, u, lx, lu, lxx, lux, luu);
  EXPECT_EQ(lx, Eigen::Vector2d(3.0, 5.0));
  EXPECT_EQ(lu[0], 7.0);
  EXPECT_EQ(lxx(0, 0), 3.0);
  EXPECT_EQ(lxx(0, 1), 1.0);
  EXPECT_EQ(lux(0, 0), 1.0);
  EXPECT_EQ(luu(0, 0), 3.0);
}

TEST(QuadraticCost, TimeVaryingReferences) {
  const int horizon = 5;
  Eigen::MatrixXd xr(2, horizon + 1), ur(1, horizon);
  for (int t = 0; t <= horizon; ++t) xr.col(t) << t, -t;
  for (int t = 0; t < horizon; ++t) ur(0, t) = 0.5 * t;
  QuadraticCost cost(Eigen::MatrixXd::Identity(2, 2), 2.0 * Eigen::MatrixXd::Identity(1, 1));
  cost.set_state_reference(xr).set_control_reference(ur);
  const Eigen::Vector2d x(1.0, 1.0);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 1.0);
  for (int t = 0; t < horizon; ++t) {
    const double expected = (x - xr.col(t)).squaredNorm() + 2.0 * std::pow(1.0 - 0.5 * t, 2);
    EXPECT_NEAR(cost.value(t, x, u), expected, 1e-14) << "t = " << t;
    const Derivatives d = derivatives(cost, t, x, u);
    EXPECT_NEAR((d.lx - 2.0 * (x - xr.col(t))).norm(), 0.0, 1e-14);
    EXPECT_NEAR(d.lu[0], 4.0 * (1.0 - 0.5 * t), 1e-14);
  }
  EXPECT_EQ(cost.validate(2, 1, horizon - 1), "");
  EXPECT_NE(cost.validate(2, 1, horizon), "");  // u_ref has T columns, not T+1
  // The same state reference serves a terminal cost at t = T.
  QuadraticCost terminal(3.0 * Eigen::MatrixXd::Identity(2, 2));
  terminal.set_state_reference(xr);
  EXPECT_EQ(terminal.validate(2, 0, horizon), "");
  const Eigen::VectorXd none;
  EXPECT_NEAR(terminal.value(horizon, x, none), 3.0 * (x - xr.col(horizon)).squaredNorm(), 1e-13);
}

TEST(QuadraticCost, TerminalHasNoControlPart) {
  QuadraticCost terminal(Eigen::MatrixXd::Identity(2, 2));
  EXPECT_EQ(terminal.control_dim(), 0);
  const Eigen::VectorXd x = Eigen::Vector2d(1.0, -2.0), none;
  Derivatives d = derivatives(terminal, 3, x, none);
  EXPECT_DOUBLE_EQ(d.value, 5.0);
  EXPECT_EQ(d.lx, Eigen::Vector2d(2.0, -4.0));
  EXPECT_EQ(d.lxx, 2.0 * Eigen::Matrix2d::Identity());
}

TEST(QuadraticCost, Convexity) {
  Eigen::Matrix2d Q;
  Q << 1.0, 2.0, 0.0, 1.0;  // symmetrised: [[1, 1], [1, 1]], PSD (eigenvalues 0, 2)
  EXPECT_TRUE(QuadraticCost(Q, Eigen::MatrixXd::Identity(1, 1)).is_convex_quadratic());
  Q << 1.0, 3.0, 1.0, 1.0;  // symmetrised [[1, 2], [2, 1]]: eigenvalue -1
  EXPECT_FALSE(QuadraticCost(Q, Eigen::MatrixXd::Identity(1, 1)).is_convex_quadratic());
  // A cross term can destroy convexity of PSD Q and R.
  QuadraticCost cross(Eigen::MatrixXd::Identity(1, 1), Eigen::MatrixXd::Identity(1, 1));
  EXPECT_TRUE(cross.is_convex_quadratic());
  cross.set_cross(Eigen::MatrixXd::Constant(1, 1, 2.0));
  EXPECT_FALSE(cross.is_convex_quadratic());
  cross.set_cross(Eigen::MatrixXd::Constant(1, 1, 1.0));
  EXPECT_TRUE(cross.is_convex_quadratic());
  EXPECT_TRUE(QuadraticCost(Eigen::MatrixXd::Zero(3, 3)).is_convex_quadratic());
}

TEST(QuadraticCost, RejectsBadArguments) {
  EXPECT_THROW(QuadraticCost(Eigen::MatrixXd::Identity(2, 3)), std::invalid_argument);
  EXPECT_THROW(QuadraticCost(Eigen::MatrixXd()), std::invalid_argument);
  Eigen::MatrixXd bad = Eigen::MatrixXd::Identity(2, 2);
  bad(1, 0) = std::nan("");
  EXPECT_THROW((void)QuadraticCost(bad), std::invalid_argument);
  QuadraticCost cost(Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1));
  EXPECT_THROW(cost.set_state_reference(Eigen::MatrixXd::Zero(3, 1)), std::invalid_argument);
  EXPECT_THROW(cost.set_control_reference(Eigen::MatrixXd::Zero(2, 1)), std::invalid_argument);
  EXPECT_THROW(cost.set_cross(Eigen::MatrixXd::Zero(2, 1)), std::invalid_argument);
  EXPECT_THROW(cost.set_linear(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(cost.set_linear(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2)),
               std::invalid_argument);
  EXPECT_THROW(cost.set_scale(-1.0), std::invalid_argument);
  EXPECT_THROW(cost.set_scale(std::nan("")), std::invalid_argument);
  EXPECT_NE(cost.validate(3, 1, 4).find("Q"), std::string::npos);
  EXPECT_NE(cost.validate(2, 2, 4).find("R"), std::string::npos);
  EXPECT_NE(cost.validate(2, 0, 4).find("R"), std::string::npos);
}

TEST(LinearDynamics, StepAndJacobians) {
  Eigen::Matrix2d A;
  A << 1.0, 0.5, 0.0, 1.0;
  Eigen::MatrixXd B(2, 1);
  B << 0.125, 0.5;
  const Eigen::Vector2d c(0.1, -0.1);
  LinearDynamics dyn(A, B, c);
  EXPECT_TRUE(dyn.is_linear());
  EXPECT_EQ(dyn.state_dim(), 2);
  EXPECT_EQ(dyn.control_dim(), 1);
  const Eigen::Vector2d x(1.0, 2.0);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, -1.0);
  Eigen::VectorXd next(2);
  dyn.step(0, x, u, next);
  EXPECT_NEAR(next[0], 1.0 + 1.0 - 0.125 + 0.1, 1e-15);
  EXPECT_NEAR(next[1], 2.0 - 0.5 - 0.1, 1e-15);
  Eigen::MatrixXd fx(2, 2), fu(2, 1);
  Eigen::VectorXd next2(2);
  dyn.linearize(3, x, u, next2, fx, fu);
  EXPECT_EQ(next2, next);
  EXPECT_EQ(fx, A);
  EXPECT_EQ(fu, B);
  const std::unique_ptr<Dynamics> copy = dyn.clone();
  Eigen::VectorXd next3(2);
  copy->step(0, x, u, next3);
  EXPECT_EQ(next3, next);
  EXPECT_EQ(LinearDynamics(A, B).c(), Eigen::Vector2d::Zero());
}

TEST(LinearDynamics, RejectsBadMatrices) {
  EXPECT_THROW(LinearDynamics(Eigen::MatrixXd::Identity(2, 3), Eigen::MatrixXd::Zero(2, 1)),
               std::invalid_argument);
  EXPECT_THROW(LinearDynamics(Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(3, 1)),
               std::invalid_argument);
  EXPECT_THROW(LinearDynamics(Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(2, 0)),
               std::invalid_argument);
  EXPECT_THROW(LinearDynamics(Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(2, 1),
                              Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(2, 1);
  B(0, 0) = std::numeric_limits<double>::infinity();
  try {
    LinearDynamics(Eigen::MatrixXd::Identity(2, 2), B);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("B"), std::string::npos);
  }
}

}  // namespace
}  // namespace tron::ocp
