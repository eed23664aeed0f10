// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Numerical stress of iLQR through the public API: badly scaled costs (1e-8 .. 1e8), horizons
// 1 .. 10000, zero-weight and exactly tied max-terms, dynamics that blow up, and iteration,
// time and callback limits. Each case checks the status, finiteness and that the reported
// objective is the true objective of the returned controls; where a closed form exists
// (Riccati, soft thresholding) the optimum is checked against it.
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
#include "tron/solvers/ilqr.hpp"

namespace tron::robustness {
namespace {

using core::Status;
using solvers::Ilqr;
using solvers::IlqrOptions;
using solvers::TrajectoryResult;

// ---- badly scaled problems -------------------------------------------------------------------

// A double integrator read through the linear format, every cost weight multiplied by `scale`.
ocp::Problem scaled_double_integrator(double scale, bool l1) {
  const std::string s = std::to_string(scale);
  std::string text = R"({"horizon": 30, "x0": [1.0, -0.5],
    "A": [[1.0, 0.1], [0.0, 1.0]], "B": [[0.005], [0.1]],
    "stage": {"Q": [[S, 0], [0, S]], "R": [[S]])";
  text += l1 ? R"(, "l1_u": [S]},)" : "},";
  text += R"( "terminal": {"Q": [[S100, 0], [0, S100]]}})";
  auto replace_all = [&text](const std::string& from, const std::string& to) {
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
      text.replace(at, from.size(), to);
    }
  };
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", 100.0 * scale);
  replace_all("S100", buffer);
  std::snprintf(buffer, sizeof buffer, "%.17g", scale);
  replace_all("S", buffer);
  return io::to_problem(io::parse_linear_problem(text));
}

class ScaledCosts : public ::testing::TestWithParam<double> {};

// A linear-quadratic problem is solved by one Gauss-Newton step whatever the scale; the
// optimum scales with the weights, so J(scale) / scale is the same for every scale.
TEST_P(ScaledCosts, LinearQuadraticOptimumScalesWithTheWeights) {
  const double scale = GetParam();
  const ocp::Problem problem = scaled_double_integrator(scale, false);
  const ocp::Problem reference = scaled_double_integrator(1.0, false);
  Ilqr ilqr(problem);
  const TrajectoryResult r = ilqr.solve(Eigen::MatrixXd::Zero(1, 30));
  expect_consistent(problem, r);
  EXPECT_EQ(r.status, Status::kConverged) << r.message;
  Ilqr ilqr_reference(reference);
  const TrajectoryResult r1 = ilqr_reference.solve(Eigen::MatrixXd::Zero(1, 30));
  EXPECT_LE(relative_gap(r.objective / scale, r1.objective), 1e-8);
  // The controls do not depend on the scale.
  EXPECT_LE((r.u - r1.u).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, r1.u.cwiseAbs().maxCoeff()));
}

// With an L1 term the baseline may stop on a kink; it must still stop cleanly and never end
// above the initial guess.
TEST_P(ScaledCosts, NonSmoothBaselineStopsCleanly) {
  const double scale = GetParam();
  const ocp::Problem problem = scaled_double_integrator(scale, true);
  Ilqr ilqr(problem);
  const TrajectoryResult r = ilqr.solve(Eigen::MatrixXd::Zero(1, 30));
  expect_consistent(problem, r);
  EXPECT_TRUE(ended_normally(r.status)) << core::to_string(r.status) << ": " << r.message;
}

INSTANTIATE_TEST_SUITE_P(Robustness, ScaledCosts, ::testing::Values(1e-8, 1e-4, 1.0, 1e4, 1e8));

// Weights 1e8 and 1e-8 in the same problem (a condition number of 1e16 in the Hessian).
TEST(IlqrStress, MixedScalesInOneProblem) {
  ocp::Cost stage;
  Eigen::MatrixXd Q = Eigen::Vector2d(1e8, 1e-8).asDiagonal();
  stage.set_smooth(std::make_unique<ocp::QuadraticCost>(Q, Eigen::Vector2d(1e-8, 1e8).asDiagonal()));
  stage.add_max_terms(ocp::l1_controls(Eigen::Vector2d(1e8, 1e-8)));
  ocp::Cost terminal;
  terminal.set_smooth(std::make_unique<ocp::QuadraticCost>(Eigen::MatrixXd(1e8 * Eigen::MatrixXd::Identity(2, 2))));
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2);
  A(0, 1) = 0.1;
  const ocp::Problem problem(20, Eigen::Vector2d(1.0, 1.0),
                             std::make_unique<ocp::LinearDynamics>(A, Eigen::MatrixXd::Identity(2, 2)),
                             std::move(stage), std::move(terminal));
  Ilqr ilqr(problem);
  const TrajectoryResult r = ilqr.solve(Eigen::MatrixXd::Zero(2, 20));
  expect_consistent(problem, r);
  EXPECT_TRUE(ended_normally(r.status)) << r.message;
  EXPECT_LT(r.objective, r.initial_objective);
}

