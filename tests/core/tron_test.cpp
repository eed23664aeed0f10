// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// TRON (Algorithm 1) against independent optima: cyclic coordinate descent on random lasso
// instances, the closed-form optimum and multipliers of a max of three affine pieces, and the
// KKT multipliers implied by the exact lasso solution; plus options, warm starts and statuses.
#include "tron/core/tron.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "tests/core/lasso_reference.hpp"

namespace tron::core {
namespace {

using testing_support::LassoInstance;

TronOptions lasso_options() {
  TronOptions o;  // the paper's schedule: eta_0 = 1, eta_{k+1} = 0.9 eta_k, 100 iterations
  o.max_iterations = 100;
  o.schedule.eta_initial = 1.0;
  o.schedule.eta_decrease = 0.9;
  return o;
}

void expect_lasso_solved(const LassoInstance& lasso, const SolveResult& r) {
  const Eigen::VectorXd w_star = lasso.coordinate_descent();
  const double best = lasso.objective(w_star);
  ASSERT_TRUE(r.usable());
  EXPECT_LE(r.iterations, 100);
  EXPECT_NEAR(r.objective, best, 1e-10) << r.brief_report();
  EXPECT_GE(r.objective, best - 1e-12);  // CD's point is optimal: TRON cannot beat it
  for (int i = 0; i < lasso.n(); ++i) {
    const Eigen::VectorXd& theta = r.theta[i];  // pieces (rho w_i, -rho w_i)
    if (w_star[i] == 0.0) {
      EXPECT_LT(std::abs(r.y[i]), 1e-8) << "coordinate " << i;
      // KKT: grad_i f(w*) + rho (theta_1 - theta_2) = 0 fixes the multiplier.
      const double expected = 0.5 * (1.0 - lasso.gradient(w_star)[i] / lasso.rho);
      EXPECT_NEAR(theta[0], expected, 1e-6) << "coordinate " << i;
      EXPECT_GT(theta[0], 0.0);
      EXPECT_LT(theta[0], 1.0);
    } else {
      EXPECT_NEAR(r.y[i], w_star[i], 1e-8 * std::max(1.0, std::abs(w_star[i])));
      // The dual of the active sign tends to 1.
      const int active = w_star[i] > 0.0 ? 0 : 1;
      EXPECT_GT(theta[active], 1.0 - 1e-4) << "coordinate " << i;
    }
  }
}

TEST(Tron, SolvesRandomLassoInstancesLikeCoordinateDescent) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const LassoInstance lasso = LassoInstance::random(200, 50, seed);
    const StructuredObjective F = lasso.objective_function();
    Tron tron(F, lasso_options());
    const SolveResult r = tron.solve(Eigen::VectorXd::Constant(lasso.n(), 0.01));
    int zeros = 0;
    const Eigen::VectorXd w_star = lasso.coordinate_descent();
    for (int i = 0; i < lasso.n(); ++i) zeros += w_star[i] == 0.0;
    ASSERT_GT(zeros, 5) << "instance without zeros tests nothing";
    ASSERT_LT(zeros, lasso.n() - 5);
    expect_lasso_solved(lasso, r);
  }
}

// min 1/2 |y - c|^2 + max_j a_j'y with a_j the vertices of a triangle around 0: when c lies in
// the triangle, y* = 0, F* = |c|^2 / 2 and the multipliers are c's barycentric coordinates.
// When c lies beyond vertex a_1's normal cone, y* = c - a_1 with one active piece.
TEST(Tron, MaxOfThreePiecesReachesTheClosedFormOptimumAndMultipliers) {
  Eigen::MatrixXd A(3, 2);
  A << 1.0, 0.0, -0.5, 0.8, -0.5, -0.8;
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(0.2, 0.1), Eigen::Vector2d(-0.1, -0.3)}) {
    StructuredObjective F(2);
    F.set_smooth(std::make_unique<QuadraticFunction>(Eigen::MatrixXd::Identity(2, 2), -c,
                                                     0.5 * c.squaredNorm()));
    F.add_affine_max_term(A, Eigen::Vector3d::Zero());
    Tron tron(F, TronOptions{});
    const SolveResult r = tron.solve(Eigen::Vector2d(1.0, -2.0));
    EXPECT_EQ(r.status, Status::kConverged) << r.message;
    EXPECT_NEAR(r.objective, 0.5 * c.squaredNorm(), 1e-10);
    EXPECT_LT(r.y.norm(), 1e-8);
    // Barycentric coordinates: [a_1 a_2 a_3; 1 1 1] lambda = [c; 1].
    Eigen::Matrix3d M;
    M.topRows(2) = A.transpose();
    M.row(2).setOnes();
    const Eigen::Vector3d lambda = M.lu().solve(Eigen::Vector3d(c[0], c[1], 1.0));
    EXPECT_LT((r.theta[0] - lambda).lpNorm<Eigen::Infinity>(), 1e-6);
  }
  {
    const Eigen::Vector2d c(3.0, 0.5);
    StructuredObjective F(2);
    F.set_smooth(std::make_unique<QuadraticFunction>(Eigen::MatrixXd::Identity(2, 2), -c,
                                                     0.5 * c.squaredNorm()));
    F.add_affine_max_term(A, Eigen::Vector3d::Zero());
    Tron tron(F, TronOptions{});
    const SolveResult r = tron.solve(Eigen::Vector2d::Zero());
    const Eigen::Vector2d y_star = c - A.row(0).transpose();
    const double f_star = 0.5 * (y_star - c).squaredNorm() + A.row(0).dot(y_star);
    EXPECT_NEAR(r.objective, f_star, 1e-12);
    EXPECT_LT((r.y - y_star).norm(), 1e-8);
    EXPECT_GT(r.theta[0][0], 1.0 - 1e-8);
  }
}

