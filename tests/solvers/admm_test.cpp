// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// ADMM on convex L1 problems against an independent solution: the problem condensed to a dense
// lasso in u (x = Phi x0 + Gamma u) and solved by cyclic coordinate descent to 1e-14.
#include "tron/solvers/admm.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "tron/ocp/linear_dynamics.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/quadratic_cost.hpp"

namespace tron::solvers {
namespace {

struct Lasso {
  Eigen::MatrixXd H;       // objective 1/2 u'Hu + g'u + c + sum_i weight_i |u_i|
  Eigen::VectorXd g;
  double c = 0.0;
  Eigen::VectorXd weight;  // per entry of the stacked u
};

// A small convex problem: x_{t+1} = A x + B u, stage x'Qx + u'Ru + l1'|u|, terminal x'Qf x.
struct ConvexL1Problem {
  Eigen::MatrixXd A, B, Q, R, Qf;
  Eigen::VectorXd x0, l1;
  int T = 12;

  ConvexL1Problem() {
    A.resize(3, 3);
    A << 1.0, 0.1, 0.0, -0.05, 1.0, 0.1, 0.0, 0.02, 0.98;
    B.resize(3, 2);
    B << 0.0, 0.05, 0.1, 0.0, 0.02, 0.1;
    Q = 0.5 * Eigen::MatrixXd::Identity(3, 3);
    R = Eigen::Vector2d(0.2, 0.1).asDiagonal();
    Qf = 20.0 * Eigen::MatrixXd::Identity(3, 3);
    x0 = Eigen::Vector3d(1.0, -0.5, 0.8);
    l1 = Eigen::Vector2d(0.3, 0.05);
  }

  ocp::Problem problem() const {
    ocp::Cost stage;
    stage.set_smooth(std::make_unique<ocp::QuadraticCost>(Q, R));
    stage.add_max_terms(ocp::l1_controls(l1));
    ocp::Cost terminal;
    terminal.set_smooth(std::make_unique<ocp::QuadraticCost>(Qf));
    return ocp::Problem(T, x0, std::make_unique<ocp::LinearDynamics>(A, B), std::move(stage),
                        std::move(terminal));
  }

  // Condenses to the dense lasso in the stacked u = (u_0, ..., u_{T-1}).
  Lasso condense() const {
    const int n = 3, m = 2, N = m * T;
    Lasso lasso;
    lasso.H = Eigen::MatrixXd::Zero(N, N);
    lasso.g = Eigen::VectorXd::Zero(N);
    lasso.weight.resize(N);
    Eigen::MatrixXd gamma = Eigen::MatrixXd::Zero(n, N);  // x_t = phi + gamma u
    Eigen::VectorXd phi = x0;
    for (int t = 0; t <= T; ++t) {
      const Eigen::MatrixXd& W = t < T ? Q : Qf;
      lasso.H += 2.0 * gamma.transpose() * W * gamma;
      lasso.g += 2.0 * gamma.transpose() * W * phi;
      lasso.c += phi.dot(W * phi);
      if (t == T) break;
      lasso.H.block(m * t, m * t, m, m) += 2.0 * R;
      lasso.weight.segment(m * t, m) = l1;
      phi = A * phi;
      gamma = A * gamma;
      gamma.block(0, m * t, n, m) += B;
    }
    return lasso;
  }
};

double lasso_objective(const Lasso& l, const Eigen::VectorXd& u) {
  return 0.5 * u.dot(l.H * u) + l.g.dot(u) + l.c + l.weight.dot(u.cwiseAbs());
}

// Cyclic coordinate descent with exact coordinate minimisation (soft thresholding).
Eigen::VectorXd solve_lasso(const Lasso& l) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(l.g.size());
  for (int sweep = 0; sweep < 100000; ++sweep) {
    double change = 0.0;
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      const double rest = l.H.row(i).dot(u) - l.H(i, i) * u(i) + l.g(i);
      const double ui = soft_threshold(-rest, l.weight(i)) / l.H(i, i);
      change = std::max(change, std::abs(ui - u(i)));
      u(i) = ui;
    }
    if (change < 1e-14) break;
  }
  return u;
}

TEST(Admm, ReachesTheLassoOptimumOfAConvexProblem) {
  const ConvexL1Problem setup;
  const ocp::Problem problem = setup.problem();
  const Lasso lasso = setup.condense();
  const Eigen::VectorXd u_star = solve_lasso(lasso);
  const double optimum = lasso_objective(lasso, u_star);

  // The condensation itself matches the problem's objective at an arbitrary u.
  const Eigen::MatrixXd u_test = Eigen::MatrixXd::Constant(2, setup.T, 0.3);
  EXPECT_NEAR(lasso_objective(lasso, Eigen::Map<const Eigen::VectorXd>(u_test.data(), u_test.size())),
              problem.objective(u_test), 1e-10);

  AdmmOptions options;
  options.rho = 1.0;
  options.max_iterations = 2000;
  // Residuals far below ~1e-8 are out of reach: iLQR's line search compares objective values
  // whose change ~ residual^2 drowns in rounding.
  options.primal_tolerance = 1e-8;
  options.dual_tolerance = 1e-8;
  Admm admm(problem, options);
  EXPECT_EQ(admm.l1_weights(), setup.l1);
  const TrajectoryResult result = admm.solve(Eigen::MatrixXd::Zero(2, setup.T));
  EXPECT_EQ(result.status, core::Status::kConverged) << result.message;
  EXPECT_EQ(result.solver, "admm");
  EXPECT_NEAR(result.objective, optimum, 1e-7 * std::max(1.0, std::abs(optimum)));
  EXPECT_NEAR(result.objective, problem.objective(result.u), 1e-12);
  EXPECT_LE(result.stationarity, 1e-8);
  // The zeros of the optimum are found (within the primal residual).
  const Eigen::Map<const Eigen::VectorXd> u(result.u.data(), result.u.size());
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    if (u_star(i) == 0.0) {
      EXPECT_LT(std::abs(u(i)), 1e-7) << "entry " << i;
    }
  }
  EXPECT_EQ(result.history.size(), static_cast<std::size_t>(result.iterations) + 1);
  EXPECT_TRUE(std::isnan(result.history.back().eta));
  EXPECT_EQ(result.history.back().rho, 1.0);
}

