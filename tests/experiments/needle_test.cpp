// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The needle task: its objective against the formula of EXPERIMENTS.md evaluated by hand,
// cost derivatives against central differences.
#include "experiments/needle.hpp"

#include <gtest/gtest.h>

#include <random>

#include "task_checks.hpp"
#include "tron/ocp/dual_weights.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/smoothed_objective.hpp"

namespace tron::experiments {
namespace {

double barrier(const Eigen::Vector3d& p) {
  double b = 0.0;
  for (int i = 0; i < 3; ++i) b += std::exp(-(p(i) + 3.0)) + std::exp(-(3.0 - p(i)));
  return b;
}

TEST(Needle, ObjectiveIsTheFormula) {
  const NeedleTask task;
  const ocp::Problem problem = task.problem();
  std::mt19937 rng(2);
  std::normal_distribution<double> normal;
  ocp::ControlTrajectory u = task.initial_controls();
  for (int t = 0; t < task.horizon; ++t) u.col(t) += 0.3 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
  const Eigen::Vector3d ubar(0.9, 0.0, 1.0);
  const Eigen::Vector3d R(1.5, 0.5, 1.0);
  Eigen::Matrix<double, 6, 1> x;
  x << 0, 0, -2.8, 0, 0, 0;
  Eigen::Matrix<double, 6, 1> goal;
  goal << -1.5, -1.5, 2.8, 0, 0, 0;
  NeedleModel model;
  double expected = 0.0;
  for (int t = 0; t < task.horizon; ++t) {
    const Eigen::Vector3d du = u.col(t) - ubar;
    expected += 0.5 * du.dot(R.cwiseProduct(du)) + 10.0 * std::abs(u(1, t));
    if (t > 0) expected += barrier(x.head<3>());
    Eigen::Matrix<double, 6, 1> next;
    model(x, Eigen::Vector3d(u.col(t)), next);
    x = next;
  }
  expected += 0.5 * 100.0 * (x - goal).squaredNorm();
  EXPECT_NEAR(problem.objective(u), expected, 1e-11 * expected);
  // The start: controls (0.45, 0, 0) drive straight up the z axis.
  const ocp::ControlTrajectory u0 = task.initial_controls();
  ocp::StateTrajectory x0;
  ASSERT_TRUE(problem.rollout(u0, x0));
  EXPECT_NEAR(x0(2, task.horizon), -2.8 + 0.45 * 0.1 * task.horizon, 1e-12);
  EXPECT_NEAR(x0.bottomRows(3).cwiseAbs().maxCoeff(), 0.0, 1e-15);
}

TEST(Needle, CostDerivativesMatchCentralDifferences) {
  const ocp::Problem problem = NeedleTask{}.problem();
  Eigen::VectorXd x(6);
  x << 0.3, -0.7, 1.9, 0.2, -0.4, 0.1;
  for (int t : {0, 1, 50}) test::check_cost_derivatives(problem, t, x, Eigen::Vector3d(0.8, 0.3, 0.9));
  test::check_cost_derivatives(problem, problem.horizon(), x, Eigen::VectorXd());
  int index = -1;
  double weight = 0.0;
  ASSERT_EQ(problem.stage_cost().num_max_terms(), 1);
  EXPECT_TRUE(problem.stage_cost().max_term(0).is_control_l1(&index, &weight));
  EXPECT_EQ(index, 1);
  EXPECT_EQ(weight, 10.0);
}

}  // namespace
}  // namespace tron::experiments

namespace tron::experiments {
namespace {

// The bar with the task's full settings (under a second): objective (all 100 steps'
// |w| counted) at or below 129.04 and at least 90 spin rates below 1e-8.
TEST(Needle, TronMeetsTheObjectiveAndSparsityBar) {
  const NeedleTask task;
  const ocp::Problem problem = task.problem();
  solvers::TronIlqr tron(problem, task.tron_options());
  const solvers::TrajectoryResult r = tron.solve(task.initial_controls());
  EXPECT_NEAR(r.objective, problem.objective(r.u), 1e-12 * r.objective);
  EXPECT_LE(r.objective, 129.04);
  int zeros = 0;
  for (int t = 0; t < task.horizon; ++t) zeros += std::abs(r.u(1, t)) < 1e-8;
  EXPECT_GE(zeros, 90);
}

// DDP (the closed-form curvature in the backward pass) and Gauss-Newton minimise the same
// smoothed problem (uniform duals, eta 0.2, from the task's solution so that both stay in one
// basin) to the same stationary point: the curvature changes the path, not the answer, and
// DDP needs fewer iterations for it.
TEST(Needle, DdpAndGaussNewtonReachTheSameInnerSolution) {
  const NeedleTask task;
  const ocp::Problem problem = task.problem();
  const ocp::ControlTrajectory start =
      solvers::TronIlqr(problem, task.tron_options()).solve(task.initial_controls()).u;
  const ocp::DualWeights duals(problem);
  solvers::SmoothedObjective smoothed(problem, duals, 0.2);
  const auto minimise = [&](bool ddp, ocp::ControlTrajectory& u, double* value) {
    solvers::IlqrOptions options;
    options.second_order_dynamics = ddp;
    solvers::Ilqr ilqr(problem, smoothed, options);
    ocp::StateTrajectory x;
    double gradient = 0.0;
    core::Status status = core::Status::kNotRun;
    const int iterations = ilqr.minimize(u, x, 1e-8, 5000, &gradient, &status);
    EXPECT_EQ(status, core::Status::kConverged) << "ddp " << ddp;
    // DDP converges superlinearly to the tolerance; Gauss-Newton, linear, stalls (relative
    // decrease at rounding level) a little above it.
    EXPECT_LE(gradient, ddp ? 1e-8 : 1e-5) << "ddp " << ddp;
    *value = ilqr.last_objective();
    return iterations;
  };
  ocp::ControlTrajectory u_ddp = start, u_gn = start;
  double value_ddp = 0.0, value_gn = 0.0;
  const int ddp_iterations = minimise(true, u_ddp, &value_ddp);
  const int gn_iterations = minimise(false, u_gn, &value_gn);
  EXPECT_GT((u_ddp - start).lpNorm<Eigen::Infinity>(), 1e-3);  // a different problem's point
  EXPECT_LT(ddp_iterations, gn_iterations);
  EXPECT_NEAR(value_ddp, value_gn, 1e-10 * std::abs(value_gn));
  EXPECT_LT((u_ddp - u_gn).lpNorm<Eigen::Infinity>(), 1e-4);
}

}  // namespace
}  // namespace tron::experiments
