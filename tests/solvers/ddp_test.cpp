// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// DDP (IlqrOptions::second_order_dynamics): on a unicycle with its second derivatives written
// out (test::TestUnicycle in solvers/test_models.hpp, checked here against central differences
// of its Jacobians), DDP and Gauss-Newton iLQR reach the same stationary point (gradient checked
// by central differences of the rolled-out objective), DDP in fewer iterations and with
// quadratic convergence at the end; the option off is Gauss-Newton bit for bit; no accepted
// step increases the objective; dynamics without second derivatives are refused; TRON passes
// the option to its inner iLQR.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "solvers/test_models.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/tron_ilqr.hpp"
#include "tron/testing/derivative_check.hpp"

namespace tron::solvers {
namespace {

using test::TestUnicycle;  // (dt, pad, second_order)

constexpr int kT = 40;
constexpr double kDt = 0.1;

// Quadratic control cost to (1, 0), a heavy terminal cost to a goal behind and beside the
// start (a large residual: large costates, so the dropped curvature matters).
ocp::Problem unicycle_problem(int pad, bool second_order, double terminal_weight = 200.0,
                              double turn_l1 = 0.0) {
  const int n = 3 + pad, m = 2;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n + m, n + m);
  H.bottomRightCorner(m, m) = Eigen::Matrix2d::Identity();
  Eigen::VectorXd h = Eigen::VectorXd::Zero(n + m);
  h(n) = -1.0;  // 1/2 (v - 1)^2 + 1/2 w^2 up to a constant
  Eigen::MatrixXd HT = Eigen::MatrixXd::Zero(n, n);
  HT.topLeftCorner(3, 3) = terminal_weight * Eigen::Matrix3d::Identity();
  Eigen::VectorXd goal = Eigen::VectorXd::Zero(n);
  goal.head(3) << -1.0, 2.0, 2.5;
  ocp::Cost stage, terminal;
  stage.set_smooth(std::make_unique<test::TestQuadratic>(H, h, 0.5));
  if (turn_l1 > 0.0) stage.add_max_term(ocp::abs_control(1, turn_l1));
  terminal.set_smooth(
      std::make_unique<test::TestQuadratic>(HT, -HT * goal, 0.5 * goal.dot(HT * goal)));
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n);
  for (int i = 3; i < n; ++i) x0(i) = 1.0;
  return ocp::Problem(kT, x0, std::make_unique<TestUnicycle>(kDt, pad, second_order),
                      std::move(stage), std::move(terminal));
}

ocp::ControlTrajectory start_controls() {
  ocp::ControlTrajectory u(2, kT);
  u.row(0).setConstant(0.5);
  u.row(1).setConstant(0.2);
  return u;
}

IlqrOptions options(bool ddp) {
  IlqrOptions o;
  o.second_order_dynamics = ddp;
  o.gradient_tolerance = 1e-10;
  o.max_iterations = 500;
  return o;
}

// Inf-norm of the central-difference gradient of the rolled-out objective at u.
double numeric_gradient_norm(const ocp::Problem& problem, const ocp::ControlTrajectory& u) {
  const int m = problem.control_dim(), T = problem.horizon();
  auto J = [&](const Eigen::VectorXd& v) {
    return problem.objective(Eigen::Map<const Eigen::MatrixXd>(v.data(), m, T).eval());
  };
  const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(u.data(), m * T);
  return testing::numeric_gradient(J, v).cwiseAbs().maxCoeff();
}

TEST(DdpModel, SecondOrderTermMatchesDifferencesOfTheJacobians) {
  const TestUnicycle model(kDt, 2, true);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-2.0, 2.0);
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd x(5), u(2), w(5);
    for (int i = 0; i < 5; ++i) x(i) = unit(rng), w(i) = 10.0 * unit(rng);
    u << unit(rng), unit(rng);
    Eigen::MatrixXd qxx = Eigen::MatrixXd::Zero(5, 5), qux = Eigen::MatrixXd::Zero(2, 5),
                    quu = Eigen::MatrixXd::Zero(2, 2);
    model.add_second_order(0, x, u, w, qxx, qux, quu);
    Eigen::Matrix<double, 7, 7> H;
    H << qxx, qux.transpose(), qux, quu;
    const auto gradient = [&](const Eigen::VectorXd& z) {
      Eigen::VectorXd next(5), g(7);
      Eigen::MatrixXd fx(5, 5), fu(5, 2);
      model.linearize(0, z.head(5), z.tail(2), next, fx, fu);
      g.head(5).noalias() = fx.transpose() * w;
      g.tail(2).noalias() = fu.transpose() * w;
      return g;
    };
    Eigen::Matrix<double, 7, 1> z;
    z << x, u;
    const auto check = testing::check_hessian_from_gradient(gradient, H, z, "w'F");
    EXPECT_TRUE(check.ok) << check.log;
  }
}