TEST(Admm, AdaptiveRhoAlsoReachesTheOptimum) {
  const ConvexL1Problem setup;
  const ocp::Problem problem = setup.problem();
  const Lasso lasso = setup.condense();
  const double optimum = lasso_objective(lasso, solve_lasso(lasso));
  AdmmOptions options;
  options.rho = 100.0;  // badly scaled on purpose
  options.adaptive_rho = true;
  options.max_iterations = 3000;
  options.primal_tolerance = 1e-8;
  options.dual_tolerance = 1e-8;
  Admm admm(problem, options);
  const TrajectoryResult result = admm.solve(Eigen::MatrixXd::Zero(2, setup.T));
  EXPECT_EQ(result.status, core::Status::kConverged) << result.message;
  EXPECT_NEAR(result.objective, optimum, 1e-7 * std::max(1.0, std::abs(optimum)));
}

TEST(Admm, LogHasARhoColumnAndTheCallbackStops) {
  const ConvexL1Problem setup;
  const ocp::Problem problem = setup.problem();
  std::ostringstream log;
  AdmmOptions options;
  options.log = &log;
  int calls = 0;
  options.callback = [&calls](const core::IterationRecord&) { return ++calls < 3; };
  Admm admm(problem, options);
  const TrajectoryResult result = admm.solve(Eigen::MatrixXd::Zero(2, setup.T));
  EXPECT_EQ(result.status, core::Status::kUserStop);
  EXPECT_EQ(result.iterations, 3);
  EXPECT_NE(log.str().find("rho"), std::string::npos);
  EXPECT_NEAR(result.objective, problem.objective(result.u), 1e-12);
}

TEST(Admm, RejectsProblemsWithoutL1Structure) {
  const ConvexL1Problem setup;
  ocp::Cost stage;
  stage.set_smooth(std::make_unique<ocp::QuadraticCost>(setup.Q, setup.R));
  stage.add_max_term(ocp::hinge(Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::VectorXd(), -0.5));
  ocp::Cost terminal;
  terminal.set_smooth(std::make_unique<ocp::QuadraticCost>(setup.Qf));
  const ocp::Problem problem(setup.T, setup.x0,
                             std::make_unique<ocp::LinearDynamics>(setup.A, setup.B),
                             std::move(stage), std::move(terminal));
  EXPECT_THROW(Admm{problem}, std::invalid_argument);
}

TEST(Admm, DefaultsValidateAndEveryRuleIsEnforced) {
  EXPECT_EQ(AdmmOptions{}.validate(), "");
  auto broken = [](auto edit) {
    AdmmOptions o;
    edit(o);
    return o.validate();
  };
  EXPECT_NE(broken([](AdmmOptions& o) { o.max_iterations = 0; }).find("max_iterations"),
            std::string::npos);
  EXPECT_NE(broken([](AdmmOptions& o) { o.rho = 0.0; }).find("rho"), std::string::npos);
  EXPECT_NE(broken([](AdmmOptions& o) { o.rho = NAN; }).find("rho"), std::string::npos);
  EXPECT_NE(broken([](AdmmOptions& o) { o.max_inner_iterations = 0; }).find("max_inner"),
            std::string::npos);
  EXPECT_NE(broken([](AdmmOptions& o) { o.inner_tolerance = -1; }).find("inner_tolerance"),
            std::string::npos);
  EXPECT_NE(broken([](AdmmOptions& o) { o.primal_tolerance = -1; }).find("primal_tolerance"),
            std::string::npos);
  EXPECT_NE(broken([](AdmmOptions& o) { o.dual_tolerance = -1; }).find("dual_tolerance"),
            std::string::npos);
  EXPECT_NE(broken([](AdmmOptions& o) { o.rho_balance = 1; }).find("rho_balance"),
            std::string::npos);
  EXPECT_NE(broken([](AdmmOptions& o) { o.rho_factor = 0.5; }).find("rho_factor"),
            std::string::npos);
  EXPECT_NE(broken([](AdmmOptions& o) { o.time_limit_s = 0; }).find("time_limit_s"),
            std::string::npos);
  const ConvexL1Problem setup;
  const ocp::Problem problem = setup.problem();
  AdmmOptions bad;
  bad.rho = -1.0;
  EXPECT_THROW(Admm(problem, bad), std::invalid_argument);
  Admm admm(problem);
  EXPECT_THROW(admm.solve(Eigen::MatrixXd::Zero(2, setup.T + 1)), std::invalid_argument);
}

TEST(Admm, SoftThreshold) {
  EXPECT_EQ(soft_threshold(3.0, 1.0), 2.0);
  EXPECT_EQ(soft_threshold(-3.0, 1.0), -2.0);
  EXPECT_EQ(soft_threshold(0.5, 1.0), 0.0);
  EXPECT_EQ(soft_threshold(-1.0, 1.0), 0.0);
}

}  // namespace
}  // namespace tron::solvers
