// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// iLQR: one-step exactness on LQ problems (against the dense condensed solution), stopping
// rules and statuses, callbacks, logs, non-finite handling, the active-piece baseline.
#include "tron/solvers/ilqr.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <sstream>

#include "solvers/test_models.hpp"
#include "tron/solvers/active_piece_objective.hpp"
#include "tron/testing/derivative_check.hpp"

namespace tron::solvers {
namespace {

using test::ConvexData;

ConvexData lq_data(int seed, int T, int n, int m) {
  std::mt19937 rng(seed);
  ConvexData d = test::random_convex(rng, T, n, m, 1.0);
  d.stage_terms.clear();
  d.terminal_terms.clear();
  return d;
}

TEST(IlqrOptions, DefaultsAreValid) { EXPECT_EQ(IlqrOptions{}.validate(), ""); }

TEST(IlqrOptions, EachBrokenRuleIsNamed) {
  struct Case {
    const char* field;
    void (*breakit)(IlqrOptions&);
  };
  const Case cases[] = {
      {"max_iterations", [](IlqrOptions& o) { o.max_iterations = 0; }},
      {"gradient_tolerance", [](IlqrOptions& o) { o.gradient_tolerance = -1.0; }},
      {"relative_decrease_tolerance", [](IlqrOptions& o) { o.relative_decrease_tolerance = -1e-3; }},
      {"time_limit_s", [](IlqrOptions& o) { o.time_limit_s = 0.0; }},
      {"regularization_min", [](IlqrOptions& o) { o.regularization_min = 0.0; }},
      {"regularization_max", [](IlqrOptions& o) { o.regularization_max = 1e-9; }},
      {"regularization_initial", [](IlqrOptions& o) { o.regularization_initial = -1.0; }},
      {"regularization_increase", [](IlqrOptions& o) { o.regularization_increase = 1.0; }},
      {"regularization_decrease", [](IlqrOptions& o) { o.regularization_decrease = 1.0; }},
      {"armijo", [](IlqrOptions& o) { o.armijo = 1.5; }},
      {"backtrack", [](IlqrOptions& o) { o.backtrack = 0.0; }},
      {"max_line_search_steps", [](IlqrOptions& o) { o.max_line_search_steps = 0; }},
      {"verbosity", [](IlqrOptions& o) { o.verbosity = -1; }},
  };
  const ocp::Problem problem = test::make_problem(lq_data(1, 3, 2, 1));
  for (const Case& c : cases) {
    IlqrOptions o;
    c.breakit(o);
    const std::string text = o.validate();
    EXPECT_NE(text.find(std::string("IlqrOptions::") + c.field + " = "), std::string::npos)
        << c.field << ": " << text;
    EXPECT_EQ(text.find('\n'), std::string::npos) << "exactly one broken rule: " << text;
    EXPECT_THROW(Ilqr(problem, o), std::invalid_argument) << c.field;
  }
}

// On an LQ problem one Gauss-Newton step is exact: iLQR converges in one iteration to the
// minimiser of the condensed quadratic, computed here by a dense Cholesky solve.
TEST(Ilqr, LinearQuadraticConvergesInOneIterationToTheDenseSolution) {
  for (int seed = 0; seed < 5; ++seed) {
    const int T = 7 + seed, n = 2 + seed % 3, m = 1 + seed % 2;
    const ConvexData d = lq_data(seed, T, n, m);
    const ocp::Problem problem = test::make_problem(d);
    const test::Condensed c = test::condense(d);
    const Eigen::VectorXd u_star = c.Hc.llt().solve(-c.gc);
    const double J_star = c.value(u_star);

    Ilqr ilqr(problem);
    const TrajectoryResult r = ilqr.solve(Eigen::MatrixXd::Constant(m, T, 0.7));
    EXPECT_EQ(r.status, core::Status::kConverged) << r.message;
    EXPECT_EQ(r.iterations, 1) << r.message;
    const Eigen::Map<const Eigen::VectorXd> u(r.u.data(), m * T);
    EXPECT_LT((u - u_star).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, u_star.cwiseAbs().maxCoeff()));
    EXPECT_NEAR(r.objective, J_star, 1e-10 * std::max(1.0, std::abs(J_star)));
    // The objective reported is the rollout's, and history has rows 0 and 1.
    ASSERT_EQ(r.history.size(), 2u);
    EXPECT_DOUBLE_EQ(r.history.back().objective, r.objective);
    EXPECT_NEAR(r.initial_objective, c.value(Eigen::VectorXd::Constant(m * T, 0.7)),
                1e-9 * std::max(1.0, std::abs(r.initial_objective)));
  }
}

TEST(Ilqr, WarmStartAtTheOptimumTakesNoIteration) {
  const ConvexData d = lq_data(3, 10, 3, 2);
  const ocp::Problem problem = test::make_problem(d);
  Ilqr ilqr(problem);
  const TrajectoryResult first = ilqr.solve(Eigen::MatrixXd::Zero(2, 10));
  const TrajectoryResult again = ilqr.solve(first.u);
  EXPECT_EQ(again.status, core::Status::kConverged);
  EXPECT_EQ(again.iterations, 0);
}

// A smooth nonlinear problem: the unicycle to a goal with quadratic costs. At the returned
// controls the gradient (checked by central differences of the rolled-out objective) vanishes.
TEST(Ilqr, NonlinearProblemReachesAStationaryPoint) {
  const int T = 30, n = 3, m = 2;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n + m, n + m);
  H.bottomRightCorner(m, m) = 0.2 * Eigen::MatrixXd::Identity(m, m);
  Eigen::MatrixXd HT = 20.0 * Eigen::MatrixXd::Identity(n, n);
  Eigen::Vector3d goal(2.0, 1.0, 0.5);
  ocp::Cost stage, terminal;
  stage.set_smooth(std::make_unique<test::TestQuadratic>(H, Eigen::VectorXd::Zero(n + m)));
  terminal.set_smooth(std::make_unique<test::TestQuadratic>(HT, -HT * goal, 0.5 * goal.dot(HT * goal)));
  const ocp::Problem problem(T, Eigen::Vector3d::Zero(), std::make_unique<test::TestUnicycle>(0.1),
                             std::move(stage), std::move(terminal));
  Ilqr ilqr(problem);
  const TrajectoryResult r = ilqr.solve(Eigen::MatrixXd::Constant(m, T, 0.1));
  ASSERT_EQ(r.status, core::Status::kConverged) << r.message;
  EXPECT_LT(r.objective, r.initial_objective);
  EXPECT_LT(r.stationarity, 1e-6);  // converged by relative decrease or gradient
  auto J = [&](const Eigen::VectorXd& v) {
    return problem.objective(Eigen::Map<const Eigen::MatrixXd>(v.data(), m, T).eval());
  };
  const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(r.u.data(), m * T);
  const Eigen::VectorXd g = testing::numeric_gradient(J, u);
  EXPECT_LT(g.cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Ilqr, StatusSaysWhichRuleStopped) {
  const ConvexData d = [] {
    std::mt19937 rng(5);
    return test::random_convex(rng, 12, 3, 2, 1.0);
  }();
  const ocp::Problem problem = test::make_problem(d);  // non-smooth: the baseline stalls
  {
    IlqrOptions o;
    o.max_iterations = 2;
    o.relative_decrease_tolerance = 0.0;
    o.gradient_tolerance = 0.0;
    Ilqr ilqr(problem, o);
    const TrajectoryResult r = ilqr.solve(Eigen::MatrixXd::Constant(2, 12, 1.0));
    EXPECT_EQ(r.status, core::Status::kMaxIterations) << r.message;
    EXPECT_EQ(r.iterations, 2);
  }
  {
    IlqrOptions o;
    o.time_limit_s = 1e-12;
    Ilqr ilqr(problem, o);
    const TrajectoryResult r = ilqr.solve(Eigen::MatrixXd::Constant(2, 12, 1.0));
    EXPECT_EQ(r.status, core::Status::kTimeLimit) << r.message;
  }
  {
    IlqrOptions o;
    o.relative_decrease_tolerance = 1e-2;
    Ilqr ilqr(problem, o);
    const TrajectoryResult r = ilqr.solve(Eigen::MatrixXd::Constant(2, 12, 1.0));
    EXPECT_EQ(r.status, core::Status::kConverged) << r.message;
    EXPECT_NE(r.message.find("decrease"), std::string::npos) << r.message;
  }
}

TEST(Ilqr, CallbackStopsTheSolveAndLogPrintsOneRowPerRecord) {
  const ocp::Problem problem = test::make_problem(lq_data(2, 10, 3, 2));
  std::ostringstream log;
  int calls = 0;
  IlqrOptions o;
  o.log = &log;
  o.callback = [&](const core::IterationRecord&) { return ++calls < 1; };
  Ilqr ilqr(problem, o);
  const TrajectoryResult r = ilqr.solve(Eigen::MatrixXd::Zero(2, 10));
  EXPECT_EQ(r.status, core::Status::kUserStop);
  EXPECT_EQ(calls, 1);
  ASSERT_EQ(r.history.size(), 1u);
  EXPECT_TRUE(r.usable());
  // header + one row
  const std::string text = log.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2) << text;
  EXPECT_NE(text.find("objective"), std::string::npos);
}

