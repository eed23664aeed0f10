// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// diffdrive-hard: the constraint rows are the scene's clearances (checked against the hinge
// task's own clearance function and by central differences), and the augmented Lagrangian
// with reduced settings returns a path whose clearance, recomputed from the rolled-out controls,
// is >= -tolerance, with complementary multipliers.
#include "experiments/diffdrive_hard.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tron::experiments {
namespace {

TEST(DiffDriveHard, ConstraintRowsAreTheNegatedClearances) {
  const DiffDriveHardTask task;
  const ocp::Constraints cs = task.constraints();
  ASSERT_EQ(cs.num_stage(), 1);
  ASSERT_EQ(cs.num_terminal(), 1);
  EXPECT_EQ(cs.stage_first_step(0), 1);
  const ocp::Constraint& c = cs.stage(0);
  ASSERT_EQ(c.dim(), 15);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> px(-21.0, 21.0), py(-31.0, 31.0);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d x(px(rng), py(rng), 0.3);
    Eigen::VectorXd v(15);
    c.values(4, x, Eigen::Vector2d::Zero(), v);
    // max_i (-d_i) = -min_i d_i: the hinge task's clearance of the point.
    ocp::StateTrajectory one(3, 1);
    one.col(0) = x;
    EXPECT_NEAR(-v.maxCoeff(), task.scene.min_clearance(one), 1e-12);
    // Jacobian by central differences.
    Eigen::MatrixXd cx(15, 3), cu(15, 2);
    c.jacobians(4, x, Eigen::Vector2d::Zero(), v, cx, cu);
    EXPECT_EQ(cu, Eigen::MatrixXd::Zero(15, 2));
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d p = x, m = x;
      p[i] += 1e-6;
      m[i] -= 1e-6;
      Eigen::VectorXd vp(15), vm(15);
      c.values(4, p, Eigen::Vector2d::Zero(), vp);
      c.values(4, m, Eigen::Vector2d::Zero(), vm);
      EXPECT_LE(((vp - vm) / 2e-6 - cx.col(i)).cwiseAbs().maxCoeff(), 1e-7);
    }
  }
  // The problem is the diff drive's without its 15 hinge terms.
  const ocp::Problem problem = task.problem();
  EXPECT_EQ(problem.stage_cost().num_max_terms(), 0);
  EXPECT_EQ(problem.horizon(), 150);
}

TEST(DiffDriveHard, ReducedRunClearsEveryObstacleWithinTolerance) {
  DiffDriveHardTask task;
  task.iterations = 30;
  task.inner_iterations = 30;
  task.tolerance = 1e-6;
  const ocp::Problem problem = task.problem();
  const ocp::Constraints cs = task.constraints();
  solvers::AugmentedLagrangian solver(problem, cs, task.options(solvers::AugmentedLagrangianInner::kTron));
  const solvers::TrajectoryResult r = solver.solve(task.scene.initial_controls());
  ASSERT_TRUE(r.usable()) << r.message;
  EXPECT_EQ(r.status, core::Status::kConverged) << r.message;
  ocp::StateTrajectory x;
  ASSERT_TRUE(problem.rollout(r.u, x));
  const double clearance = task.scene.min_clearance(x.rightCols(problem.horizon()));
  EXPECT_GE(clearance, -task.tolerance);
  EXPECT_NEAR(problem.objective(r.u), r.objective, 1e-9 * r.objective);
  // The hinge terms of the soft task vanish on this path: the objectives agree.
  EXPECT_NEAR(task.scene.problem().objective(r.u), r.objective, 1e-6);
  // The robot gets near the goal (it is free: nothing forces it exactly there).
  EXPECT_LT((x.col(problem.horizon()) - DiffDriveTask::goal()).norm(), 2.0);
  // Complementarity at the active contacts: lambda >= 0, |lambda c| small.
  const ocp::ConstraintValues& lambda = solver.multipliers();
  double largest = 0.0;
  for (int t = 1; t <= problem.horizon(); ++t) {
    const int i = 0;
    const auto l = lambda.at(t, i);
    Eigen::VectorXd c(15);
    cs.at(t, problem.horizon(), i).values(t, x.col(t), t < problem.horizon() ? r.u.col(t).eval() : Eigen::VectorXd(), c);
    for (int k = 0; k < 15; ++k) {
      EXPECT_GE(l[k], 0.0);
      EXPECT_LE(std::abs(l[k] * c[k]), 1e-5) << "t " << t << " row " << k;
      largest = std::max(largest, l[k]);
    }
  }
  EXPECT_GT(largest, 1e-3) << "no obstacle is touched: the constraints did nothing";
}

}  // namespace
}  // namespace tron::experiments
