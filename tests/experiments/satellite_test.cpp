// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The satellite task: the RK4 matrices against RK4 steps of the Clohessy-Wiltshire equations
// written out, the objective against a hand-written formula, cost derivatives.
#include "experiments/satellite.hpp"

#include <gtest/gtest.h>

#include <random>

#include "tron/ocp/integrators.hpp"
#include "task_checks.hpp"

namespace tron::experiments {
namespace {

// The Clohessy-Wiltshire equations of EXPERIMENTS.md, written out.
struct WrittenOut {
  double n, mass;
  void operator()(const Eigen::Matrix<double, 6, 1>& x,
                  const Eigen::Matrix<double, 3, 1>& u,
                  Eigen::Matrix<double, 6, 1>& xdot) const {
    xdot.head<3>() = x.tail<3>();
    xdot(3) = 2 * n * x(4) + u(0) / mass;
    xdot(4) = -2 * n * x(3) + 3 * n * n * x(1) + u(1) / mass;
    xdot(5) = -n * n * x(2) + u(2) / mass;
  }
};

TEST(Satellite, StepMatricesEqualAnRk4StepOfTheEquations) {
  const SatelliteTask task;
  const ClohessyWiltshire cw = SatelliteTask::model();
  EXPECT_NEAR(cw.mean_motion, std::sqrt(3.99e14 / (7.231e6 * 7.231e6 * 7.231e6)), 1e-18);
  Eigen::Matrix<double, 6, 6> A;
  Eigen::Matrix<double, 6, 3> B;
  cw.rk4(task.dt, A, B);
  const WrittenOut f{cw.mean_motion, cw.mass};
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 10; ++i) {
    Eigen::Matrix<double, 6, 1> x;
    Eigen::Matrix<double, 3, 1> u;
    for (int j = 0; j < 6; ++j) x(j) = normal(rng);
    for (int j = 0; j < 3; ++j) u(j) = normal(rng);
    Eigen::Matrix<double, 6, 1> next;
    const ocp::Discretization<WrittenOut, 6, 3> rk4(f, task.dt, ocp::Integrator::kRk4);
    rk4(0, x, u, next);
    EXPECT_LT((A * x + B * u - next).cwiseAbs().maxCoeff(), 1e-12 * (1 + next.norm()));
  }
}

TEST(Satellite, ProblemIsConvexLinearAndItsObjectiveIsTheFormula) {
  const SatelliteTask task;
  const ocp::Problem problem = task.problem();
  EXPECT_TRUE(problem.is_convex_linear());
  EXPECT_EQ(problem.horizon(), 100);
  const ClohessyWiltshire cw = SatelliteTask::model();
  Eigen::Matrix<double, 6, 6> A;
  Eigen::Matrix<double, 6, 3> B;
  cw.rk4(task.dt, A, B);
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  ocp::ControlTrajectory u(3, task.horizon);
  for (int t = 0; t < task.horizon; ++t) {
    for (int j = 0; j < 3; ++j) u(j, t) = (t % 3 == 0) ? 0.0 : 1e-3 * normal(rng);
  }
  double expected = 0.0;
  Eigen::Matrix<double, 6, 1> x = SatelliteTask::x0();
  for (int t = 0; t < task.horizon; ++t) {
    expected += 0.5 * u.col(t).squaredNorm() + 100.0 * u.col(t).lpNorm<1>();
    x = A * x + B * u.col(t);
  }
  expected += 0.5 * 100.0 * x.squaredNorm();
  EXPECT_NEAR(problem.objective(u), expected, 1e-12 * expected);
  EXPECT_NEAR(problem.objective(task.initial_controls()),
              problem.objective(ocp::ControlTrajectory::Ones(3, 100)), 0.0);
}

TEST(Satellite, CostDerivativesMatchCentralDifferences) {
  const ocp::Problem problem = SatelliteTask{}.problem();
  const Eigen::VectorXd x = SatelliteTask::x0();
  test::check_cost_derivatives(problem, 3, x, Eigen::Vector3d(0.2, -0.1, 0.05));
  test::check_cost_derivatives(problem, problem.horizon(), x, Eigen::VectorXd());
}

}  // namespace
}  // namespace tron::experiments

namespace tron::experiments {
namespace {

// The bar with the task's full settings (fast: well under a second): the certified
// gap, the sparsity, and weak duality bounding every baseline from below.
TEST(Satellite, TronReachesTheCertifiedOptimumWithExactZeros) {
  const SatelliteTask task;
  const ocp::Problem problem = task.problem();
  solvers::TronIlqr tron(problem, task.tron_options());
  const solvers::TrajectoryResult r = tron.solve(task.initial_controls());
  ASSERT_TRUE(std::isfinite(r.gap)) << r.message;
  EXPECT_LE(r.gap, 1e-6);
  EXPECT_LE(r.lower_bound, r.objective);
  EXPECT_NEAR(r.objective, problem.objective(r.u), 1e-12 * r.objective);
  int zeros = 0;
  for (Eigen::Index i = 0; i < r.u.size(); ++i) zeros += std::abs(r.u.data()[i]) < 1e-8;
  EXPECT_GE(zeros, 294);
  solvers::Admm admm(problem, task.admm_options());
  EXPECT_GE(admm.solve(task.initial_controls()).objective, r.lower_bound);
  solvers::Ilqr ilqr(problem, task.ilqr_options());
  EXPECT_GE(ilqr.solve(task.initial_controls()).objective, r.lower_bound);
}

}  // namespace
}  // namespace tron::experiments