// Dynamics that turn non-finite once they have been stepped `budget` times.
class FragileDynamics final : public ocp::Dynamics {
 public:
  explicit FragileDynamics(int budget) : budget_(budget) {}
  int state_dim() const override { return 1; }
  int control_dim() const override { return 1; }
  void step(int, const Eigen::Ref<const Eigen::VectorXd>& x,
            const Eigen::Ref<const Eigen::VectorXd>& u,
            Eigen::Ref<Eigen::VectorXd> x_next) const override {
    x_next[0] = ++*calls_ > budget_ ? std::numeric_limits<double>::quiet_NaN() : x[0] + u[0];
  }
  void linearize(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> x_next,
                 Eigen::Ref<Eigen::MatrixXd> fx, Eigen::Ref<Eigen::MatrixXd> fu) const override {
    x_next[0] = x[0] + u[0];
    (void)t;
    fx(0, 0) = 1.0;
    fu(0, 0) = 1.0;
  }
  std::unique_ptr<ocp::Dynamics> clone() const override {
    auto copy = std::make_unique<FragileDynamics>(budget_);
    copy->calls_ = calls_;
    return copy;
  }
  std::shared_ptr<int> calls_ = std::make_shared<int>(0);

 private:
  int budget_;
};

TEST(Ilqr, NonFiniteRolloutGivesNumericalErrorAndTheLastFiniteIterate) {
  const int T = 5;
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(2, 2);
  ocp::Cost stage, terminal;
  stage.set_smooth(std::make_unique<test::TestQuadratic>(H, Eigen::VectorXd::Zero(2)));
  terminal.set_smooth(std::make_unique<test::TestQuadratic>(
      10.0 * Eigen::MatrixXd::Identity(1, 1), -10.0 * Eigen::VectorXd::Ones(1)));
  // Budget: the initial rollout (T steps) succeeds, every later one fails.
  const ocp::Problem problem(T, Eigen::VectorXd::Zero(1), std::make_unique<FragileDynamics>(T),
                             std::move(stage), std::move(terminal));
  Ilqr ilqr(problem);
  const Eigen::MatrixXd u0 = Eigen::MatrixXd::Constant(1, T, 0.3);
  const TrajectoryResult r = ilqr.solve(u0);
  EXPECT_EQ(r.status, core::Status::kNumericalError) << r.message;
  EXPECT_TRUE(r.usable());
  EXPECT_TRUE(r.u.allFinite());
  EXPECT_TRUE(r.x.allFinite());
  EXPECT_TRUE(std::isfinite(r.objective));
  EXPECT_EQ(r.u, u0);  // no step was accepted: the last finite iterate is the initial one
}

