// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// TRON-iLQR's outer loop: the best true-objective iterate is what is returned (a nonlinear
// problem with a state-only hinge at a fixed eta, whose later iterates drift away from it);
// costs scaled by 1e-8 and 1e8 are solved like the unscaled problem (eta and the tolerances
// follow the cost scale), checked against an independent dense solution and the certificate;
// the reported objective is the true objective of the returned controls however the solve
// stops, also when the solver and its result are reused.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "ocp/models.hpp"
#include "solvers/dense_convex_solver.hpp"
#include "solvers/satellite_problem.hpp"
#include "solvers/test_models.hpp"
#include "tron/ocp/autodiff.hpp"
#include "tron/ocp/integrators.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/quadratic_cost.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace tron::solvers {
namespace {

// rho max(0, clearance - |p - c|): a hinge on the state alone.
struct Disc {
  double cx, cy, clearance, rho;
  template <class S>
  void operator()(const Eigen::Matrix<S, 3, 1>& x, const Eigen::Matrix<S, 0, 1>&,
                  Eigen::Matrix<S, 2, 1>& g) const {
    using std::sqrt;
    const S dx = x[0] - cx, dy = x[1] - cy;
    g[0] = S(0.0);
    g[1] = rho * (clearance - sqrt(dx * dx + dy * dy));
  }
};

// The unicycle of examples/unicycle_l1.cpp: around a disc to a goal pose, L1 on the controls.
ocp::Problem unicycle_around_a_disc(int T) {
  ocp::Cost stage;
  stage.set_smooth(std::make_unique<ocp::QuadraticCost>(Eigen::MatrixXd::Zero(3, 3),
                                                        0.1 * Eigen::MatrixXd::Identity(2, 2)));
  stage.add_max_terms(ocp::l1_controls(Eigen::Vector2d(0.5, 0.5)));
  stage.add_max_term(ocp::make_autodiff_max_term<3, 0, 2>(Disc{1.5, 0.2, 0.6, 20.0}));
  const Eigen::Vector3d goal(3.0, 1.0, 0.0);
  auto arrival = std::make_unique<ocp::QuadraticCost>(50.0 * Eigen::MatrixXd::Identity(3, 3));
  arrival->set_state_reference(goal);
  ocp::Cost terminal;
  terminal.set_smooth(std::move(arrival));
  return ocp::Problem(T, Eigen::Vector3d::Zero(),
                      ocp::make_continuous_dynamics<3, 2>(ocp::test_models::UnicycleOde(), 0.1,
                                                         ocp::Integrator::kRk4),
                      std::move(stage), std::move(terminal));
}

// Its start (straight at 0.5 m/s, through the disc) and the example's fixed eta = 0.1.
ocp::ControlTrajectory straight_ahead(int T) {
  ocp::ControlTrajectory u0 = ocp::ControlTrajectory::Zero(2, T);
  u0.row(0).setConstant(0.5);
  return u0;
}

TronIlqrOptions fixed_eta(int max_iterations) {
  TronIlqrOptions options;
  options.max_iterations = max_iterations;
  options.schedule.eta_initial = 0.1;
  options.schedule.eta_decrease = 1.0;
  return options;
}

// At a fixed eta the outer iterates of this problem do not decrease the true objective
// monotonically: the returned iterate must be the best one of the history, consistent with
// its controls, and below the iLQR baseline.
TEST(TronOuterLoop, ReturnsTheBestTrueObjectiveIterate) {
  const int T = 60;
  const ocp::Problem problem = unicycle_around_a_disc(T);
  const ocp::ControlTrajectory u0 = straight_ahead(T);
  TronIlqr tron(problem, fixed_eta(100));
  const TrajectoryResult r = tron.solve(u0);
  ASSERT_TRUE(r.usable()) << r.message;
  ASSERT_EQ(r.history.size(), static_cast<std::size_t>(r.iterations) + 1);

  double lowest = INFINITY;
  for (const core::IterationRecord& row : r.history) lowest = std::min(lowest, row.objective);
  // The run does drift: the last iterate is clearly worse than the best one (otherwise this
  // test would not exercise the bookkeeping).
  ASSERT_GT(r.history.back().objective, lowest * (1.0 + 1e-3)) << r.full_report();
  ASSERT_GE(r.best_iteration, 0);
  ASSERT_LE(r.best_iteration, r.iterations);
  EXPECT_LT(r.best_iteration, r.iterations);
  EXPECT_NEAR(r.objective, lowest, 1e-12 * lowest);
  EXPECT_NEAR(r.history[r.best_iteration].objective, r.objective, 1e-12 * lowest);
  // The returned controls are that iterate: an independent rollout gives its objective, and
  // x is the rollout of u.
  EXPECT_NEAR(problem.objective(r.u), r.objective, 1e-12 * r.objective);
  ocp::StateTrajectory x;
  ASSERT_TRUE(problem.rollout(r.u, x));
  EXPECT_LT((x - r.x).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NE(r.message.find("returning iteration"), std::string::npos) << r.message;
  // Better than the paper's baseline from the same start.
  Ilqr ilqr(problem);
  EXPECT_LT(r.objective, ilqr.solve(u0).objective);
}

// Never above the initial guess: started at the best iterate with its duals, the solve keeps
// it even if every new iterate is worse.
TEST(TronOuterLoop, NeverReturnsWorseThanTheInitialGuess) {
  const int T = 60;
  const ocp::Problem problem = unicycle_around_a_disc(T);
  ocp::ControlTrajectory u0 = straight_ahead(T);
  TronIlqr tron(problem, fixed_eta(8));
  for (int k = 0; k < 3; ++k) {
    const TrajectoryResult r = tron.solve(u0);
    EXPECT_LE(r.objective, r.initial_objective);
    EXPECT_NEAR(problem.objective(r.u), r.objective, 1e-12 * r.objective);
    if (r.best_iteration == 0) {
      EXPECT_LT((r.u - u0).cwiseAbs().maxCoeff(), 1e-15);
    }
    u0 = r.u;
  }
}

// ---- scale ---------------------------------------------------------------------------------

test::ConvexData scaled(test::ConvexData d, double s) {
  d.H *= s;
  d.h *= s;
  d.HT *= s;
  d.hT *= s;
  for (auto* terms : {&d.stage_terms, &d.terminal_terms}) {
    std::vector<test::TestAffineMax> out;
    for (const auto& term : *terms) out.emplace_back(s * term.Ax(), s * term.Au(), s * term.b());
    terms->swap(out);
  }
  return d;
}

// Every cost multiplied by s multiplies the optimum by s. Small costs (s = 1e-8) are solved with
// the default options (the automatic cost scale follows the objective below 1); large ones
// with cost_scale = s (the automatic scale stays 1 above an objective of 1, so the defaults'
// eta would be 1e-8 of the costs there). Either way the same relative accuracy as unscaled:
// checked against a dense dual solution of the unscaled problem (times s) and against TRON's
// own certificate. With the defaults at s = 1e8 a solve may not converge, but never reports
// converged short of the optimum.
TEST(TronOuterLoop, ScaledCostsReachTheScaledOptimum) {
  for (int seed = 0; seed < 3; ++seed) {
    std::mt19937 rng(7 + seed);
    const int T = 8, n = 2 + seed % 2, m = 1 + seed % 2;
    const test::ConvexData d = test::random_convex(rng, T, n, m, 1.0, seed == 1);
    const test::DenseOptimum truth = test::solve_dense(test::condense(d));
    const double optimum = truth.upper;
    ASSERT_LE(truth.upper - truth.lower, 1e-9 * std::max(1.0, std::abs(optimum)));
    for (double s : {1e-8, 1.0, 1e8}) {
      SCOPED_TRACE(testing::Message() << "seed " << seed << ", scale " << s);
      const ocp::Problem problem = test::make_problem(scaled(d, s));
      TronIlqrOptions options;
      if (s > 1.0) {
        TronIlqrOptions short_run;
        short_run.max_iterations = 40;
        const TrajectoryResult defaults =
            TronIlqr(problem, short_run).solve(Eigen::MatrixXd::Zero(m, T));
        if (defaults.status == core::Status::kConverged) {
          EXPECT_LE(std::abs(defaults.objective / s - optimum), 1e-6 * std::abs(optimum));
        }
        options.cost_scale = s;
      }
      TronIlqr tron(problem, options);
      const TrajectoryResult r = tron.solve(Eigen::MatrixXd::Zero(m, T));
      EXPECT_EQ(r.status, core::Status::kConverged) << r.full_report();
      EXPECT_LE(r.gap, 1e-6) << r.full_report();
      EXPECT_LE(std::abs(r.objective / s - optimum), 1e-6 * std::abs(optimum)) << r.full_report();
      EXPECT_LE(r.lower_bound / s, optimum + 1e-9 * std::abs(optimum));
      EXPECT_NEAR(problem.objective(r.u), r.objective, 1e-12 * std::abs(r.objective));
      if (s < 1.0) {  // eta followed the costs down
        EXPECT_LT(r.final_eta, 1e-3 * std::abs(r.objective));
        EXPECT_LT(r.cost_scale, 1e-6);
      }
    }
  }
}

// The satellite (its initial guess 15 orders of magnitude above the optimum) with every cost
// times 1e-8 (defaults: the cost scale adapts as the objective falls below 1) and 1e8
// (cost_scale = 1e8): the certified optimum of the unscaled task, times s, and its sparsity.
TEST(TronOuterLoop, ScaledSatelliteReachesTheCertifiedSparseOptimum) {
  const test::ConvexData d = test::satellite_data();
  const Eigen::MatrixXd u0 = Eigen::MatrixXd::Ones(3, d.T);
  const ocp::Problem reference = test::make_problem(d);
  TronIlqr reference_solver(reference);
  const TrajectoryResult r1 = reference_solver.solve(u0);
  ASSERT_LE(r1.gap, 1e-6) << r1.full_report();
  for (double s : {1e-8, 1e8}) {
    SCOPED_TRACE(s);
    const ocp::Problem problem = test::make_problem(scaled(d, s));
    TronIlqrOptions options;
    if (s > 1.0) options.cost_scale = s;
    TronIlqr tron(problem, options);
    const TrajectoryResult r = tron.solve(u0);
    EXPECT_EQ(r.status, core::Status::kConverged) << r.full_report();
    EXPECT_LE(r.gap, 1e-6) << r.full_report();
    // Both certified: each objective is within its gap of the common optimum.
    EXPECT_LE(std::abs(r.objective / s - r1.objective), 2e-6 * r1.objective);
    EXPECT_LE(r.lower_bound / s, r1.objective * (1.0 + 1e-12));
    EXPECT_LE(r1.lower_bound, r.objective / s * (1.0 + 1e-12));
    int zeros = 0;
    for (Eigen::Index i = 0; i < r.u.size(); ++i) zeros += std::abs(r.u.data()[i]) < 1e-8;
    EXPECT_GE(zeros, 294);
  }
}

TEST(TronOuterLoop, CostScaleRules) {
  TronIlqrOptions o;
  EXPECT_EQ(tron_cost_scale(o, 5.0), 1.0);
  EXPECT_EQ(tron_cost_scale(o, -3e-7), 3e-7);
  EXPECT_EQ(tron_cost_scale(o, 0.0), 1e-30);
  EXPECT_EQ(tron_cost_scale(o, INFINITY), 1.0);
  o.cost_scale = 1.0;  // the absolute units of earlier versions
  EXPECT_EQ(tron_cost_scale(o, 3e-7), 1.0);
  EXPECT_NEAR(tron_relative_gap(2e-7, 1e-7, 1e-7), 0.5, 1e-15);
  EXPECT_NEAR(tron_relative_gap(2e-7, 1e-7, 1.0), 1e-7, 1e-20);
  EXPECT_EQ(tron_relative_gap(1.0, 1.0, 1.0), 0.0);
  EXPECT_TRUE(std::isnan(tron_relative_gap(1.0, NAN, 1.0)));
  o.cost_scale = -1.0;
  EXPECT_NE(o.validate().find("TronIlqrOptions::cost_scale = "), std::string::npos);
}

// ---- the reported objective is the returned controls' ----------------------------------------

// However the solve ends (iteration limit, callback, time limit, convergence), and when one
// solver and one result are reused across solves: objective == J(u), x == rollout(u).
TEST(TronOuterLoop, ObjectiveIsTheReturnedControlsObjectiveForEveryStop) {
  std::mt19937 rng(21);
  const ocp::Problem problem = test::make_problem(test::random_convex(rng, 12, 3, 2, 1.0));
  const Eigen::MatrixXd u0 = Eigen::MatrixXd::Constant(2, 12, 0.7);
  auto check = [&](const TrajectoryResult& r) {
    ASSERT_TRUE(r.usable()) << r.message;
    EXPECT_TRUE(std::isfinite(r.objective));
    EXPECT_NEAR(problem.objective(r.u), r.objective, 1e-12 * std::max(1.0, std::abs(r.objective)))
        << r.message;
    ocp::StateTrajectory x;
    ASSERT_TRUE(problem.rollout(r.u, x));
    EXPECT_LT((x - r.x).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE(r.objective, r.initial_objective);
    EXPECT_GE(r.gap, 0.0);
  };
  TronIlqrOptions limited;
  limited.max_iterations = 1;
  TronIlqrOptions stopped;
  stopped.callback = [](const core::IterationRecord& row) { return row.iteration < 2; };
  TronIlqrOptions timed;
  timed.time_limit_s = 1e-9;
  TrajectoryResult reused;
  for (const TronIlqrOptions& o : {TronIlqrOptions{}, limited, stopped, timed}) {
    TronIlqr tron(problem, o);
    const TrajectoryResult r = tron.solve(u0);
    check(r);
    tron.solve(u0, reused);  // a result of another solver's solve, reused
    check(reused);
    EXPECT_EQ(reused.objective, r.objective);
    TronIlqr moved = std::move(tron);
    check(moved.solve(u0));
  }
}

}  // namespace
}  // namespace tron::solvers
