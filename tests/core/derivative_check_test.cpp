// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
#include "tron/testing/derivative_check.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tron::testing {
namespace {

double rosenbrock(const Eigen::VectorXd& x) {
  return 100.0 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1.0 - x[0], 2);
}

Eigen::VectorXd rosenbrock_gradient(const Eigen::VectorXd& x) {
  Eigen::VectorXd g(2);
  g << -400.0 * x[0] * (x[1] - x[0] * x[0]) - 2.0 * (1.0 - x[0]), 200.0 * (x[1] - x[0] * x[0]);
  return g;
}

Eigen::MatrixXd rosenbrock_hessian(const Eigen::VectorXd& x) {
  Eigen::MatrixXd H(2, 2);
  H << 1200.0 * x[0] * x[0] - 400.0 * x[1] + 2.0, -400.0 * x[0], -400.0 * x[0], 200.0;
  return H;
}

TEST(DerivativeCheck, AcceptsCorrectDerivatives) {
  Eigen::VectorXd x(2);
  x << -1.2, 1.7;
  EXPECT_TRUE(check_gradient(rosenbrock, rosenbrock_gradient(x), x).ok);
  EXPECT_TRUE(check_hessian_from_gradient(rosenbrock_gradient, rosenbrock_hessian(x), x).ok);
  DerivativeCheckOptions loose;
  loose.tolerance = 1e-5;
  const auto r = check_hessian(rosenbrock, rosenbrock_hessian(x), x, "hessian", loose);
  EXPECT_TRUE(r.ok) << r.log;
}

TEST(DerivativeCheck, RejectsAWrongEntryAndNamesIt) {
  Eigen::VectorXd x(2);
  x << 0.3, -0.4;
  Eigen::MatrixXd H = rosenbrock_hessian(x);
  H(0, 1) *= 1.001;  // a 0.1% error in one off-diagonal entry
  const auto r = check_hessian_from_gradient(rosenbrock_gradient, H, x, "H");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.worst_row, 0);
  EXPECT_EQ(r.worst_col, 1);
  EXPECT_NE(r.log.find("FAILED"), std::string::npos);
}

TEST(DerivativeCheck, JacobianOfAVectorFunction) {
  const auto f = [](const Eigen::VectorXd& x) {
    Eigen::VectorXd y(3);
    y << std::sin(x[0]) * x[1], std::exp(x[1]), x[0] * x[0];
    return y;
  };
  Eigen::VectorXd x(2);
  x << 0.7, -0.2;
  Eigen::MatrixXd J(3, 2);
  J << std::cos(x[0]) * x[1], std::sin(x[0]), 0.0, std::exp(x[1]), 2.0 * x[0], 0.0;
  EXPECT_TRUE(check_jacobian(f, J, x).ok);
  J(2, 0) = 0.0;
  EXPECT_FALSE(check_jacobian(f, J, x).ok);
}

TEST(DerivativeCheck, ShapeMismatchFails) {
  EXPECT_FALSE(compare_derivatives(Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(2, 3), "m").ok);
}

TEST(DerivativeCheck, NanIsAFailure) {
  Eigen::MatrixXd a(1, 1), n(1, 1);
  a << NAN;
  n << 1.0;
  EXPECT_FALSE(compare_derivatives(a, n, "nan").ok);
}

}  // namespace
}  // namespace tron::testing
