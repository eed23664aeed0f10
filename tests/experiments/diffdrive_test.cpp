// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The diff-drive task: objective against the formula (hinges on the clearances written out),
// clearance of a known point, cost derivatives near and inside obstacles.
#include "experiments/diffdrive.hpp"

#include <gtest/gtest.h>

#include <random>

#include "task_checks.hpp"

namespace tron::experiments {
namespace {

double clearance(const DiffDriveTask& task, double px, double py) {
  double d = std::min({px - (-20.0) - 1.675, 20.0 - 1.675 - px, py - (-30.0) - 1.675,
                       30.0 - 1.675 - py});
  for (const Obstacle& o : DiffDriveTask::obstacles()) {
    d = std::min(d, std::hypot(px - o.centre(0), py - o.centre(1)) - 2.0 - task.robot_radius);
  }
  return d;
}

double penalty(double px, double py) {
  double p = 0.0;
  p += std::max(0.0, -10.0 * (px + 20.0 - 1.675)) + std::max(0.0, -10.0 * (20.0 - 1.675 - px));
  p += std::max(0.0, -10.0 * (py + 30.0 - 1.675)) + std::max(0.0, -10.0 * (30.0 - 1.675 - py));
  for (const Obstacle& o : DiffDriveTask::obstacles()) {
    p += std::max(0.0, -10.0 * (std::hypot(px - o.centre(0), py - o.centre(1)) - 3.675));
  }
  return p;
}

TEST(DiffDrive, ObjectiveIsTheFormula) {
  const DiffDriveTask task;
  const ocp::Problem problem = task.problem();
  EXPECT_EQ(DiffDriveTask::obstacles().size(), 11u);
  EXPECT_EQ(problem.stage_cost().num_max_terms(), 15);
  // Straight up the middle at the nominal speed: crosses the obstacles at (0,-13.5), (-2, 3).
  ocp::ControlTrajectory u(2, task.horizon);
  std::mt19937 rng(4);
  std::normal_distribution<double> normal;
  for (int t = 0; t < task.horizon; ++t) {
    u.col(t) = Eigen::Vector2d(-2.5, -2.5) + 0.05 * Eigen::Vector2d(normal(rng), normal(rng));
  }
  ocp::StateTrajectory x;
  ASSERT_TRUE(problem.rollout(u, x));
  double expected = 0.0;
  double min_d = INFINITY;
  for (int t = 0; t < task.horizon; ++t) {
    expected += 0.6 * (u.col(t) - Eigen::Vector2d(2.5, 2.5)).squaredNorm() + penalty(x(0, t), x(1, t));
  }
  for (int t = 0; t <= task.horizon; ++t) min_d = std::min(min_d, clearance(task, x(0, t), x(1, t)));
  const Eigen::Vector3d goal(0.0, 25.0, M_PI);
  expected += 30.0 * (x.col(task.horizon) - goal).squaredNorm();
  EXPECT_NEAR(problem.objective(u), expected, 1e-11 * expected);
  EXPECT_NEAR(task.min_clearance(x), min_d, 1e-12);
  EXPECT_LT(min_d, -1.0);  // this path runs through obstacles
  // The start is nearest to the bottom wall.
  EXPECT_NEAR(clearance(task, 0.0, -25.0), 30.0 - 25.0 - 1.675, 1e-12);
}

TEST(DiffDrive, CostDerivativesMatchCentralDifferences) {
  const ocp::Problem problem = DiffDriveTask{}.problem();
  // Inside the obstacle at (0, -13.5), near the one at (-2, 3), beyond the left wall, free.
  for (const Eigen::Vector3d& x : {Eigen::Vector3d(0.5, -12.0, 1.0), Eigen::Vector3d(0.2, 1.5, -2.0),
                                   Eigen::Vector3d(-19.5, 0.0, 0.3), Eigen::Vector3d(5.0, 12.0, 3.0)}) {
    test::check_cost_derivatives(problem, 7, x, Eigen::Vector2d(1.0, 3.0));
  }
  test::check_cost_derivatives(problem, problem.horizon(), Eigen::Vector3d(1.0, 20.0, 2.0),
                               Eigen::VectorXd());
}

}  // namespace
}  // namespace tron::experiments

namespace tron::experiments {
namespace {

// The bar with the task's full settings (about a second): from the task's controls at
// rest, a collision-free path (minimum clearance >= -1e-6, recomputed from the returned
// states' own rollout) whose objective is at or below 32.55 (the local optimum of the authors'
// route), below the iLQR baseline's.
TEST(DiffDrive, TronMeetsTheClearanceAndObjectiveBar) {
  const DiffDriveTask task;
  const ocp::Problem problem = task.problem();
  solvers::TronIlqr tron(problem, task.tron_options());
  const solvers::TrajectoryResult r = tron.solve(task.initial_controls());
  ASSERT_TRUE(r.usable()) << r.message;
  EXPECT_NEAR(r.objective, problem.objective(r.u), 1e-12 * r.objective);
  ocp::StateTrajectory x;
  ASSERT_TRUE(problem.rollout(r.u, x));
  EXPECT_GE(task.min_clearance(x), -1e-6) << r.brief_report();
  EXPECT_LE(r.objective, 32.55) << r.brief_report();
  solvers::Ilqr ilqr(problem, task.ilqr_options());
  EXPECT_LT(r.objective, ilqr.solve(task.initial_controls()).objective);
}

}  // namespace
}  // namespace tron::experiments

namespace tron::experiments {
namespace {

// The schedule does not ride on a lucky rounding: with eta_initial changed by a relative 1e-6
// (the size of a change in summation order inside the solver), 0.1% or 1% either way, every
// solve still ends collision-free at or below the bar (with the previous schedule, eta from 2
// times 0.7 and the library's inner tolerances, eta 2.002 ended inside the obstacles at 290.8).
TEST(DiffDrive, TronBarHoldsUnderSmallChangesOfEta) {
  const DiffDriveTask task;
  const ocp::Problem problem = task.problem();
  for (double factor : {1.0 - 1e-6, 1.0 + 1e-6, 0.999, 1.001, 0.99, 1.01}) {
    solvers::TronIlqrOptions options = task.tron_options();
    options.schedule.eta_initial *= factor;
    solvers::TronIlqr tron(problem, options);
    const solvers::TrajectoryResult r = tron.solve(task.initial_controls());
    ASSERT_TRUE(r.usable()) << r.message;
    ocp::StateTrajectory x;
    ASSERT_TRUE(problem.rollout(r.u, x));
    EXPECT_NEAR(r.objective, problem.objective(r.u), 1e-12 * r.objective);
    EXPECT_GE(task.min_clearance(x), -1e-6) << factor << ": " << r.brief_report();
    EXPECT_LE(r.objective, 32.55) << factor << ": " << r.brief_report();
  }
}

}  // namespace
}  // namespace tron::experiments