// A fixed eta (the exponential multiplier method) also converges: the duals, not eta -> 0,
// remove the smoothing bias.
TEST(Tron, FixedEtaConvergesThroughTheDualUpdates) {
  const LassoInstance lasso = LassoInstance::random(60, 8, 5);
  const StructuredObjective F = lasso.objective_function();
  TronOptions o;
  o.schedule.eta_decrease = 1.0;
  o.schedule.eta_initial = 0.01;
  o.schedule.eta_min = 0.01;
  o.max_iterations = 2000;
  Tron tron(F, o);
  const SolveResult r = tron.solve(Eigen::VectorXd::Zero(lasso.n()));
  EXPECT_NEAR(r.objective, lasso.objective(lasso.coordinate_descent()), 1e-9) << r.message;
  for (const IterationRecord& rec : r.history) {
    if (rec.iteration > 0) {
      EXPECT_EQ(rec.eta, 0.01);
    }
  }
}

TEST(Tron, HistoryLogAndDualsAreConsistent) {
  const LassoInstance lasso = LassoInstance::random(50, 5, 9);
  const StructuredObjective F = lasso.objective_function();
  TronOptions o = lasso_options();
  o.stationarity_tolerance = 0.0;
  o.max_iterations = 30;
  std::ostringstream log;
  o.log = &log;
  Tron tron(F, o);
  const SolveResult r = tron.solve(Eigen::VectorXd::Zero(lasso.n()));
  EXPECT_EQ(r.status, Status::kMaxIterations);
  ASSERT_EQ(r.history.size(), 31u);
  EXPECT_EQ(r.theta_history.cols(), 31);
  EXPECT_EQ(r.theta_history.rows(), F.total_pieces());
  double eta = 1.0;
  int inner = 0;
  for (int k = 1; k <= 30; ++k) {
    EXPECT_NEAR(r.history[k].eta, eta, 1e-15 * eta);
    EXPECT_NEAR(r.history[k].objective, r.history[k].objective, 0.0);
    inner += r.history[k].inner_iterations;
    eta *= 0.9;
    for (int i = 0; i < F.num_terms(); ++i) {
      EXPECT_NEAR(r.theta_history.col(k).segment(F.piece_offset(i), 2).sum(), 1.0, 1e-15);
    }
  }
  EXPECT_EQ(inner, r.inner_iterations);
  EXPECT_DOUBLE_EQ(r.history.back().objective, r.objective);
  EXPECT_DOUBLE_EQ(r.history.front().objective, r.initial_objective);
  for (int i = 0; i < F.num_terms(); ++i) {
    EXPECT_LT((r.theta_history.col(30).segment(F.piece_offset(i), 2) - r.theta[i]).norm(), 1e-15);
  }
  // 31 rows, a header before rows 0 and 20.
  int lines = 0;
  for (char ch : log.str()) lines += ch == '\n';
  EXPECT_EQ(lines, 33);
  EXPECT_NE(log.str().find("objective"), std::string::npos);
}

TEST(Tron, WarmStartFromAPreviousResultNeedsNoMoreIterations) {
  const LassoInstance lasso = LassoInstance::random(100, 20, 4);
  const StructuredObjective F = lasso.objective_function();
  TronOptions o = lasso_options();
  Tron tron(F, o);
  const SolveResult cold = tron.solve(Eigen::VectorXd::Zero(lasso.n()));
  const SolveResult warm = tron.solve(cold.y, cold.theta);
  EXPECT_LE(warm.iterations, cold.iterations);
  EXPECT_NEAR(warm.objective, cold.objective, 1e-10);
}

TEST(Tron, CallbackCanStopTheSolve) {
  const LassoInstance lasso = LassoInstance::random(30, 4, 2);
  const StructuredObjective F = lasso.objective_function();
  TronOptions o = lasso_options();
  o.callback = [](const IterationRecord& rec) { return rec.iteration < 3; };
  Tron tron(F, o);
  const SolveResult r = tron.solve(Eigen::VectorXd::Zero(lasso.n()));
  EXPECT_EQ(r.status, Status::kUserStop);
  EXPECT_EQ(r.iterations, 3);
}

