// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The structured objective F = f + sum_i max_j g_ij and its smoothed form: values against direct
// sums, derivatives against central differences (near ties, at eta = 1, 1e-3, 1e-8), exact
// bounds, the stationarity measure at a known optimum, and the input checks.
#include "tron/core/structured_objective.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "tron/core/smoothing.hpp"
#include "tron/testing/derivative_check.hpp"

namespace tron::core {
namespace {

std::unique_ptr<SmoothFunction> nonlinear_piece(double a, double b) {
  // g(y) = a sin(y0) y1 + b y0^2 + 0.3 y1: curved in both variables.
  return make_function(
      2, [a, b](const auto& y) { return a * std::sin(y[0]) * y[1] + b * y[0] * y[0] + 0.3 * y[1]; },
      [a, b](const auto& y, auto grad) {
        grad[0] = a * std::cos(y[0]) * y[1] + 2.0 * b * y[0];
        grad[1] = a * std::sin(y[0]) + 0.3;
      },
      [a, b](const auto& y, auto hess) {
        hess(0, 0) = -a * std::sin(y[0]) * y[1] + 2.0 * b;
        hess(0, 1) = hess(1, 0) = a * std::cos(y[0]);
        hess(1, 1) = 0.0;
      });
}

StructuredObjective make_objective() {
  StructuredObjective F(2);
  Eigen::Matrix2d H;
  H << 2.0, 0.5, 0.5, 1.0;
  F.set_smooth(std::make_unique<QuadraticFunction>(H, Eigen::Vector2d(0.1, -0.2), 0.7));
  std::vector<std::unique_ptr<SmoothFunction>> pieces;
  pieces.push_back(nonlinear_piece(1.0, 0.5));
  pieces.push_back(nonlinear_piece(-0.5, 1.0));
  pieces.push_back(std::make_unique<AffineFunction>(Eigen::Vector2d(0.4, -0.3), 0.05));
  F.add_max_term(std::move(pieces));
  Eigen::Matrix2d A;
  A << 1.0, -1.0, -2.0, 0.5;
  F.add_affine_max_term(A, Eigen::Vector2d(0.0, 0.1));
  F.add_l1(Eigen::Vector2d(0.2, 0.0));
  return F;
}

TEST(StructuredObjective, ValueIsSmoothPartPlusMaxima) {
  const StructuredObjective F = make_objective();
  EXPECT_EQ(F.num_terms(), 4);
  EXPECT_EQ(F.total_pieces(), 3 + 2 + 2 + 2);
  EXPECT_EQ(F.piece_offset(1), 3);
  EXPECT_EQ(F.max_pieces(), 3);
  std::mt19937 rng(1);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector2d y(normal(rng), normal(rng));
    Eigen::Matrix2d H;
    H << 2.0, 0.5, 0.5, 1.0;
    double expected = 0.5 * y.dot(H * y) + 0.1 * y[0] - 0.2 * y[1] + 0.7;
    const double p1 = std::sin(y[0]) * y[1] + 0.5 * y[0] * y[0] + 0.3 * y[1];
    const double p2 = -0.5 * std::sin(y[0]) * y[1] + y[0] * y[0] + 0.3 * y[1];
    const double p3 = 0.4 * y[0] - 0.3 * y[1] + 0.05;
    expected += std::max({p1, p2, p3});
    expected += std::max(y[0] - y[1], -2.0 * y[0] + 0.5 * y[1] + 0.1);
    expected += 0.2 * std::abs(y[0]);
    EXPECT_NEAR(F.value(y), expected, 1e-14);
  }
}

TEST(SmoothedObjective, DerivativesMatchCentralDifferencesNearTies) {
  const StructuredObjective F = make_objective();
  SmoothedObjective L(F);
  std::mt19937 rng(2);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (double eta : {1.0, 1e-3, 1e-8}) {
    Eigen::VectorXd log_theta(F.total_pieces());
    for (int i = 0; i < F.num_terms(); ++i) {
      Eigen::VectorXd theta(F.num_pieces(i));
      for (int j = 0; j < theta.size(); ++j) theta[j] = 0.2 + std::abs(normal(rng));
      log_theta.segment(F.piece_offset(i), F.num_pieces(i)) = log_weights(theta);
    }
    L.set_duals(eta, log_theta);
    for (int trial = 0; trial < 5; ++trial) {
      // Points near the tie y0 = 0 of the L1 term and random elsewhere; at tiny eta, points a
      // few eta from it, so that the kink's curvature is sampled.
      Eigen::VectorXd y(2);
      y << 3.0 * eta * normal(rng), normal(rng);
      Eigen::VectorXd grad(2);
      Eigen::MatrixXd hess(2, 2);
      const double value = L.evaluate(y, &grad, &hess);
      EXPECT_NEAR(L.value(y), value, 1e-15 * std::max(1.0, std::abs(value)));
      testing::DerivativeCheckOptions options;
      options.first_order_step = std::min(6e-6, 1e-3 * eta);
      options.tolerance = eta < 1e-6 ? 1e-4 : 1e-6;
      auto f = [&](const Eigen::VectorXd& z) { return L.value(z); };
      auto g = [&](const Eigen::VectorXd& z) {
        Eigen::VectorXd out(2);
        L.evaluate(z, &out, nullptr);
        return out;
      };
      const auto gr = testing::check_gradient(f, grad, y, "gradient", options);
      EXPECT_TRUE(gr.ok) << gr.log << " eta=" << eta;
      // Hessian entries grow like 1/eta: compare hess * eta.
      const Eigen::MatrixXd Hn = testing::numeric_jacobian(g, y, options);
      const auto hr = testing::compare_derivatives(hess * std::min(1.0, eta * 10),
                                                   Hn * std::min(1.0, eta * 10), "hessian",
                                                   options.tolerance);
      EXPECT_TRUE(hr.ok) << hr.log << " eta=" << eta;
    }
  }
}

TEST(SmoothedObjective, LiesBetweenExactBoundsAndTendsToTheTrueObjective) {
  const StructuredObjective F = make_objective();
  SmoothedObjective L(F);
  Eigen::VectorXd log_theta(F.total_pieces());
  for (int i = 0; i < F.num_terms(); ++i) {
    const int k = F.num_pieces(i);
    log_theta.segment(F.piece_offset(i), k).setConstant(-std::log(static_cast<double>(k)));
  }
  const Eigen::Vector2d y(0.3, -0.7);
  for (double eta : {1.0, 1e-2, 1e-4, 1e-8, 1e-12}) {
    L.set_duals(eta, log_theta);
    const double value = L.value(y);
    // f + sum_i max_j (g_ij + eta log theta_ij) <= L <= F.
    EXPECT_LE(value, F.value(y) + 1e-15);
    EXPECT_GE(value, F.value(y) - eta * std::log(3.0) * F.num_terms() - 1e-15);
  }
}

TEST(SmoothedObjective, WeightsAndDualUpdateAgree) {
  const StructuredObjective F = make_objective();
  SmoothedObjective L(F);
  Eigen::VectorXd log_theta = Eigen::VectorXd::Constant(F.total_pieces(), -std::log(2.0));
  log_theta.head(3).setConstant(-std::log(3.0));
  const Eigen::Vector2d y(0.1, 0.2);
  L.set_duals(0.05, log_theta);
  Eigen::VectorXd lambda(F.total_pieces());
  L.weights_at(y, lambda);
  Eigen::VectorXd updated = log_theta;
  L.dual_update(y, 0.05, updated);
  EXPECT_LT((updated.array().exp().matrix() - lambda).lpNorm<Eigen::Infinity>(), 1e-15);
}

// 1/2 (y - 0.3)^2 + |y| is minimised at y = 0 with multipliers (0.35, 0.65) on (y, -y):
// (0 - 0.3) + theta_1 - theta_2 = 0.
TEST(SmoothedObjective, StationarityVanishesAtAKnownOptimum) {
  StructuredObjective F(1);
  F.set_smooth(std::make_unique<QuadraticFunction>(Eigen::MatrixXd::Ones(1, 1),
                                                   Eigen::VectorXd::Constant(1, -0.3), 0.045));
  F.add_l1(Eigen::VectorXd::Ones(1));
  SmoothedObjective L(F);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  EXPECT_LT(L.stationarity(zero, log_weights(Eigen::Vector2d(0.65, 0.35))), 1e-15);
  EXPECT_NEAR(L.stationarity(zero, log_weights(Eigen::Vector2d(0.5, 0.5))), 0.3, 1e-15);
  // Away from the optimum: complementarity penalises weight on the inactive piece.
  const Eigen::VectorXd y = Eigen::VectorXd::Constant(1, 0.1);
  double gradient_norm = 0.0;
  const double measure = L.stationarity(y, log_weights(Eigen::Vector2d(0.6, 0.4)), &gradient_norm);
  EXPECT_NEAR(gradient_norm, std::abs(0.1 - 0.3 + 0.6 - 0.4), 1e-15);
  EXPECT_NEAR(measure, std::max(gradient_norm, 0.4 * 0.2), 1e-15);
}

TEST(StructuredObjective, BadInputIsRejectedWithAClearMessage) {
  EXPECT_THROW(StructuredObjective(0), std::invalid_argument);
  StructuredObjective F(2);
  EXPECT_THROW(F.set_smooth(nullptr), std::invalid_argument);
  EXPECT_THROW(F.set_smooth(std::make_unique<AffineFunction>(Eigen::Vector3d::Ones(), 0.0)),
               std::invalid_argument);
  std::vector<std::unique_ptr<SmoothFunction>> one;
  one.push_back(std::make_unique<AffineFunction>(Eigen::Vector2d::Ones(), 0.0));
  try {
    F.add_max_term(std::move(one));
    ADD_FAILURE() << "a one-piece max-term was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at least 2 pieces"), std::string::npos) << e.what();
  }
  std::vector<std::unique_ptr<SmoothFunction>> wrong;
  wrong.push_back(std::make_unique<AffineFunction>(Eigen::Vector2d::Ones(), 0.0));
  wrong.push_back(std::make_unique<AffineFunction>(Eigen::Vector3d::Ones(), 0.0));
  EXPECT_THROW(F.add_max_term(std::move(wrong)), std::invalid_argument);
  std::vector<std::unique_ptr<SmoothFunction>> null_piece(2);
  EXPECT_THROW(F.add_max_term(std::move(null_piece)), std::invalid_argument);
  EXPECT_THROW(F.add_affine_max_term(Eigen::MatrixXd::Ones(2, 3), Eigen::Vector2d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(F.add_affine_max_term(Eigen::MatrixXd::Ones(1, 2), Eigen::VectorXd::Zero(1)),
               std::invalid_argument);
  Eigen::MatrixXd A = Eigen::MatrixXd::Ones(2, 2);
  A(0, 0) = std::nan("");
  EXPECT_THROW(F.add_affine_max_term(A, Eigen::Vector2d::Zero()), std::invalid_argument);
  EXPECT_THROW(F.add_l1(Eigen::Vector2d(1.0, -1.0)), std::invalid_argument);
  EXPECT_THROW(F.add_l1(Eigen::Vector3d::Ones()), std::invalid_argument);
  EXPECT_THROW(F.value(Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(F.check_point(Eigen::Vector2d(0.0, INFINITY), "y0"), std::invalid_argument);
  EXPECT_THROW(QuadraticFunction(Eigen::MatrixXd::Identity(2, 3), Eigen::Vector2d::Zero(), 0.0),
               std::invalid_argument);
  Eigen::Matrix2d asym;
  asym << 1.0, 2.0, 0.0, 1.0;
  EXPECT_THROW(QuadraticFunction(asym, Eigen::Vector2d::Zero(), 0.0), std::invalid_argument);
  EXPECT_THROW(make_function(0, [](const auto&) { return 0.0; }, [](const auto&, auto) {}),
               std::invalid_argument);
  SmoothedObjective L(F);
  EXPECT_THROW(L.set_duals(0.0, Eigen::VectorXd()), std::invalid_argument);
  EXPECT_THROW(L.set_duals(1.0, Eigen::VectorXd::Zero(5)), std::invalid_argument);
}

TEST(SmoothFunction, ReadyMadeFunctionsHaveExactDerivatives) {
  Eigen::Matrix2d H;
  H << 3.0, 1.0, 1.0, 2.0;
  QuadraticFunction q(H, Eigen::Vector2d(1.0, -1.0), 2.0);
  const Eigen::Vector2d y(0.5, -0.25);
  Eigen::VectorXd grad(2);
  Eigen::MatrixXd hess(2, 2);
  EXPECT_DOUBLE_EQ(q.evaluate(y, &grad, &hess), 0.5 * y.dot(H * y) + 0.5 + 0.25 + 2.0);
  EXPECT_LT((grad - (H * y + Eigen::Vector2d(1.0, -1.0))).norm(), 1e-15);
  EXPECT_EQ(hess, Eigen::MatrixXd(H));
  AffineFunction a(Eigen::Vector2d(2.0, 3.0), -1.0);
  EXPECT_TRUE(a.is_affine());
  EXPECT_DOUBLE_EQ(a.evaluate(y, &grad, &hess), 1.0 - 0.75 - 1.0);
  EXPECT_EQ(hess, Eigen::MatrixXd::Zero(2, 2));
}

}  // namespace
}  // namespace tron::core
