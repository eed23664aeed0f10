// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The non-smooth Newton baseline: exact on smooth quadratics, and stalling with vanishing steps
// on lasso instances, well above the optimum that coordinate descent finds.
#include "tron/solvers/newton.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "tests/core/lasso_reference.hpp"

namespace tron::solvers {
namespace {

using core::testing_support::LassoInstance;

TEST(NonsmoothNewton, IsExactOnASmoothQuadratic) {
  Eigen::Matrix3d H;
  H << 4, 1, 0, 1, 3, 1, 0, 1, 2;
  const Eigen::Vector3d q(1.0, -2.0, 0.5);
  core::StructuredObjective F(3);
  F.set_smooth(std::make_unique<core::QuadraticFunction>(H, q, 0.0));
  NonsmoothNewtonOptions o;
  o.gradient_tolerance = 1e-12;
  NonsmoothNewton newton(F, o);
  const core::SolveResult r = newton.solve(Eigen::Vector3d::Zero());
  EXPECT_EQ(r.status, core::Status::kConverged) << r.message;
  EXPECT_EQ(r.iterations, 1);
  EXPECT_LT((r.y - H.llt().solve(-q)).norm(), 1e-12);
}

TEST(NonsmoothNewton, StallsAtTheKinksOfALasso) {
  const LassoInstance lasso = LassoInstance::random(200, 20, 6);
  const core::StructuredObjective F = lasso.objective_function();
  NonsmoothNewton newton(F);
  const core::SolveResult r = newton.solve(Eigen::VectorXd::Constant(lasso.n(), 0.01));
  ASSERT_TRUE(r.usable());
  const double best = lasso.objective(lasso.coordinate_descent());
  EXPECT_GT(r.objective - best, 1e-6) << r.brief_report();
  // Monotone: the line search never accepts an increase.
  for (std::size_t k = 1; k < r.history.size(); ++k) {
    EXPECT_LE(r.history[k].objective, r.history[k - 1].objective);
  }
  // Stalled: the accepted steps have collapsed, or the line search gave up.
  const bool tiny_steps = r.history.back().step_norm < 1e-8;
  EXPECT_TRUE(tiny_steps || r.status == core::Status::kLineSearchFailed) << r.message;
  EXPECT_GT(r.line_search_steps, 10 * r.iterations);
}

TEST(NonsmoothNewtonOptions, DefaultsValidateAndEachRuleIsEnforced) {
  EXPECT_EQ(NonsmoothNewtonOptions{}.validate(), "");
  core::StructuredObjective F(2);
  F.add_l1(Eigen::Vector2d::Ones());
  auto broken = [&](auto mutate, const char* field) {
    NonsmoothNewtonOptions o;
    mutate(o);
    EXPECT_NE(o.validate().find(field), std::string::npos) << field;
    EXPECT_THROW(NonsmoothNewton(F, o), std::invalid_argument);
  };
  broken([](NonsmoothNewtonOptions& o) { o.max_iterations = 0; }, "max_iterations");
  broken([](NonsmoothNewtonOptions& o) { o.armijo = 1.0; }, "armijo");
  broken([](NonsmoothNewtonOptions& o) { o.backtrack = 0.0; }, "backtrack");
  broken([](NonsmoothNewtonOptions& o) { o.max_line_search_steps = 0; }, "max_line_search_steps");
  broken([](NonsmoothNewtonOptions& o) { o.gradient_tolerance = -1.0; }, "gradient_tolerance");
  broken([](NonsmoothNewtonOptions& o) { o.regularization_initial = 0.0; },
         "regularization_initial");
  broken([](NonsmoothNewtonOptions& o) { o.regularization_increase = 0.5; },
         "regularization_increase");
  broken([](NonsmoothNewtonOptions& o) { o.time_limit_s = -1.0; }, "time_limit_s");
  NonsmoothNewton newton(F);
  EXPECT_THROW(newton.solve(Eigen::Vector3d::Zero()), std::invalid_argument);
}

}  // namespace
}  // namespace tron::solvers
