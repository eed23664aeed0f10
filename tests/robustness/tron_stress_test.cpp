// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Numerical stress of TRON-iLQR: eta down to 1e-12, costs scaled 1e-8 .. 1e8, horizons 1 ..
// 10000, zero-weight and exactly tied terms, dynamics that blow up, and iteration, time and
// callback limits. Each case checks the status, finiteness, that the reported objective is the
// true objective of the returned controls, and where a closed form exists (soft thresholding,
// Riccati) the optimum.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "stress_support.hpp"
#include "tron/core/status.hpp"
#include "tron/io/linear_problem.hpp"
#include "tron/ocp/autodiff.hpp"
#include "tron/ocp/cost.hpp"
#include "tron/ocp/linear_dynamics.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/ocp/quadratic_cost.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace tron::robustness {
namespace {

using core::Status;
using solvers::TrajectoryResult;
using solvers::TronIlqr;
using solvers::TronIlqrOptions;

// ---- eta down to 1e-12 -------------------------------------------------------------------------

class TinyEta : public ::testing::TestWithParam<double> {};

// A fixed, tiny eta (the smoothed max is then the max to 1e-12): exp must not overflow and the
// duals must not lose a weight; the one-step L1 optimum is reached.
TEST_P(TinyEta, FixedEtaReachesSoftThresholdingOptimum) {
  const double eta = GetParam();
  for (double w : {0.5, 3.0, 100.0}) {
    SCOPED_TRACE(w);
    const ocp::Problem problem = scalar_problem(1, 2.0, 1.0, 1.0, 1.0, 1.0, w, 1.0);
    TronIlqrOptions options;
    options.schedule.eta_initial = eta;
    options.schedule.eta_decrease = 1.0;
    options.schedule.eta_min = eta;
    TronIlqr solver(problem, options);
    const TrajectoryResult r = solver.solve(Eigen::MatrixXd::Constant(1, 1, 0.3));
    expect_consistent(problem, r);
    EXPECT_NE(r.status, Status::kNumericalError) << r.message;
    const double J = one_step_l1_optimum(2.0, 1.0, 1.0, 1.0, 1.0, w, 1.0).second;
    EXPECT_LE(relative_gap(r.objective, J), 1e-6) << r.message;
  }
}

// The geometric schedule down to a floor of 1e-12 on a multi-step L1 problem.
TEST_P(TinyEta, ScheduleDownToTheFloorStaysFinite) {
  const double eta = GetParam();
  const ocp::Problem problem = scalar_problem(30, 2.0, 0.99, 0.5, 1.0, 0.1, 0.3, 10.0);
  TronIlqrOptions options;
  options.schedule.eta_initial = 1.0;
  options.schedule.eta_decrease = 0.1;
  options.schedule.eta_min = eta;
  options.max_iterations = 40;
  TronIlqr solver(problem, options);
  const TrajectoryResult r = solver.solve(Eigen::MatrixXd::Zero(1, 30));
  expect_consistent(problem, r);
  EXPECT_NE(r.status, Status::kNumericalError) << r.message;
  for (const core::IterationRecord& row : r.history) {
    EXPECT_TRUE(std::isfinite(row.objective)) << row.iteration;
  }
  // Convex linear: the certificate bounds the optimum from below.
  if (std::isfinite(r.lower_bound)) {
    EXPECT_LE(r.lower_bound, r.objective + 1e-9 * std::abs(r.objective));
  }
}

INSTANTIATE_TEST_SUITE_P(Robustness, TinyEta, ::testing::Values(1e-6, 1e-9, 1e-12));

// ---- badly scaled problems ---------------------------------------------------------------------

class TronScaledCosts : public ::testing::TestWithParam<double> {};

// Scaling every weight by s scales the optimum by s: J(s)/s must agree across scales, from
// zero controls, with the default options: eta, the inner and stationarity tolerances and the
// gap's floor follow the cost scale min(1, |J|) (TronIlqrOptions::cost_scale), so the
// problem whose optimum is ~1e-7 (s = 1e-8) is solved like the unscaled one.
TEST_P(TronScaledCosts, OptimumScalesWithTheWeights) {
  const double scale = GetParam();
  auto build = [](double s) {
    char text[512];
    std::snprintf(text, sizeof text,
                  R"({"horizon": 30, "x0": [1.0, -0.5], "A": [[1.0, 0.1], [0.0, 1.0]],
                      "B": [[0.005], [0.1]], "stage": {"Q": [[%.17g, 0], [0, %.17g]],
                      "R": [[%.17g]], "l1_u": [%.17g]},
                      "terminal": {"Q": [[%.17g, 0], [0, %.17g]]}})",
                  s, s, s, s, 100 * s, 100 * s);
    return io::to_problem(io::parse_linear_problem(text));
  };
  const ocp::Problem problem = build(scale);
  const ocp::Problem reference = build(1.0);
  TronIlqr solver(problem);
  const TrajectoryResult r = solver.solve(Eigen::MatrixXd::Zero(1, 30));
  expect_consistent(problem, r);
  EXPECT_EQ(r.status, Status::kConverged) << r.message;
  TronIlqr reference_solver(reference);
  const TrajectoryResult r1 = reference_solver.solve(Eigen::MatrixXd::Zero(1, 30));
  expect_consistent(reference, r1);
  EXPECT_LE(relative_gap(r.objective / scale, r1.objective), 1e-5)
      << r.brief_report() << "\n" << r1.brief_report();
}

