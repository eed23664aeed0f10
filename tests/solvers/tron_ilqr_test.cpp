// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// TRON-iLQR: defaults reach a certified gap <= 1e-6 on random convex linear problems (the
// optimum bracketed independently by a dense dual method), every lower bound is below the
// optimum, the satellite task's optimum passes the subgradient conditions checked directly, a
// nonlinear unicycle ends stationary and below the iLQR baseline, options are validated.
#include "tron/solvers/tron_ilqr.hpp"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "solvers/dense_convex_solver.hpp"
#include "solvers/satellite_problem.hpp"
#include "solvers/test_models.hpp"
#include "tron/core/smoothing.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/lq_certificate.hpp"
#include "tron/testing/derivative_check.hpp"

namespace tron::solvers {
namespace {

TEST(TronIlqrOptions, DefaultsAreValid) { EXPECT_EQ(TronIlqrOptions{}.validate(), ""); }

TEST(TronIlqrOptions, EachBrokenRuleIsNamed) {
  struct Case {
    const char* field;
    void (*breakit)(TronIlqrOptions&);
  };
  const Case cases[] = {
      {"max_iterations", [](TronIlqrOptions& o) { o.max_iterations = 0; }},
      {"schedule.eta_initial", [](TronIlqrOptions& o) { o.schedule.eta_initial = 0.0; }},
      {"schedule.eta_decrease", [](TronIlqrOptions& o) { o.schedule.eta_decrease = 1.5; }},
      {"schedule.eta_min", [](TronIlqrOptions& o) { o.schedule.eta_min = 2.0 * o.schedule.eta_initial; }},
      {"initial_theta[1]", [](TronIlqrOptions& o) { o.initial_theta = Eigen::Vector2d(0.5, -0.1); }},
      {"initial_theta.size()", [](TronIlqrOptions& o) { o.initial_theta = Eigen::VectorXd::Ones(1); }},
      {"schedule.inner_tolerance_initial", [](TronIlqrOptions& o) { o.schedule.inner_tolerance_initial = -1.0; o.schedule.inner_tolerance_min = -2.0; }},
      {"schedule.inner_tolerance_decrease", [](TronIlqrOptions& o) { o.schedule.inner_tolerance_decrease = 0.0; }},
      {"schedule.inner_tolerance_min", [](TronIlqrOptions& o) { o.schedule.inner_tolerance_min = 2.0 * o.schedule.inner_tolerance_initial; }},
      {"schedule.inner_tolerance_eta_ratio", [](TronIlqrOptions& o) { o.schedule.inner_tolerance_eta_ratio = -1.0; }},
      {"max_inner_iterations", [](TronIlqrOptions& o) { o.max_inner_iterations = 0; }},
      {"stationarity_tolerance", [](TronIlqrOptions& o) { o.stationarity_tolerance = -1.0; }},
      {"gap_tolerance", [](TronIlqrOptions& o) { o.gap_tolerance = std::nan(""); }},
      {"time_limit_s", [](TronIlqrOptions& o) { o.time_limit_s = -1.0; }},
      {"verbosity", [](TronIlqrOptions& o) { o.verbosity = -2; }},
      {"inner.armijo", [](TronIlqrOptions& o) { o.inner.armijo = 0.0; }},
  };
  std::mt19937 rng(1);
  const ocp::Problem problem = test::make_problem(test::random_convex(rng, 3, 2, 1, 1.0));
  for (const Case& c : cases) {
    TronIlqrOptions o;
    c.breakit(o);
    const std::string text = o.validate();
    EXPECT_NE(text.find(std::string("TronIlqrOptions::") + c.field + " = "), std::string::npos)
        << c.field << ": " << text;
    EXPECT_THROW(TronIlqr(problem, o), std::invalid_argument) << c.field;
  }
  // A theta that fits no term of the problem (its terms have 2 and 3 pieces).
  TronIlqrOptions o;
  o.initial_theta = Eigen::Vector2d(0.5, 0.5);
  EXPECT_THROW(TronIlqr(problem, o), std::invalid_argument);
}

// Defaults alone: a certified relative gap <= 1e-6, against an optimum bracketed by a dense
// dual method to 1e-11; every reported lower bound is below that optimum.
TEST(TronIlqr, DefaultsCertifyTheOptimumOfRandomConvexProblems) {
  int problems = 0;
  for (double strength : {0.1, 1.0, 10.0}) {
    for (int seed = 0; seed < 4; ++seed) {
      std::mt19937 rng(100 * seed + static_cast<int>(strength * 10));
      const int T = 6 + seed, n = 2 + seed % 2, m = 1 + seed % 2;
      const test::ConvexData d = test::random_convex(rng, T, n, m, strength, seed % 2 == 1);
      const test::DenseOptimum truth = test::solve_dense(test::condense(d));
      const double scale = std::max(1.0, std::abs(truth.upper));
      ASSERT_LE(truth.upper - truth.lower, 1e-9 * scale) << "reference not converged";
      const ocp::Problem problem = test::make_problem(d);
      TronIlqr tron(problem);
      ASSERT_TRUE(tron.certifies());
      const TrajectoryResult r = tron.solve(Eigen::MatrixXd::Zero(m, T));
      ++problems;
      EXPECT_EQ(r.status, core::Status::kConverged) << r.message;
      EXPECT_LE(r.gap, 1e-6) << r.full_report();
      EXPECT_LE(r.lower_bound, truth.upper + 1e-12 * scale);
      EXPECT_LE((r.objective - truth.lower) / scale, 1e-6) << r.full_report();
      EXPECT_GE(r.objective, truth.lower - 1e-12 * scale);
      for (const auto& row : r.history) EXPECT_LE(row.lower_bound, truth.upper + 1e-12 * scale);
      // Result contents.
      EXPECT_EQ(r.history.size(), static_cast<std::size_t>(r.iterations) + 1);
      // Every inner iteration is in some row (an outer iteration may need none: its warm start
      // can already meet a loose inner tolerance).
      int inner_in_rows = 0;
      for (const auto& row : r.history) inner_in_rows += row.inner_iterations;
      EXPECT_EQ(inner_in_rows, r.inner_iterations);
      EXPECT_GE(r.inner_iterations, 1);
      EXPECT_EQ(r.duals.flat().size(), ocp::DualWeights(problem).flat().size());
      EXPECT_NEAR(r.objective, problem.objective(r.u), 1e-12 * scale);  // an independent rollout
    }
  }
  EXPECT_EQ(problems, 12);
}

// On a problem without max-terms the bound is the LQ optimum itself.
TEST(LqCertificate, BoundOfAnLqProblemIsItsOptimum) {
  std::mt19937 rng(7);
  test::ConvexData d = test::random_convex(rng, 9, 3, 2, 1.0);
  d.stage_terms.clear();
  d.terminal_terms.clear();
  const test::Condensed c = test::condense(d);
  const double optimum = c.value(c.Hc.llt().solve(-c.gc));
  const ocp::Problem problem = test::make_problem(d);
  LqCertificate certificate(problem);
  ASSERT_TRUE(certificate.can_bound());
  ocp::DualWeights duals(problem);
  Eigen::MatrixXd u = Eigen::MatrixXd::Constant(2, 9, 0.3), x;
  ASSERT_TRUE(problem.rollout(u, x));
  const DualCheck check = certificate.evaluate(duals, x, u, true);
  EXPECT_TRUE(check.strictly_convex);
  EXPECT_NEAR(check.lower_bound, optimum, 1e-10 * std::max(1.0, std::abs(optimum)));
}

// For any duals the bound is below the objective of any controls (weak duality) and equals
// the dense Lagrangian minimum min_u 1/2 u'Hc u + gc'u + c0 + sum theta'(P'u + q).
TEST(LqCertificate, BoundIsTheDenseLagrangianMinimumForRandomDuals) {
  std::mt19937 rng(8);
  const test::ConvexData d = test::random_convex(rng, 7, 3, 2, 2.0);
  const test::Condensed c = test::condense(d);
  const ocp::Problem problem = test::make_problem(d);
  LqCertificate certificate(problem);
  ocp::DualWeights duals(problem);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  for (int trial = 0; trial < 5; ++trial) {
    for (Eigen::Index i = 0; i < duals.flat().size(); ++i) duals.flat()[i] = U(rng);
    // Normalise each term's log-weights as the solver keeps them.
    for (int t = 0; t <= d.T; ++t) {
      for (int i = 0; i < duals.num_terms(t); ++i) {
        auto l = duals.log_theta(t, i);
        l = core::log_weights(core::weights(l));
      }
    }
    Eigen::VectorXd g = c.gc;
    double c0 = c.c0;
    std::size_t r = 0;
    for (int t = 0; t <= d.T; ++t) {
      for (int i = 0; i < duals.num_terms(t); ++i, ++r) {
        const Eigen::VectorXd theta = duals.theta(t, i);
        g += c.P[r] * theta;
        c0 += c.q[r].dot(theta);
      }
    }
    const Eigen::VectorXd u_min = c.Hc.llt().solve(-g);
    const double dense = 0.5 * u_min.dot(c.Hc * u_min) + g.dot(u_min) + c0;
    Eigen::MatrixXd u = Eigen::MatrixXd::Zero(2, 7), x;
    ASSERT_TRUE(problem.rollout(u, x));
    const DualCheck check = certificate.evaluate(duals, x, u, true);
    EXPECT_NEAR(check.lower_bound, dense, 1e-10 * std::max(1.0, std::abs(dense)));
    EXPECT_LE(check.lower_bound, problem.objective(u));
  }
}

// |u| only (no control weight) with a terminal weight: the Lagrangian's LQ problem is not
// strictly convex in u, so no finite bound is claimed; TRON still stops on stationarity.
TEST(LqCertificate, NotStrictlyConvexGivesMinusInfinityAndANote) {
  const int T = 4;
  ocp::Cost stage, terminal;
  stage.add_max_term(test::abs_control(1, 1, 0, 1.0));
  terminal.set_smooth(std::make_unique<test::TestQuadratic>(Eigen::MatrixXd::Constant(1, 1, 10.0),
                                                            Eigen::VectorXd::Constant(1, -10.0)));
  const ocp::Problem problem(T, Eigen::VectorXd::Zero(1),
                             std::make_unique<test::TestLinear>(Eigen::MatrixXd::Identity(1, 1),
                                                                Eigen::MatrixXd::Identity(1, 1),
                                                                Eigen::VectorXd::Zero(1)),
                             std::move(stage), std::move(terminal));
  TronIlqrOptions o;
  o.max_iterations = 20;
  TronIlqr tron(problem, o);
  const TrajectoryResult r = tron.solve(Eigen::MatrixXd::Zero(1, T));
  EXPECT_EQ(r.lower_bound, -std::numeric_limits<double>::infinity());
  EXPECT_FALSE(r.certificate_note.empty());
  EXPECT_NE(r.full_report().find("not strictly convex"), std::string::npos);
}

// The paper's satellite task: the defaults reach the global optimum, certified, with the
// subgradient optimality conditions of the condensed problem (built independently from the
// task's data) checked directly at the returned controls.
TEST(TronIlqr, SatelliteReachesTheCertifiedSparseOptimum) {
  const ocp::Problem problem = test::satellite_problem();
  const test::ConvexData data = test::satellite_data();
  const test::Condensed c = test::condense(data);
  TronIlqr tron(problem);
  const TrajectoryResult r = tron.solve(Eigen::MatrixXd::Ones(3, 100));
  EXPECT_EQ(r.status, core::Status::kConverged) << r.message;
  EXPECT_LE(r.gap, 1e-6) << r.full_report();
  const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(r.u.data(), 300);
  EXPECT_NEAR(c.value(u), r.objective, 1e-6 * r.objective);  // condensed form rounds  // same task, two builds
  // Subgradient conditions: grad of the smooth part s = Hc u + gc; 100 sign(u_i) + s_i = 0 on
  // non-zeros, |s_i| <= 100 on zeros.
  const Eigen::VectorXd s = c.Hc * u + c.gc;
  int zeros = 0;
  for (int i = 0; i < 300; ++i) {
    if (std::abs(u[i]) < 1e-8) {
      ++zeros;
      EXPECT_LE(std::abs(s[i]), 100.0 * (1.0 + 1e-4)) << i;
    } else {
      EXPECT_NEAR(s[i] + 100.0 * (u[i] > 0 ? 1.0 : -1.0), 0.0, 1e-3) << i << " u " << u[i];
    }
  }
  EXPECT_GE(zeros, 294);
}

// The paper's satellite settings (eta = 0.1 fixed, duals 0.5, 300 iterations): every bound is
// below the optimum the defaults certify, and the objective decreases towards it.
TEST(TronIlqr, SatellitePaperSettingsStayAboveTheCertifiedOptimum) {
  const ocp::Problem problem = test::satellite_problem();
  TronIlqr reference(problem);
  const TrajectoryResult best = reference.solve(Eigen::MatrixXd::Ones(3, 100));
  ASSERT_LE(best.gap, 1e-6);
  TronIlqrOptions o;
  o.schedule.eta_initial = 0.1;
  o.schedule.eta_decrease = 1.0;
  o.initial_theta = Eigen::Vector2d(0.5, 0.5);
  o.max_iterations = 60;
  TronIlqr tron(problem, o);
  const TrajectoryResult r = tron.solve(Eigen::MatrixXd::Ones(3, 100));
  EXPECT_GE(r.objective, best.lower_bound);
  EXPECT_LE(r.lower_bound, best.objective);
  EXPECT_LT(r.objective, 1.01 * best.objective);
  EXPECT_EQ(r.final_eta, 0.1);
}

ocp::Problem unicycle_l1(int T) {
  const int n = 3, m = 2;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n + m, n + m);
  H.bottomRightCorner(m, m) = 0.1 * Eigen::MatrixXd::Identity(m, m);
  const Eigen::Vector3d goal(1.0, 0.6, 0.0);
  const Eigen::MatrixXd HT = 100.0 * Eigen::MatrixXd::Identity(n, n);
  ocp::Cost stage, terminal;
  stage.set_smooth(std::make_unique<test::TestQuadratic>(H, Eigen::VectorXd::Zero(n + m)));
  stage.add_max_term(test::abs_control(n, m, 0, 0.3));
  stage.add_max_term(test::abs_control(n, m, 1, 0.3));
  terminal.set_smooth(std::make_unique<test::TestQuadratic>(HT, -HT * goal, 0.5 * goal.dot(HT * goal)));
  return ocp::Problem(T, Eigen::Vector3d::Zero(), std::make_unique<test::TestUnicycle>(0.1),
                      std::move(stage), std::move(terminal));
}

// Nonlinear dynamics: TRON stops on its stationarity measure (gradient of the lambda-weighted
// Lagrangian through the dynamics, and complementarity) and ends below plain iLQR.
TEST(TronIlqr, UnicycleWithL1ControlsEndsStationaryAndBelowIlqr) {
  const int T = 40;
  const ocp::Problem problem = unicycle_l1(T);
  const Eigen::MatrixXd u0 = Eigen::MatrixXd::Constant(2, T, 0.2);
  TronIlqr tron(problem);
  EXPECT_FALSE(tron.certifies());
  const TrajectoryResult r = tron.solve(u0);
  EXPECT_EQ(r.status, core::Status::kConverged) << r.full_report();
  EXPECT_LE(r.stationarity, tron.options().stationarity_tolerance) << r.full_report();
  EXPECT_NE(r.message.find("stationarity"), std::string::npos) << r.message;
  EXPECT_TRUE(std::isnan(r.gap));
  IlqrOptions o;
  o.max_iterations = 500;
  Ilqr ilqr(problem, o);
  const TrajectoryResult baseline = ilqr.solve(u0);
  EXPECT_LT(r.objective, baseline.objective) << baseline.brief_report() << "\n" << r.brief_report();
  // Independently: at TRON's point, the Lagrangian gradient with the returned duals vanishes
  // (central differences of the rolled-out f + sum theta g).
  auto lagrangian = [&](const Eigen::VectorXd& v) {
    const Eigen::Map<const Eigen::MatrixXd> u(v.data(), 2, T);
    Eigen::MatrixXd x;
    problem.rollout(u, x);
    double total = 0.0;
    Eigen::VectorXd g(2);
    for (int t = 0; t < T; ++t) {
      total += problem.stage_cost().smooth()->value(t, x.col(t), u.col(t));
      for (int i = 0; i < 2; ++i) {
        problem.stage_cost().max_term(i).values(t, x.col(t), u.col(t), g);
        total += r.duals.theta(t, i).dot(g);
      }
    }
    return total + problem.terminal_cost().smooth()->value(T, x.col(T), Eigen::VectorXd(0));
  };
  const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(r.u.data(), 2 * T);
  EXPECT_LT(tron::testing::numeric_gradient(lagrangian, v).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(TronIlqr, CallbackStopsAndLogHasAGapColumn) {
  std::mt19937 rng(3);
  const ocp::Problem problem = test::make_problem(test::random_convex(rng, 8, 3, 2, 1.0));
  std::ostringstream log;
  TronIlqrOptions o;
  o.log = &log;
  int calls = 0;
  o.callback = [&](const core::IterationRecord& r) { ++calls; return r.iteration < 2; };
  TronIlqr tron(problem, o);
  const TrajectoryResult r = tron.solve(Eigen::MatrixXd::Zero(2, 8));
  EXPECT_EQ(r.status, core::Status::kUserStop);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_NE(log.str().find("gap"), std::string::npos);
  const std::string text = log.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4) << text;  // header + rows 0..2  // header + rows 0..2
}

TEST(TronIlqr, WarmStartFromItsOwnSolutionStopsAtOnce) {
  std::mt19937 rng(4);
  const ocp::Problem problem = test::make_problem(test::random_convex(rng, 8, 3, 2, 1.0));
  TronIlqr tron(problem);
  const TrajectoryResult first = tron.solve(Eigen::MatrixXd::Zero(2, 8));
  ASSERT_EQ(first.status, core::Status::kConverged);
  const TrajectoryResult again = tron.solve(first.u, first.duals);
  EXPECT_EQ(again.status, core::Status::kConverged);
  EXPECT_LE(again.iterations, 1);
  EXPECT_LE(again.gap, first.gap * 1.0001);
}

TEST(TronIlqr, BadInputIsRejected) {
  std::mt19937 rng(4);
  const ocp::Problem problem = test::make_problem(test::random_convex(rng, 8, 3, 2, 1.0));
  const ocp::Problem other = test::make_problem(test::random_convex(rng, 5, 3, 2, 1.0));
  TronIlqr tron(problem);
  EXPECT_THROW(tron.solve(Eigen::MatrixXd::Zero(2, 7)), std::invalid_argument);
  EXPECT_THROW(tron.solve(Eigen::MatrixXd::Zero(2, 8), ocp::DualWeights(other)), std::invalid_argument);
}

}  // namespace
}  // namespace tron::solvers
