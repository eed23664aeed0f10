// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Verbosity 2 of TRON-iLQR: one indented row per accepted inner iLQR iteration, none at
// verbosity 1; the rows before each outer row are that outer iteration's inner iterations,
// and each inner run's last row is the gradient the outer row reports. The iLQR hook behind
// it (Ilqr::minimize with a per-iteration callback) reports what the run returns.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "solvers/satellite_problem.hpp"
#include "solvers/test_models.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/smoothed_objective.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace tron::solvers {
namespace {

struct InnerRow {
  int iteration;
  double smoothed, grad, step, mu;
};

// The log split into outer rows (their inner column and stat) and, per outer row, the inner
// rows printed before it.
struct ParsedLog {
  std::vector<int> outer_inner;      // the "inner" column of each outer row
  std::vector<double> outer_stat;    // the "stat" column ("-" = NaN)
  std::vector<std::vector<InnerRow>> inner_before;  // inner rows before each outer row
  int inner_lines = 0;
};

ParsedLog parse(const std::string& text) {
  ParsedLog p;
  std::istringstream in(text);
  std::string line;
  std::vector<InnerRow> pending;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string first;
    fields >> first;
    if (first == "iter") continue;  // header
    if (first == "inner") {
      InnerRow r{};
      std::string label;
      fields >> r.iteration >> label >> r.smoothed >> label >> r.grad >> label >> r.step >> label >>
          r.mu;
      EXPECT_FALSE(fields.fail()) << line;
      EXPECT_EQ(line.rfind("     inner", 0), 0u) << "inner rows are indented: " << line;
      pending.push_back(r);
      ++p.inner_lines;
      continue;
    }
    // Outer row: iter objective eta stat inner step time [gap].
    std::string objective, eta, stat;
    int inner = -1;
    fields >> objective >> eta >> stat >> inner;
    EXPECT_FALSE(fields.fail()) << line;
    p.outer_inner.push_back(inner);
    p.outer_stat.push_back(stat == "-" ? std::nan("") : std::stod(stat));
    p.inner_before.push_back(pending);
    pending.clear();
  }
  EXPECT_TRUE(pending.empty()) << "inner rows after the last outer row";
  return p;
}

TrajectoryResult logged_solve(const ocp::Problem& problem, const Eigen::MatrixXd& u0,
                              int verbosity, std::string* text) {
  std::ostringstream log;
  TronIlqrOptions o;
  o.log = &log;
  o.verbosity = verbosity;
  TronIlqr tron(problem, o);
  TrajectoryResult r = tron.solve(u0);
  *text = log.str();
  return r;
}

void expect_rows_match(const TrajectoryResult& r, const ParsedLog& p) {
  ASSERT_EQ(p.outer_inner.size(), r.history.size());
  EXPECT_EQ(p.inner_lines, r.inner_iterations - r.rejected_steps);
  for (std::size_t k = 0; k < p.inner_before.size(); ++k) {
    const std::vector<InnerRow>& rows = p.inner_before[k];
    EXPECT_EQ(p.outer_inner[k], r.history[k].inner_iterations);
    if (r.rejected_steps == 0) {
      EXPECT_EQ(static_cast<int>(rows.size()), p.outer_inner[k]) << k;
    }
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (i > 0) {
        EXPECT_GT(rows[i].iteration, rows[i - 1].iteration);
        // Accepted steps decrease the smoothed objective (Armijo), up to the printed digits.
        EXPECT_LE(rows[i].smoothed,
                  rows[i - 1].smoothed + 1e-7 * std::abs(rows[i - 1].smoothed));
      }
      EXPECT_GE(rows[i].mu, 0.0);
      EXPECT_GE(rows[i].step, 0.0);
    }
    // The last inner row's gradient is the one the outer row reports (3 printed digits).
    if (!rows.empty()) {
      EXPECT_NEAR(rows.back().grad, p.outer_stat[k], 5e-3 * p.outer_stat[k]) << k;
    }
  }
}

TEST(TronVerbosity, LevelTwoPrintsOneRowPerInnerIteration) {
  const ocp::Problem problem = test::satellite_problem();
  const Eigen::MatrixXd u0 = Eigen::MatrixXd::Ones(3, 100);
  std::string two, one;
  const TrajectoryResult r2 = logged_solve(problem, u0, 2, &two);
  const TrajectoryResult r1 = logged_solve(problem, u0, 1, &one);
  ASSERT_EQ(r2.status, core::Status::kConverged) << r2.message;
  EXPECT_EQ(r2.objective, r1.objective);  // the log does not change the solve
  EXPECT_EQ(r2.inner_iterations, r1.inner_iterations);
  const ParsedLog p2 = parse(two);
  const ParsedLog p1 = parse(one);
  EXPECT_GT(p2.inner_lines, 0);
  EXPECT_EQ(p1.inner_lines, 0) << one;
  EXPECT_EQ(p1.outer_inner, p2.outer_inner);
  expect_rows_match(r2, p2);
}

TEST(TronVerbosity, RandomProblemsPrintOneRowPerAcceptedInnerIteration) {
  for (int seed = 0; seed < 4; ++seed) {
    std::mt19937 rng(300 + seed);
    const test::ConvexData d = test::random_convex(rng, 10, 3, 2, 10.0, seed % 2 == 1);
    const ocp::Problem problem = test::make_problem(d);
    std::string text;
    const TrajectoryResult r = logged_solve(problem, Eigen::MatrixXd::Zero(2, 10), 2, &text);
    expect_rows_match(r, parse(text));
  }
}

// The hook: every accepted iteration once, numbered 1.., after row 0; the last row is what
// the run returns.
TEST(TronVerbosity, IlqrMinimizeCallbackReportsEachAcceptedIteration) {
  const ocp::Problem problem = test::satellite_problem();
  ocp::DualWeights duals(problem);
  SmoothedObjective smoothed(problem, duals, 0.01);
  Ilqr ilqr(problem, smoothed);
  Eigen::MatrixXd u = Eigen::MatrixXd::Constant(3, 100, 0.01);
  Eigen::MatrixXd x;
  std::vector<core::IterationRecord> rows;
  const core::IterationCallback each = [&](const core::IterationRecord& r) {
    rows.push_back(r);
    return true;
  };
  double gradient = 0.0;
  core::Status status = core::Status::kNotRun;
  const int iterations = ilqr.minimize(u, x, 1e-9, 40, &gradient, &status, each);
  ASSERT_GE(iterations, 2);
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.front().iteration, 0);
  EXPECT_EQ(static_cast<int>(rows.size()) - 1, iterations - ilqr.counters().rejected_steps);
  EXPECT_EQ(rows.back().stationarity, gradient);
  EXPECT_EQ(rows.back().objective, ilqr.last_objective());
  // The smoothed objective of the returned controls, recomputed.
  double value = 0.0;
  for (int t = 0; t < 100; ++t) value += smoothed.value(t, x.col(t), u.col(t));
  value += smoothed.value(100, x.col(100), Eigen::VectorXd());
  EXPECT_NEAR(rows.back().objective, value, 1e-9 * std::abs(value));

  // Returning false stops the run after the first accepted iteration.
  Eigen::MatrixXd u2 = Eigen::MatrixXd::Constant(3, 100, 0.01);
  int calls = 0;
  const int stopped = ilqr.minimize(u2, x, 1e-9, 40, &gradient, &status,
                                    [&](const core::IterationRecord&) { return ++calls < 2; });
  EXPECT_EQ(status, core::Status::kUserStop);
  EXPECT_EQ(calls, 2);
  EXPECT_GE(stopped, 1);
}

}  // namespace
}  // namespace tron::solvers