INSTANTIATE_TEST_SUITE_P(Robustness, TronScaledCosts, ::testing::Values(1e-8, 1e-4, 1.0, 1e4, 1e8));

// ---- horizons ------------------------------------------------------------------------------------

class TronHorizons : public ::testing::TestWithParam<int> {};

// Without max-terms TRON is iLQR on an LQ problem: the Riccati optimum at every horizon.
TEST_P(TronHorizons, ScalarLqMatchesRiccati) {
  const int T = GetParam();
  const double a = 0.99, b = 0.5, q = 1.0, r = 0.1, qf = 10.0, x0 = 2.0;
  const ocp::Problem problem = scalar_problem(T, x0, a, b, q, r, 0.0, qf);
  TronIlqrOptions options;
  options.max_iterations = 5;
  TronIlqr solver(problem, options);
  const TrajectoryResult result = solver.solve(Eigen::MatrixXd::Zero(1, T));
  expect_consistent(problem, result);
  EXPECT_NE(result.status, Status::kNumericalError) << result.message;
  EXPECT_LE(relative_gap(result.objective, scalar_lq_optimum(T, x0, a, b, q, r, qf)), 1e-9);
}

// With an L1 term, a few outer iterations at every horizon: a clean, consistent stop.
TEST_P(TronHorizons, ScalarL1StopsCleanly) {
  const int T = GetParam();
  const ocp::Problem problem = scalar_problem(T, 2.0, 0.99, 0.5, 1.0, 0.1, 0.3, 10.0);
  TronIlqrOptions options;
  options.max_iterations = T >= 1000 ? 3 : 30;
  options.max_inner_iterations = 10;
  TronIlqr solver(problem, options);
  const TrajectoryResult result = solver.solve(Eigen::MatrixXd::Zero(1, T));
  expect_consistent(problem, result);
  EXPECT_TRUE(result.status == Status::kConverged || result.status == Status::kMaxIterations)
      << core::to_string(result.status) << ": " << result.message;
}

INSTANTIATE_TEST_SUITE_P(Robustness, TronHorizons, ::testing::Values(1, 2, 10, 100, 1000, 10000));

// ---- zero weights and exact ties -----------------------------------------------------------------

TEST(TronStress, ZeroWeightTermsChangeNothing) {
  // abs terms of weight 0 (pieces 0 and 0: tied everywhere) next to a real L1 term.
  ocp::Cost stage;
  stage.set_smooth(std::make_unique<ocp::QuadraticCost>(scalar(1.0), scalar(1.0)));
  stage.add_max_term(ocp::abs_control(0, 0.0));
  stage.add_max_term(ocp::abs_state(0, 0.0));
  stage.add_max_term(ocp::abs_control(0, 0.5));
  ocp::Cost terminal;
  terminal.set_smooth(std::make_unique<ocp::QuadraticCost>(scalar(1.0)));
  terminal.add_max_term(ocp::abs_state(0, 0.0));
  const ocp::Problem problem(1, Eigen::VectorXd::Constant(1, 2.0),
                             std::make_unique<ocp::LinearDynamics>(scalar(1.0), scalar(1.0)),
                             std::move(stage), std::move(terminal));
  TronIlqr solver(problem);
  const TrajectoryResult r = solver.solve(Eigen::MatrixXd::Zero(1, 1));
  expect_consistent(problem, r);
  EXPECT_NE(r.status, Status::kNumericalError) << r.message;
  EXPECT_LE(relative_gap(r.objective, one_step_l1_optimum(2.0, 1.0, 1.0, 1.0, 1.0, 0.5, 1.0).second),
            1e-6);
}