TEST(Ilqr, MisSizedOrNonFiniteControlsAreRejected) {
  const ocp::Problem problem = test::make_problem(lq_data(2, 4, 2, 1));
  Ilqr ilqr(problem);
  EXPECT_THROW(ilqr.solve(Eigen::MatrixXd::Zero(2, 4)), std::invalid_argument);
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(1, 4);
  u(0, 2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ilqr.solve(u), std::invalid_argument);
}

// Baseline objective: its value is the true objective and its derivatives are the active
// pieces' (checked by central differences away from ties).
TEST(ActivePieceObjective, ValueIsTrueObjectiveAndDerivativesAreTheActivePieces) {
  std::mt19937 rng(11);
  const ConvexData d = test::random_convex(rng, 4, 3, 2, 1.0);
  ocp::Problem problem = test::make_problem(d);
  ActivePieceObjective objective(problem);
  const int n = problem.state_dim(), m = problem.control_dim();
  std::normal_distribution<double> N(0.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd z(n + m);
    for (int i = 0; i < n + m; ++i) z[i] = N(rng);
    auto f = [&](const Eigen::VectorXd& v) { return objective.value(1, v.head(n), v.tail(m)); };
    Eigen::VectorXd lx(n), lu(m);
    Eigen::MatrixXd lxx(n, n), lux(m, n), luu(m, m);
    const double v = objective.derivatives(1, z.head(n), z.tail(m), lx, lu, lxx, lux, luu);
    EXPECT_DOUBLE_EQ(v, f(z));
    Eigen::VectorXd grad(n + m);
    grad.head(n) = lx;
    grad.tail(m) = lu;
    const Eigen::VectorXd numeric = testing::numeric_gradient(f, z);
    EXPECT_LT((grad - numeric).cwiseAbs().maxCoeff(), 1e-6);
    // Affine pieces: the Hessian is the smooth part's.
    EXPECT_LT((lxx - d.H.topLeftCorner(n, n)).norm(), 1e-14);
    EXPECT_LT((luu - d.H.bottomRightCorner(m, m)).norm(), 1e-14);
  }
}