// The solver code for fixed odd (n 3, m 2) and even (n 4) sizes, and runtime sizes (n 5).
class DdpVersusGaussNewton : public ::testing::TestWithParam<int> {};

TEST_P(DdpVersusGaussNewton, SameStationaryPointInFewerIterations) {
  const ocp::Problem problem = unicycle_problem(GetParam(), true);
  Ilqr gauss_newton(problem, options(false));
  Ilqr ddp(problem, options(true));
  const TrajectoryResult gn = gauss_newton.solve(start_controls());
  const TrajectoryResult dd = ddp.solve(start_controls());
  ASSERT_EQ(gn.status, core::Status::kConverged) << gn.message;
  ASSERT_EQ(dd.status, core::Status::kConverged) << dd.message;
  // Both stationary by independent differences; the same point (a local minimum both reach
  // from this start), the same objective.
  EXPECT_LT(numeric_gradient_norm(problem, gn.u), 1e-6);
  EXPECT_LT(numeric_gradient_norm(problem, dd.u), 1e-6);
  EXPECT_LT(dd.stationarity, 1e-8);
  EXPECT_NEAR(dd.objective, gn.objective, 1e-9 * std::abs(gn.objective));
  EXPECT_LT((dd.u - gn.u).lpNorm<Eigen::Infinity>(), 1e-5);
  EXPECT_EQ(dd.objective, problem.objective(dd.u));
  // Gauss-Newton converges linearly here, DDP superlinearly: each of DDP's last three steps
  // divides the gradient by at least 100, none of Gauss-Newton's by 10.
  EXPECT_LT(dd.iterations, gn.iterations);
  ASSERT_GE(dd.history.size(), 4u);
  ASSERT_GE(gn.history.size(), 4u);
  for (std::size_t k = dd.history.size() - 3; k < dd.history.size(); ++k) {
    EXPECT_LT(dd.history[k].stationarity, 1e-2 * dd.history[k - 1].stationarity) << k;
  }
  for (std::size_t k = gn.history.size() - 3; k < gn.history.size(); ++k) {
    EXPECT_GT(gn.history[k].stationarity, 0.1 * gn.history[k - 1].stationarity) << k;
  }

  // Near the solution with no regularisation DDP is Newton's method: quadratic convergence,
  // g_{k+1} <= C g_k^2, from Gauss-Newton's eighth iterate.
  IlqrOptions near = options(false);
  near.max_iterations = 8;
  const TrajectoryResult start = Ilqr(problem, near).solve(start_controls());
  ASSERT_LT(start.stationarity, 1e-2);
  const TrajectoryResult newton = Ilqr(problem, options(true)).solve(start.u);
  ASSERT_EQ(newton.status, core::Status::kConverged) << newton.message;
  int quadratic_steps = 0;
  for (std::size_t k = 1; k < newton.history.size(); ++k) {
    const double g0 = newton.history[k - 1].stationarity, g1 = newton.history[k].stationarity;
    if (g0 < 1e-9) continue;  // the next one is at rounding level
    EXPECT_LE(g1, 10.0 * g0 * g0) << "iteration " << k << ": " << g0 << " -> " << g1;
    ++quadratic_steps;
  }
  EXPECT_GE(quadratic_steps, 2);
}

INSTANTIATE_TEST_SUITE_P(Sizes, DdpVersusGaussNewton, ::testing::Values(0, 1, 2));

// From a start where the costates are large and the curvature indefinite, every accepted DDP
// step still decreases the objective (the line search rejects the others; Levenberg-Marquardt
// takes care of indefinite Quu) and the solve ends stationary.
TEST(Ddp, AcceptedStepsDecreaseTheObjectiveFromAFarStart) {
  const ocp::Problem problem = unicycle_problem(0, true, 2000.0);
  Ilqr ddp(problem, options(true));
  ocp::ControlTrajectory u0(2, kT);
  u0.row(0).setConstant(-1.0);  // driving away from the goal, turning the wrong way
  u0.row(1).setConstant(-1.5);
  const TrajectoryResult r = ddp.solve(u0);
  ASSERT_EQ(r.status, core::Status::kConverged) << r.message;
  ASSERT_GE(r.history.size(), 3u);
  for (std::size_t k = 1; k < r.history.size(); ++k) {
    EXPECT_LT(r.history[k].objective, r.history[k - 1].objective) << "iteration " << k;
  }
  EXPECT_LT(numeric_gradient_norm(problem, r.u), 1e-5);
}