// ---- horizons ---------------------------------------------------------------------------------

class Horizons : public ::testing::TestWithParam<int> {};

// Scalar LQ problem at horizons 1 .. 10000 against the Riccati recursion's optimum.
TEST_P(Horizons, ScalarLqMatchesRiccati) {
  const int T = GetParam();
  const double a = 0.99, b = 0.5, q = 1.0, r = 0.1, qf = 10.0, x0 = 2.0;
  const ocp::Problem problem = scalar_problem(T, x0, a, b, q, r, 0.0, qf);
  IlqrOptions options;
  options.max_iterations = 20;
  Ilqr ilqr(problem, options);
  const TrajectoryResult result = ilqr.solve(Eigen::MatrixXd::Zero(1, T));
  expect_consistent(problem, result);
  EXPECT_EQ(result.status, Status::kConverged) << result.message;
  EXPECT_LE(relative_gap(result.objective, scalar_lq_optimum(T, x0, a, b, q, r, qf)), 1e-10);
}

// The same with an L1 term (non-smooth baseline): a clean stop and a consistent result.
TEST_P(Horizons, ScalarL1StopsCleanly) {
  const int T = GetParam();
  const ocp::Problem problem = scalar_problem(T, 2.0, 0.99, 0.5, 1.0, 0.1, 0.3, 10.0);
  IlqrOptions options;
  options.max_iterations = 30;
  Ilqr ilqr(problem, options);
  const TrajectoryResult result = ilqr.solve(Eigen::MatrixXd::Zero(1, T));
  expect_consistent(problem, result);
  EXPECT_TRUE(ended_normally(result.status)) << result.message;
}

INSTANTIATE_TEST_SUITE_P(Robustness, Horizons, ::testing::Values(1, 2, 10, 100, 1000, 10000));

// One step with an L1 term has a closed-form optimum (soft thresholding).
TEST(IlqrStress, OneStepL1MatchesSoftThresholding) {
  for (double w : {0.0, 0.5, 3.0, 100.0}) {
    SCOPED_TRACE(w);
    const ocp::Problem problem = scalar_problem(1, 2.0, 1.0, 1.0, 1.0, 1.0, w, 1.0);
    Ilqr ilqr(problem);
    const TrajectoryResult r = ilqr.solve(Eigen::MatrixXd::Constant(1, 1, 0.3));
    expect_consistent(problem, r);
    const auto [u, J] = one_step_l1_optimum(2.0, 1.0, 1.0, 1.0, 1.0, w, 1.0);
    // The active-piece baseline stops at a kink within its line search's resolution.
    EXPECT_LE(relative_gap(r.objective, J), 1e-6) << "u " << r.u(0, 0) << " vs " << u;
  }
}

// ---- zero weights and exact ties ---------------------------------------------------------------

// Every weight zero: the objective is 0 for any controls; the solve must stop at once, cleanly.
TEST(IlqrStress, AllWeightsZero) {
  ocp::Cost stage;
  stage.set_smooth(std::make_unique<ocp::QuadraticCost>(scalar(0.0), scalar(0.0)));
  stage.add_max_term(ocp::abs_control(0, 0.0));
  stage.add_max_term(ocp::abs_state(0, 0.0));
  stage.add_max_terms(ocp::l1_controls(Eigen::VectorXd::Zero(1)));  // adds no term
  ocp::Cost terminal;
  terminal.set_smooth(std::make_unique<ocp::QuadraticCost>(scalar(0.0)));
  const ocp::Problem problem(5, Eigen::VectorXd::Constant(1, 1.0),
                             std::make_unique<ocp::LinearDynamics>(scalar(1.0), scalar(1.0)),
                             std::move(stage), std::move(terminal));
  Ilqr ilqr(problem);
  const TrajectoryResult r = ilqr.solve(Eigen::MatrixXd::Constant(1, 5, 0.7));
  expect_consistent(problem, r);
  EXPECT_EQ(r.objective, 0.0);
  EXPECT_TRUE(ended_normally(r.status)) << r.message;
}

// Duplicated pieces tie exactly everywhere: max(w u, w u, -w u, -w u) = w|u|, and a term of
// equal constants adds its constant. The optimum is the soft-thresholding one plus T * 1.5.
TEST(IlqrStress, ExactlyTiedPieces) {
  const double w = 0.5;
  const ocp::Problem problem = tied_pieces_problem(w);
  for (double u0 : {0.0, -1.0, 0.25}) {  // 0 sits exactly on the tie of all four pieces
    SCOPED_TRACE(u0);
    Ilqr ilqr(problem);
    const TrajectoryResult r = ilqr.solve(Eigen::MatrixXd::Constant(1, 1, u0));
    expect_consistent(problem, r);
    EXPECT_TRUE(ended_normally(r.status)) << r.message;
    EXPECT_LE(relative_gap(r.objective, tied_pieces_optimum(w)), 1e-6);
  }
}