TEST(ActivePieceObjective, NonAffinePiecesAddTheActiveHessian) {
  ocp::Cost stage, terminal;
  stage.add_max_term(std::make_unique<test::TestQuadraticMax>(Eigen::Vector2d(0.0, 0.0), 1.0, 2.0, 2));
  const ocp::Problem problem(3, Eigen::Vector3d::Zero(), std::make_unique<test::TestUnicycle>(0.1),
                             std::move(stage), std::move(terminal));
  ActivePieceObjective objective(problem);
  Eigen::VectorXd lx(3), lu(2);
  Eigen::MatrixXd lxx(3, 3), lux(2, 3), luu(2, 2);
  const Eigen::Vector3d inside(0.2, 0.1, 0.0), outside(2.0, 0.0, 0.0);
  objective.derivatives(0, inside, Eigen::Vector2d::Zero(), lx, lu, lxx, lux, luu);
  EXPECT_DOUBLE_EQ(lxx(0, 0), -4.0);  // the active piece c (r^2 - |p|^2) has Hessian -2c I
  EXPECT_NEAR(lx[0], -4.0 * 0.2, 1e-15);
  objective.derivatives(0, outside, Eigen::Vector2d::Zero(), lx, lu, lxx, lux, luu);
  EXPECT_DOUBLE_EQ(lxx(0, 0), 0.0);  // the active piece is 0
  EXPECT_DOUBLE_EQ(lx.norm(), 0.0);
}

}  // namespace
}  // namespace tron::solvers