TEST(Tron, NonFinitePiecesEndWithANumericalErrorAndAFiniteIterate) {
  StructuredObjective F(1);
  F.set_smooth(std::make_unique<QuadraticFunction>(Eigen::MatrixXd::Ones(1, 1),
                                                   Eigen::VectorXd::Constant(1, -5.0), 0.0));
  std::vector<std::unique_ptr<SmoothFunction>> pieces;
  pieces.push_back(std::make_unique<AffineFunction>(Eigen::VectorXd::Zero(1), 0.0));
  // NaN beyond y = 1: the iterates head for y = 5.
  pieces.push_back(make_function(
      1,
      [](const auto& y) { return y[0] > 1.0 ? std::numeric_limits<double>::quiet_NaN() : -y[0]; },
      [](const auto& y, auto g) {
        g[0] = y[0] > 1.0 ? std::numeric_limits<double>::quiet_NaN() : -1.0;
      }));
  F.add_max_term(std::move(pieces));
  Tron tron(F, TronOptions{});
  SolveResult r;
  EXPECT_NO_THROW(r = tron.solve(Eigen::VectorXd::Zero(1)));
  ASSERT_TRUE(r.usable());
  EXPECT_TRUE(r.y.allFinite());
  EXPECT_TRUE(std::isfinite(r.objective));
}

TEST(TronOptions, DefaultsValidateAndEachRuleIsEnforced) {
  EXPECT_EQ(TronOptions{}.validate(), "");
  StructuredObjective F(2);
  F.add_l1(Eigen::Vector2d::Ones());
  auto broken = [&](auto mutate, const char* field) {
    TronOptions o;
    mutate(o);
    const std::string text = o.validate();
    EXPECT_NE(text.find(field), std::string::npos) << field << ": '" << text << "'";
    EXPECT_THROW(Tron(F, o), std::invalid_argument);
  };
  broken([](TronOptions& o) { o.max_iterations = 0; }, "max_iterations");
  broken([](TronOptions& o) { o.schedule.eta_initial = 0.0; }, "eta_initial");
  broken([](TronOptions& o) { o.schedule.eta_initial = INFINITY; }, "eta_initial");
  broken([](TronOptions& o) { o.schedule.eta_decrease = 1.5; }, "eta_decrease");
  broken([](TronOptions& o) { o.schedule.eta_decrease = 0.0; }, "eta_decrease");
  broken([](TronOptions& o) { o.schedule.eta_min = 2.0; }, "eta_min");
  broken([](TronOptions& o) { o.schedule.eta_min = 0.0; }, "eta_min");
  broken([](TronOptions& o) { o.schedule.inner_tolerance_min = -1.0; }, "inner_tolerance_min");
  broken([](TronOptions& o) { o.schedule.inner_tolerance_initial = 1e-20; }, "inner_tolerance_initial");
  broken([](TronOptions& o) { o.schedule.inner_tolerance_decrease = 2.0; }, "inner_tolerance_decrease");
  broken([](TronOptions& o) { o.initial_theta = Eigen::Vector2d(0.5, 0.0); }, "initial_theta[1]");
  broken([](TronOptions& o) { o.initial_theta = Eigen::VectorXd::Ones(1); }, "initial_theta");
  broken([](TronOptions& o) { o.stationarity_tolerance = -1.0; }, "stationarity_tolerance");
  broken([](TronOptions& o) { o.time_limit_s = 0.0; }, "time_limit_s");
  broken([](TronOptions& o) { o.inner.armijo = 0.0; }, "inner: NewtonOptions::armijo");
  // initial_theta must match every term's number of pieces.
  TronOptions o;
  o.initial_theta = Eigen::Vector3d(0.2, 0.3, 0.5);
  EXPECT_THROW(Tron(F, o), std::invalid_argument);
  Tron tron(F, TronOptions{});
  EXPECT_THROW(tron.solve(Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(tron.solve(Eigen::Vector2d(NAN, 0.0)), std::invalid_argument);
  EXPECT_THROW(tron.solve(Eigen::Vector2d::Zero(), {Eigen::Vector2d(0.5, 0.5)}),
               std::invalid_argument);
  EXPECT_THROW(tron.solve(Eigen::Vector2d::Zero(),
                          {Eigen::Vector2d(0.5, 0.5), Eigen::Vector3d(0.2, 0.3, 0.5)}),
               std::invalid_argument);
}

TEST(SolveResult, BeforeASolveItSaysSo) {
  const SolveResult r;
  EXPECT_EQ(r.status, Status::kNotRun);
  EXPECT_FALSE(r.usable());
  EXPECT_TRUE(std::isnan(r.objective));
  EXPECT_NE(r.full_report().find("not_run"), std::string::npos);
}

}  // namespace
}  // namespace tron::core