// ---- dynamics that blow up ------------------------------------------------------------------------

// The initial guess itself overflows: no finite iterate exists, so the status says
// numerical_error and the objective is +inf (never NaN, never a finite number passed off).
TEST(IlqrStress, InitialRolloutOverflowIsNumericalError) {
  const ocp::Problem problem = squaring_problem(2.0, 20, 0.0);
  ASSERT_FALSE(std::isfinite(problem.objective(Eigen::MatrixXd::Zero(1, 20))));
  Ilqr ilqr(problem);
  expect_overflow_reported(ilqr.solve(Eigen::MatrixXd::Zero(1, 20)));
}

// From a finite start near the unstable fixed point x = 1 (stable region |x| < 1), large steps
// overflow; the solver must reject them and keep the best finite iterate.
TEST(IlqrStress, OverflowingStepsAreRejected) {
  const ocp::Problem problem = squaring_problem(0.9, 12, 3.0);
  Ilqr ilqr(problem);
  const TrajectoryResult r = ilqr.solve(Eigen::MatrixXd::Zero(1, 12));
  expect_consistent(problem, r);
  EXPECT_NE(r.status, Status::kNotRun);
  EXPECT_LT(r.objective, r.initial_objective);
}

// A model that returns NaN (sqrt of a negative state): the rollout must be caught.
struct SquareRoot {
  template <class S>
  void operator()(const Eigen::Matrix<S, 1, 1>& x, const Eigen::Matrix<S, 1, 1>& u,
                  Eigen::Matrix<S, 1, 1>& next) const {
    using std::sqrt;
    next[0] = sqrt(x[0]) + u[0];
  }
};

TEST(IlqrStress, NanRolloutIsNumericalError) {
  ocp::Cost stage;
  stage.set_smooth(std::make_unique<ocp::QuadraticCost>(scalar(1.0), scalar(1.0)));
  ocp::Cost terminal;
  terminal.set_smooth(std::make_unique<ocp::QuadraticCost>(scalar(1.0)));
  const ocp::Problem problem(5, Eigen::VectorXd::Constant(1, 1.0),
                             std::make_unique<ocp::AutoDiffDynamics<SquareRoot, 1, 1>>(),
                             std::move(stage), std::move(terminal));
  Ilqr ilqr(problem);
  // u = -3 makes x_1 = -2 and x_2 = NaN.
  const TrajectoryResult r = ilqr.solve(Eigen::MatrixXd::Constant(1, 5, -3.0));
  EXPECT_EQ(r.status, Status::kNumericalError) << r.message;
  EXPECT_FALSE(std::isnan(r.objective));
  EXPECT_FALSE(std::isfinite(r.objective));
  // From a finite start the same model solves cleanly: the NaN region is never entered.
  Ilqr again(problem);
  const TrajectoryResult ok = again.solve(Eigen::MatrixXd::Zero(1, 5));
  expect_consistent(problem, ok);
}

// ---- limits -----------------------------------------------------------------------------------------

// A nonlinear problem needing many iterations, stopped after one: a partial, consistent result.
TEST(IlqrStress, IterationLimitStopsWithPartialResult) {
  const ocp::Problem problem = squaring_problem(0.5, 15, 0.9);
  IlqrOptions options;
  options.max_iterations = 1;
  Ilqr ilqr(problem, options);
  const TrajectoryResult r = ilqr.solve(Eigen::MatrixXd::Zero(1, 15));
  expect_partial_result(problem, r, Status::kMaxIterations);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_FALSE(r.history.empty());
}

TEST(IlqrStress, TimeLimitStopsWithPartialResult) {
  const ocp::Problem problem = scalar_problem(10000, 2.0, 1.0, 0.5, 1.0, 0.1, 0.3, 10.0);
  IlqrOptions options;
  options.time_limit_s = 1e-9;
  Ilqr ilqr(problem, options);
  expect_partial_result(problem, ilqr.solve(Eigen::MatrixXd::Zero(1, 10000)), Status::kTimeLimit);
}

// The callback (how SIGINT reaches a solver) stops it at the end of an iteration.
TEST(IlqrStress, CallbackStopsWithPartialResult) {
  const ocp::Problem problem = squaring_problem(0.5, 15, 0.9);
  IlqrOptions options;
  int calls = 0;
  options.callback = stop_after(2, &calls);
  Ilqr ilqr(problem, options);
  const TrajectoryResult r = ilqr.solve(Eigen::MatrixXd::Zero(1, 15));
  expect_partial_result(problem, r, Status::kUserStop);
  EXPECT_EQ(calls, 3);  // rows 0, 1 and 2
  EXPECT_LE(r.iterations, 2);
}

}  // namespace
}  // namespace tron::robustness
