// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// TRON's smoothed objective: gradients and Hessians against central differences of its value
// (affine and curved pieces, 2 and 3 pieces, near ties, eta = 1, 1e-1, 1e-3), and its limit.
#include "tron/solvers/smoothed_objective.hpp"

#include <gtest/gtest.h>

#include <random>
#include <utility>
#include <vector>

#include "solvers/test_models.hpp"
#include "tron/core/smoothing.hpp"
#include "tron/solvers/active_piece_objective.hpp"
#include "tron/testing/derivative_check.hpp"

namespace tron::solvers {
namespace {

ocp::Problem curved_problem() {
  const int n = 3, m = 2;
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(n + m, n + m) * 0.3;
  ocp::Cost stage, terminal;
  stage.set_smooth(std::make_unique<test::TestQuadratic>(H, Eigen::VectorXd::Constant(n + m, 0.1)));
  stage.add_max_term(std::make_unique<test::TestQuadraticMax>(Eigen::Vector2d(0.1, -0.2), 0.8, 1.5, m, true));
  stage.add_max_term(test::abs_control(n, m, 1, 0.7));
  Eigen::MatrixXd Ax(n, 3), Au(m, 3);
  Ax << 0.5, -0.3, 0.1, 0.2, 0.4, -0.6, -0.1, 0.3, 0.2;
  Au << 0.7, -0.2, 0.1, -0.4, 0.3, 0.5;
  stage.add_max_term(std::make_unique<test::TestAffineMax>(Ax, Au, Eigen::Vector3d(0.1, -0.2, 0.05)));
  terminal.add_max_term(std::make_unique<test::TestQuadraticMax>(Eigen::Vector2d(0.0, 0.3), 0.5, 2.0, 0));
  return ocp::Problem(4, Eigen::Vector3d::Zero(), std::make_unique<test::TestUnicycle>(0.1),
                      std::move(stage), std::move(terminal));
}

TEST(SmoothedObjective, DerivativesMatchCentralDifferences) {
  const ocp::Problem problem = curved_problem();
  ocp::DualWeights duals(problem);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  for (Eigen::Index i = 0; i < duals.flat().size(); ++i) duals.flat()[i] = U(rng);
  const int n = problem.state_dim(), m = problem.control_dim();
  std::normal_distribution<double> N(0.0, 0.6);
  for (double eta : {1.0, 0.1, 1e-3}) {
    SmoothedObjective objective(problem, duals, eta);
    for (int trial = 0; trial < 8; ++trial) {
      for (int t : {1, 4}) {
        const int mt = t < 4 ? m : 0;
        Eigen::VectorXd z(n + mt);
        for (int i = 0; i < n + mt; ++i) z[i] = N(rng);
        if (trial == 0 && mt > 0) z[n + 1] = 1e-4 * eta;  // near the tie of |u_1|
        auto f = [&](const Eigen::VectorXd& v) { return objective.value(t, v.head(n), v.tail(mt)); };
        Eigen::VectorXd lx(n), lu(mt);
        Eigen::MatrixXd lxx(n, n), lux(mt, n), luu(mt, mt);
        const double v = objective.derivatives(t, z.head(n), z.tail(mt), lx, lu, lxx, lux, luu);
        EXPECT_NEAR(v, f(z), 1e-12 * std::max(1.0, std::abs(v)));
        Eigen::VectorXd grad(n + mt);
        grad.head(n) = lx;
        grad.tail(mt) = lu;
        Eigen::MatrixXd hess(n + mt, n + mt);
        hess.topLeftCorner(n, n) = lxx;
        hess.bottomLeftCorner(mt, n) = lux;
        hess.topRightCorner(n, mt) = lux.transpose();
        hess.bottomRightCorner(mt, mt) = luu;
        testing::DerivativeCheckOptions options;
        options.first_order_step = 1e-6 * std::min(1.0, eta * 100.0);
        options.tolerance = 1e-5;
        const Eigen::VectorXd numeric = testing::numeric_gradient(f, z, options);
        const double scale = std::max(1.0, grad.cwiseAbs().maxCoeff());
        EXPECT_LT((grad - numeric).cwiseAbs().maxCoeff() / scale, 1e-5) << "eta " << eta;
        // Hessian: central differences of the analytic gradient.
        auto gradient_of = [&](const Eigen::VectorXd& w) {
          Eigen::VectorXd gx(n), gu(mt);
          Eigen::MatrixXd a(n, n), b(mt, n), c(mt, mt);
          objective.derivatives(t, w.head(n), w.tail(mt), gx, gu, a, b, c);
          Eigen::VectorXd out(n + mt);
          out.head(n) = gx;
          out.tail(mt) = gu;
          return out;
        };
        const Eigen::MatrixXd numeric_hess = testing::numeric_jacobian(gradient_of, z, options);
        const double hscale = std::max(1.0, hess.cwiseAbs().maxCoeff());
        EXPECT_LT((hess - numeric_hess).cwiseAbs().maxCoeff() / hscale, 1e-4) << "eta " << eta;
      }
    }
  }
}

// Six |a_i u_j| terms per step (more than one batch of the vectorised two-piece path, two of
// them on the same control): value, gradient and curvature against core::smooth_max per term
// and the closed forms a (lambda_1 - lambda_2), 4 a^2 lambda_1 lambda_2 / eta, at ties, far
// from the kink (exp underflows) and at random points, with random duals.
TEST(SmoothedObjective, ManyAbsoluteValueTermsMatchTheSmoothingKernel) {
  const int n = 2, m = 5;
  const std::vector<std::pair<int, double>> terms = {{0, 1.0}, {1, 0.5}, {2, 2.0},
                                                     {3, 0.25}, {4, 1.5}, {1, 3.0}};
  ocp::Cost stage, terminal;
  for (const auto& [i, a] : terms) stage.add_max_term(test::abs_control(n, m, i, a));
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Constant(n, m, 0.1);
  const ocp::Problem problem(3, Eigen::VectorXd::Zero(n),
                             std::make_unique<test::TestLinear>(A, B, Eigen::VectorXd::Zero(n)),
                             std::move(stage), std::move(terminal));
  ocp::DualWeights duals(problem);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  for (Eigen::Index i = 0; i < duals.flat().size(); ++i) duals.flat()[i] = U(rng);
  for (double eta : {1.0, 1e-2, 1e-6}) {
    SmoothedObjective objective(problem, duals, eta);
    for (int trial = 0; trial < 6; ++trial) {
      const int t = trial % 3;
      Eigen::VectorXd x = Eigen::VectorXd::Zero(n), u(m);
      for (int j = 0; j < m; ++j) u[j] = U(rng);
      if (trial == 0) u.setZero();                     // every term at its kink
      if (trial == 1) u *= 1e4;                        // far from the kinks
      if (trial == 2) u[1] = 1e-3 * eta;               // near a tie
      double value = 0.0;
      Eigen::VectorXd lu_ref = Eigen::VectorXd::Zero(m);
      Eigen::MatrixXd luu_ref = Eigen::MatrixXd::Zero(m, m);
      for (std::size_t k = 0; k < terms.size(); ++k) {
        const auto [i, a] = terms[k];
        const Eigen::Vector2d g(a * u[i], -a * u[i]);
        Eigen::VectorXd lambda(2);
        value += core::smooth_max(g, duals.log_theta(t, static_cast<int>(k)), eta, lambda);
        lu_ref[i] += a * (lambda[0] - lambda[1]);
        luu_ref(i, i) += 4.0 * a * a * lambda[0] * lambda[1] / eta;
      }
      Eigen::VectorXd lx(n), lu(m);
      Eigen::MatrixXd lxx(n, n), lux(m, n), luu(m, m);
      const double v = objective.derivatives(t, x, u, lx, lu, lxx, lux, luu);
      const double scale = std::max(1.0, std::abs(value));
      EXPECT_NEAR(v, value, 1e-13 * scale) << "eta " << eta << " trial " << trial;
      EXPECT_NEAR(objective.value(t, x, u), value, 1e-13 * scale);
      EXPECT_TRUE(lx.isZero(0.0));
      EXPECT_TRUE(lxx.isZero(0.0));
      EXPECT_TRUE(lux.isZero(0.0));
      for (int j = 0; j < m; ++j) {
        EXPECT_NEAR(lu[j], lu_ref[j], 1e-14 * (1.0 + std::abs(lu_ref[j]))) << j;
        for (int c = 0; c < m; ++c) {
          EXPECT_NEAR(luu(j, c), luu_ref(j, c), 1e-12 * std::abs(luu_ref(j, c)) + 1e-300)
              << "eta " << eta << " trial " << trial << " (" << j << ", " << c << ")";
        }
      }
    }
  }
}

TEST(SmoothedObjective, TendsToTheTrueObjectiveAsEtaShrinks) {
  const ocp::Problem problem = curved_problem();
  ocp::DualWeights duals(problem);
  ActivePieceObjective truth(problem);
  const Eigen::Vector3d x(0.3, -0.1, 0.2);
  const Eigen::Vector2d u(0.4, -0.3);
  for (double eta : {1e-2, 1e-5, 1e-9}) {
    SmoothedObjective objective(problem, duals, eta);
    // |smoothed - max| <= eta * log(K) for uniform duals.
    EXPECT_NEAR(objective.value(1, x, u), truth.value(1, x, u), eta * std::log(3.0) * 3 + 1e-14);
  }
  EXPECT_THROW(SmoothedObjective(problem, duals, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace tron::solvers