// With the option off, dynamics that have second derivatives are solved exactly as dynamics
// that do not: Gauss-Newton, bit for bit.
TEST(Ddp, OptionOffIsGaussNewtonBitForBit) {
  const ocp::Problem with = unicycle_problem(0, true);
  const ocp::Problem without = unicycle_problem(0, false);
  const TrajectoryResult a = Ilqr(with, options(false)).solve(start_controls());
  const TrajectoryResult b = Ilqr(without, options(false)).solve(start_controls());
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.objective, b.objective);
  EXPECT_EQ((a.u - b.u).lpNorm<Eigen::Infinity>(), 0.0);
}

TEST(Ddp, DynamicsWithoutSecondDerivativesAreRefused) {
  const ocp::Problem problem = unicycle_problem(0, false);
  try {
    Ilqr ilqr(problem, options(true));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("second_order_dynamics"), std::string::npos) << e.what();
  }
  TronIlqrOptions tron;
  tron.inner.second_order_dynamics = true;
  EXPECT_THROW(TronIlqr(problem, tron), std::invalid_argument);
}

// Linear dynamics have no curvature: with the option on, the LQ problem is still solved in
// one step, as with it off.
TEST(Ddp, LinearDynamicsAreSolvedAsWithoutIt) {
  std::mt19937 rng(5);
  test::ConvexData d = test::random_convex(rng, 10, 3, 2, 1.0);
  d.stage_terms.clear();
  d.terminal_terms.clear();
  const ocp::Problem problem = test::make_problem(d);
  const ocp::ControlTrajectory u0 = ocp::ControlTrajectory::Zero(2, 10);
  const TrajectoryResult on = Ilqr(problem, options(true)).solve(u0);
  const TrajectoryResult off = Ilqr(problem, options(false)).solve(u0);
  EXPECT_EQ((on.u - off.u).lpNorm<Eigen::Infinity>(), 0.0);
  EXPECT_EQ(on.iterations, off.iterations);
}

// TRON's inner iLQR runs DDP when TronIlqrOptions::inner asks for it: an L1 term on the turn
// rate, both reach the same answer, DDP in fewer inner iterations.
TEST(Ddp, TronPassesTheOptionToItsInnerSolver) {
  const ocp::Problem problem = unicycle_problem(0, true, 200.0, 0.5);
  TronIlqrOptions o;
  o.stationarity_tolerance = 1e-8;
  o.max_iterations = 100;
  const TrajectoryResult gn = TronIlqr(problem, o).solve(start_controls());
  o.inner.second_order_dynamics = true;
  const TrajectoryResult dd = TronIlqr(problem, o).solve(start_controls());
  ASSERT_EQ(gn.status, core::Status::kConverged) << gn.message;
  ASSERT_EQ(dd.status, core::Status::kConverged) << dd.message;
  EXPECT_NEAR(dd.objective, gn.objective, 1e-6 * std::abs(gn.objective));
  EXPECT_LT(dd.inner_iterations, gn.inner_iterations);
  // Gauss-Newton for the first dual update, DDP from the second: the same answer, and the
  // first outer iteration is exactly Gauss-Newton's (same inner count and objective).
  o.second_order_from_iteration = 2;
  const TrajectoryResult late = TronIlqr(problem, o).solve(start_controls());
  ASSERT_EQ(late.status, core::Status::kConverged) << late.message;
  EXPECT_NEAR(late.objective, gn.objective, 1e-6 * std::abs(gn.objective));
  ASSERT_GE(late.history.size(), 2u);
  ASSERT_GE(gn.history.size(), 2u);
  ASSERT_GE(dd.history.size(), 2u);
  EXPECT_EQ(late.history[1].inner_iterations, gn.history[1].inner_iterations);
  EXPECT_EQ(late.history[1].objective, gn.history[1].objective);
  EXPECT_NE(dd.history[1].objective, gn.history[1].objective);
  o.second_order_from_iteration = 0;
  EXPECT_NE(o.validate().find("second_order_from_iteration"), std::string::npos);
}

}  // namespace
}  // namespace tron::solvers