TEST(TronStress, EveryWeightZero) {
  ocp::Cost stage;
  stage.set_smooth(std::make_unique<ocp::QuadraticCost>(scalar(0.0), scalar(0.0)));
  stage.add_max_term(ocp::abs_control(0, 0.0));
  ocp::Cost terminal;
  terminal.set_smooth(std::make_unique<ocp::QuadraticCost>(scalar(0.0)));
  const ocp::Problem problem(4, Eigen::VectorXd::Constant(1, 1.0),
                             std::make_unique<ocp::LinearDynamics>(scalar(1.0), scalar(1.0)),
                             std::move(stage), std::move(terminal));
  TronIlqr solver(problem);
  const TrajectoryResult r = solver.solve(Eigen::MatrixXd::Constant(1, 4, 0.7));
  expect_consistent(problem, r);
  EXPECT_EQ(r.objective, 0.0);
  EXPECT_NE(r.status, Status::kNumericalError) << r.message;
}

// max(w u, w u, -w u, -w u) + max(1.5, 1.5, 1.5) = w|u| + 1.5, starting exactly on the tie.
TEST(TronStress, ExactlyTiedPieces) {
  const double w = 0.5;
  const ocp::Problem problem = tied_pieces_problem(w);
  TronIlqr solver(problem);
  const TrajectoryResult r = solver.solve(Eigen::MatrixXd::Zero(1, 1));
  expect_consistent(problem, r);
  EXPECT_NE(r.status, Status::kNumericalError) << r.message;
  EXPECT_LE(relative_gap(r.objective, tied_pieces_optimum(w)), 1e-6);
}

// ---- dynamics that blow up ---------------------------------------------------------------------

// The initial guess itself overflows (stress_support.hpp).
TEST(TronStress, InitialRolloutOverflowIsNumericalError) {
  const ocp::Problem problem = squaring_problem(2.0, 20, 0.0);
  TronIlqr solver(problem);
  expect_overflow_reported(solver.solve(Eigen::MatrixXd::Zero(1, 20)));
}

TEST(TronStress, OverflowingStepsAreRejected) {
  const ocp::Problem problem = squaring_problem(0.9, 12, 3.0);
  TronIlqrOptions options;
  options.max_iterations = 30;
  TronIlqr solver(problem, options);
  const TrajectoryResult r = solver.solve(Eigen::MatrixXd::Zero(1, 12));
  expect_consistent(problem, r);
  EXPECT_LT(r.objective, r.initial_objective);
}

// ---- limits ---------------------------------------------------------------------------------------

TEST(TronStress, IterationLimitStopsWithPartialResult) {
  const ocp::Problem problem = scalar_problem(50, 2.0, 0.99, 0.5, 1.0, 0.1, 0.3, 10.0);
  TronIlqrOptions options;
  options.max_iterations = 2;
  TronIlqr solver(problem, options);
  const TrajectoryResult r = solver.solve(Eigen::MatrixXd::Zero(1, 50));
  expect_partial_result(problem, r, Status::kMaxIterations);
  EXPECT_EQ(r.iterations, 2);
}

TEST(TronStress, TimeLimitStopsWithPartialResult) {
  const ocp::Problem problem = scalar_problem(10000, 2.0, 1.0, 0.5, 1.0, 0.1, 0.3, 10.0);
  TronIlqrOptions options;
  options.time_limit_s = 1e-9;
  TronIlqr solver(problem, options);
  expect_partial_result(problem, solver.solve(Eigen::MatrixXd::Zero(1, 10000)), Status::kTimeLimit);
}

TEST(TronStress, CallbackStopsWithPartialResult) {
  const ocp::Problem problem = scalar_problem(50, 2.0, 0.99, 0.5, 1.0, 0.1, 0.3, 10.0);
  TronIlqrOptions options;
  int calls = 0;
  options.callback = stop_after(3, &calls);
  TronIlqr solver(problem, options);
  const TrajectoryResult r = solver.solve(Eigen::MatrixXd::Zero(1, 50));
  expect_partial_result(problem, r, Status::kUserStop);
  EXPECT_EQ(calls, 4);  // rows 0 .. 3
}

}  // namespace
}  // namespace tron::robustness
