// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// TRON's smoothed objective: gradients and Hessians against central differences of its value
// (affine and curved pieces, 2 and 3 pieces, near ties, eta = 1, 1e-1, 1e-3), and its limit.
#include "tron/solvers/smoothed_objective.hpp"

#include <gtest/gtest.h>

#include <random>

#include "solvers/test_models.hpp"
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
