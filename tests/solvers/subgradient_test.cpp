// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The subgradient method: its iterates follow y_{k+1} = y_k - s_0/sqrt(k+1) d_k exactly, and on
// a lasso it makes steady progress without reaching the optimum in 100 steps.
#include "tron/solvers/subgradient.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/core/lasso_reference.hpp"

namespace tron::solvers {
namespace {

using core::testing_support::LassoInstance;

// F(y) = (y - 2)^2 + |y|: d = 2 (y - 2) + sign(y) with sign(0) taken from the first piece (+1).
TEST(Subgradient, IteratesFollowTheStepRuleExactly) {
  core::StructuredObjective F(1);
  F.set_smooth(std::make_unique<core::QuadraticFunction>(2.0 * Eigen::MatrixXd::Ones(1, 1),
                                                         Eigen::VectorXd::Constant(1, -4.0), 4.0));
  F.add_l1(Eigen::VectorXd::Ones(1));
  SubgradientOptions o;
  o.step_initial = 0.3;
  o.max_iterations = 25;
  Subgradient method(F, o);
  const core::SolveResult r = method.solve(Eigen::VectorXd::Constant(1, -1.0));
  double y = -1.0;
  for (int k = 0; k < 25; ++k) {
    const double d = 2.0 * (y - 2.0) + (y >= 0.0 ? 1.0 : -1.0);
    y -= 0.3 / std::sqrt(k + 1.0) * d;
    EXPECT_NEAR(r.history[k + 1].objective, (y - 2.0) * (y - 2.0) + std::abs(y), 1e-13);
  }
  EXPECT_NEAR(r.y[0], y, 1e-14);
  EXPECT_EQ(r.status, core::Status::kMaxIterations);
  EXPECT_EQ(r.iterations, 25);
}

TEST(Subgradient, MakesSlowProgressOnALasso) {
  const LassoInstance lasso = LassoInstance::random(200, 20, 6);
  const core::StructuredObjective F = lasso.objective_function();
  SubgradientOptions o;
  o.step_initial = 0.05;
  o.return_best = true;
  Subgradient method(F, o);
  const core::SolveResult r = method.solve(Eigen::VectorXd::Constant(lasso.n(), 0.01));
  const double best = lasso.objective(lasso.coordinate_descent());
  EXPECT_LT(r.objective, r.initial_objective);
  EXPECT_GT(r.objective - best, 1e-8) << r.brief_report();
  for (const core::IterationRecord& rec : r.history) EXPECT_GE(rec.objective, r.objective);
}

TEST(SubgradientOptions, DefaultsValidateAndEachRuleIsEnforced) {
  EXPECT_EQ(SubgradientOptions{}.validate(), "");
  core::StructuredObjective F(2);
  F.add_l1(Eigen::Vector2d::Ones());
  auto broken = [&](auto mutate, const char* field) {
    SubgradientOptions o;
    mutate(o);
    EXPECT_NE(o.validate().find(field), std::string::npos) << field;
    EXPECT_THROW(Subgradient(F, o), std::invalid_argument);
  };
  broken([](SubgradientOptions& o) { o.max_iterations = 0; }, "max_iterations");
  broken([](SubgradientOptions& o) { o.step_initial = 0.0; }, "step_initial");
  broken([](SubgradientOptions& o) { o.step_initial = NAN; }, "step_initial");
  broken([](SubgradientOptions& o) { o.time_limit_s = 0.0; }, "time_limit_s");
  Subgradient method(F);
  EXPECT_THROW(method.solve(Eigen::Vector2d(INFINITY, 0.0)), std::invalid_argument);
}

}  // namespace
}  // namespace tron::solvers
