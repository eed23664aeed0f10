// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Newton's method: exact on quadratics, regularises indefinite Hessians, reports numerical
// trouble as a status, and validates its options.
#include "tron/core/newton.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <random>

namespace tron::core {
namespace {

TEST(Newton, SolvesAStronglyConvexQuadraticInOneStep) {
  std::mt19937 rng(4);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 6;
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = normal(rng);
  const Eigen::MatrixXd H = M * M.transpose() + Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd q(n);
  for (int i = 0; i < n; ++i) q[i] = normal(rng);
  QuadraticFunction f(H, q, 0.0);
  Newton newton(n);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
  const NewtonReport r = newton.minimize(f, y);
  EXPECT_EQ(r.status, Status::kConverged);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(r.regularized_steps, 0);
  const Eigen::VectorXd exact = H.llt().solve(-q);
  EXPECT_LT((y - exact).lpNorm<Eigen::Infinity>(), 1e-12);
}

// f = y0^4/4 - y0^2/2 + y1^2/2 has an indefinite Hessian near y0 = 0 and minima at y0 = +-1.
TEST(Newton, RegularisesAnIndefiniteHessianAndFindsAMinimum) {
  auto f = make_function(
      2, [](const auto& y) { return std::pow(y[0], 4) / 4 - y[0] * y[0] / 2 + y[1] * y[1] / 2; },
      [](const auto& y, auto g) { g << std::pow(y[0], 3) - y[0], y[1]; },
      [](const auto& y, auto h) { h << 3 * y[0] * y[0] - 1, 0, 0, 1; });
  Newton newton(2);
  Eigen::VectorXd y(2);
  y << 0.1, 1.0;
  const NewtonReport r = newton.minimize(*f, y);
  EXPECT_EQ(r.status, Status::kConverged);
  EXPECT_GE(r.regularized_steps, 1);
  EXPECT_NEAR(std::abs(y[0]), 1.0, 1e-10);
  EXPECT_NEAR(y[1], 0.0, 1e-10);
  EXPECT_LE(r.gradient_norm, newton.options().gradient_tolerance);
}

TEST(Newton, ConvergesOnRosenbrockFromTheClassicStart) {
  auto f = make_function(
      2,
      [](const auto& y) { return 100 * std::pow(y[1] - y[0] * y[0], 2) + std::pow(1 - y[0], 2); },
      [](const auto& y, auto g) {
        g << -400 * y[0] * (y[1] - y[0] * y[0]) - 2 * (1 - y[0]), 200 * (y[1] - y[0] * y[0]);
      },
      [](const auto& y, auto h) {
        h << 1200 * y[0] * y[0] - 400 * y[1] + 2, -400 * y[0], -400 * y[0], 200;
      });
  Newton newton(2);
  Eigen::VectorXd y(2);
  y << -1.2, 1.0;
  const NewtonReport r = newton.minimize(*f, y);
  EXPECT_EQ(r.status, Status::kConverged);
  EXPECT_LT((y - Eigen::Vector2d(1.0, 1.0)).norm(), 1e-8);
}

TEST(Newton, NonFiniteValuesSetAStatusInsteadOfThrowing) {
  auto f = make_function(
      1, [](const auto&) { return std::numeric_limits<double>::quiet_NaN(); },
      [](const auto&, auto g) { g.setZero(); });
  Newton newton(1);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(1);
  EXPECT_EQ(newton.minimize(*f, y).status, Status::kNumericalError);
  // A function that is finite only near the start: Newton backtracks into the finite region.
  auto g = make_function(
      1,
      [](const auto& x) {
        return x[0] > 0.5 ? std::numeric_limits<double>::infinity() : -x[0];
      },
      [](const auto&, auto grad) { grad[0] = -1.0; }, [](const auto&, auto h) { h(0, 0) = 1.0; });
  Eigen::VectorXd z = Eigen::VectorXd::Zero(1);
  const NewtonReport r = newton.minimize(*g, z);
  EXPECT_TRUE(std::isfinite(r.value));
  EXPECT_LE(z[0], 0.5);
}

TEST(NewtonOptions, DefaultsValidateAndEachRuleIsEnforced) {
  EXPECT_EQ(NewtonOptions{}.validate(), "");
  auto broken = [](auto mutate, const char* field) {
    NewtonOptions o;
    mutate(o);
    const std::string text = o.validate();
    EXPECT_NE(text.find(field), std::string::npos) << field << ": '" << text << "'";
    EXPECT_THROW(Newton(2, o), std::invalid_argument);
  };
  broken([](NewtonOptions& o) { o.max_iterations = 0; }, "max_iterations");
  broken([](NewtonOptions& o) { o.gradient_tolerance = -1; }, "gradient_tolerance");
  broken([](NewtonOptions& o) { o.roundoff_decrement = -1; }, "roundoff_decrement");
  broken([](NewtonOptions& o) { o.armijo = 0.5; }, "armijo");
  broken([](NewtonOptions& o) { o.backtrack = 1.0; }, "backtrack");
  broken([](NewtonOptions& o) { o.max_line_search_steps = 0; }, "max_line_search_steps");
  broken([](NewtonOptions& o) { o.regularization_initial = 0; }, "regularization_initial");
  broken([](NewtonOptions& o) { o.regularization_increase = 1; }, "regularization_increase");
  EXPECT_THROW(Newton(0), std::invalid_argument);
  Newton newton(2);
  QuadraticFunction f(Eigen::MatrixXd::Identity(3, 3), Eigen::Vector3d::Zero(), 0.0);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(newton.minimize(f, y), std::invalid_argument);
}

}  // namespace
}  // namespace tron::core
