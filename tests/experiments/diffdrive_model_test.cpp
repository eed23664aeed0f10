// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The diff-drive step against the closed-form arc of constant wheel speeds (local errors must
// shrink as dt^5) and its autodiff Jacobians against central differences.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "experiments/diffdrive.hpp"
#include "tron/ocp/integrators.hpp"
#include "tron/testing/derivative_check.hpp"

namespace tron::experiments {
namespace {

// Exact state after time h with constant wheel speeds: an arc of curvature omega / v.
Eigen::Vector3d exact_arc(const Eigen::Vector3d& x, const Eigen::Vector2d& u, double h) {
  const double v = 0.5 * (u(0) + u(1)), omega = (u(1) - u(0)) / 2.58;
  const double h1 = x(2) + omega * h;
  return {x(0) + v / omega * (std::sin(h1) - std::sin(x(2))),
          x(1) - v / omega * (std::cos(h1) - std::cos(x(2))), h1};
}

std::unique_ptr<ocp::Dynamics> dynamics(bool rk3, double dt) {
  return ocp::make_continuous_dynamics<3, 2>(DiffDriveKinematics{}, dt,
                                             rk3 ? ocp::Integrator::kRk3 : ocp::Integrator::kRk4);
}

double local_error(bool rk3, double dt) {
  const Eigen::Vector3d x(1.0, -2.0, 0.7);
  const Eigen::Vector2d u(1.5, 3.5);
  Eigen::VectorXd next(3);
  dynamics(rk3, dt)->step(0, x, u, next);
  return (next - exact_arc(x, u, dt)).norm();
}

TEST(DiffDriveModel, RungeKuttaOrdersAgainstTheExactArc) {
  // The task's own dynamics are these.
  EXPECT_EQ(DiffDriveTask{}.problem().state_dim(), 3);
  const double rk4_ratio = local_error(false, 1.0 / 6.0) / local_error(false, 1.0 / 12.0);
  const double rk3_ratio = local_error(true, 1.0 / 6.0) / local_error(true, 1.0 / 12.0);
  EXPECT_NEAR(rk4_ratio, 32.0, 3.0);  // local error O(dt^5)
  // With the wheel speeds held the heading is exact and the position is a quadrature of
  // cos/sin(h(t)), for which Kutta's RK3 is Simpson's rule, as RK4 is: O(dt^5) locally.
  EXPECT_NEAR(rk3_ratio, 32.0, 3.0);
  EXPECT_LT(local_error(false, 1.0 / 6.0), 1e-4);
}

TEST(DiffDriveModel, JacobiansMatchCentralDifferences) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (bool rk3 : {false, true}) {
    const auto model = dynamics(rk3, 1.0 / 6.0);
    const ocp::Dynamics& dynamics = *model;
    for (int i = 0; i < 20; ++i) {
      const Eigen::VectorXd x = Eigen::Vector3d(10 * unit(rng), 10 * unit(rng), 4 * unit(rng));
      const Eigen::VectorXd u = Eigen::Vector2d(3 * unit(rng), 3 * unit(rng));
      Eigen::VectorXd next(3);
      Eigen::MatrixXd fx(3, 3), fu(3, 2);
      dynamics.linearize(0, x, u, next, fx, fu);
      auto f = [&](const Eigen::VectorXd& xv, const Eigen::VectorXd& uv) {
        Eigen::VectorXd out(3);
        dynamics.step(0, xv, uv, out);
        return out;
      };
      EXPECT_EQ(next, f(x, u));
      auto cx = testing::check_jacobian([&](const Eigen::VectorXd& v) { return f(v, u); }, fx, x,
                                        "fx");
      auto cu = testing::check_jacobian([&](const Eigen::VectorXd& v) { return f(x, v); }, fu, u,
                                        "fu");
      EXPECT_TRUE(cx.ok) << cx.log;
      EXPECT_TRUE(cu.ok) << cu.log;
    }
  }
}

// The analytic step the task uses: the same map and Jacobians as autodiff through RK4 and
// through Kutta's RK3 of DiffDriveKinematics (to rounding), and Jacobians against central
// differences.
TEST(DiffDriveModel, AnalyticStepIsTheRungeKuttaStep) {
  const DiffDriveDynamics analytic(1.0 / 6.0);
  const auto rk4 = dynamics(false, 1.0 / 6.0);
  const auto rk3 = dynamics(true, 1.0 / 6.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const Eigen::VectorXd x = Eigen::Vector3d(20 * unit(rng), 30 * unit(rng), 7 * unit(rng));
    const Eigen::VectorXd u = Eigen::Vector2d(5 * unit(rng), 5 * unit(rng));
    Eigen::VectorXd next(3), next_ad(3), next_step(3);
    Eigen::MatrixXd fx(3, 3), fu(3, 2), fx_ad(3, 3), fu_ad(3, 2);
    analytic.linearize(0, x, u, next, fx, fu);
    analytic.step(0, x, u, next_step);
    EXPECT_EQ(next, next_step);
    for (const ocp::Dynamics* reference : {rk4.get(), rk3.get()}) {
      reference->linearize(0, x, u, next_ad, fx_ad, fu_ad);
      EXPECT_LT((next - next_ad).cwiseAbs().maxCoeff(), 1e-12) << i;
      EXPECT_LT((fx - fx_ad).cwiseAbs().maxCoeff(), 1e-12) << i;
      EXPECT_LT((fu - fu_ad).cwiseAbs().maxCoeff(), 1e-12) << i;
    }
    auto f = [&](const Eigen::VectorXd& xv, const Eigen::VectorXd& uv) {
      Eigen::VectorXd out(3);
      analytic.step(0, xv, uv, out);
      return out;
    };
    auto cx = testing::check_jacobian([&](const Eigen::VectorXd& v) { return f(v, u); }, fx, x, "fx");
    auto cu = testing::check_jacobian([&](const Eigen::VectorXd& v) { return f(x, v); }, fu, u, "fu");
    EXPECT_TRUE(cx.ok) << cx.log;
    EXPECT_TRUE(cu.ok) << cu.log;
  }
  // The task's problem steps with it (either rk3 setting), and the copy is a copy.
  for (bool rk3_flag : {false, true}) {
    DiffDriveTask task;
    task.rk3 = rk3_flag;
    const ocp::Problem problem = task.problem();
    const Eigen::VectorXd x = Eigen::Vector3d(1.0, -3.0, 2.0), u = Eigen::Vector2d(0.5, 2.0);
    Eigen::VectorXd a(3), b(3);
    problem.dynamics().step(0, x, u, a);
    rk4->step(0, x, u, b);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-12);
  }
  const auto copy = analytic.clone();
  EXPECT_EQ(copy->state_dim(), 3);
  EXPECT_EQ(copy->control_dim(), 2);
  EXPECT_THROW(DiffDriveDynamics(0.0), std::invalid_argument);
  EXPECT_THROW(DiffDriveDynamics(0.1, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace tron::experiments
