// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// to_problem: the ocp::Problem of a spec has exactly the objective of DESIGN.md section 4,
// computed here independently from the spec by its own rollout and the formula term by term.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "tron/io/linear_problem.hpp"

namespace tron::io {
namespace {

// J of DESIGN.md section 4 for controls u (m x T), straight from the formula.
double formula_objective(const LinearProblemSpec& s, const Eigen::MatrixXd& u) {
  const int n = s.state_dim();
  const int m = s.control_dim();
  auto vec = [](const Eigen::VectorXd& v, int size) -> Eigen::VectorXd {
    return v.size() == 0 ? Eigen::VectorXd::Zero(size) : v;
  };
  auto mat = [](const Eigen::MatrixXd& a, int size) -> Eigen::MatrixXd {
    return a.size() == 0 ? Eigen::MatrixXd::Zero(size, size) : a;
  };
  const Eigen::MatrixXd Q = mat(s.stage.Q, n), R = mat(s.stage.R, m), QT = mat(s.terminal.Q, n);
  const Eigen::VectorXd xr = vec(s.stage.x_ref, n), ur = vec(s.stage.u_ref, m);
  const Eigen::VectorXd xrT = vec(s.terminal.x_ref, n), c = vec(s.c, n);
  const Eigen::VectorXd wx = vec(s.stage.l1_x, n), wu = vec(s.stage.l1_u, m);
  const Eigen::VectorXd wxT = vec(s.terminal.l1_x, n);
  double total = 0.0;
  Eigen::VectorXd x = s.x0;
  for (int t = 0; t < s.horizon; ++t) {
    const Eigen::VectorXd ut = u.col(t);
    total += (x - xr).dot(Q * (x - xr)) + (ut - ur).dot(R * (ut - ur));
    for (int i = 0; i < n; ++i) total += wx(i) * std::abs(x(i));
    for (int i = 0; i < m; ++i) total += wu(i) * std::abs(ut(i));
    for (const AffineMaxTermSpec& term : s.stage.max_terms) {
      double best = -INFINITY;
      for (const AffinePiece& p : term) {
        best = std::max(best, vec(p.ax, n).dot(x) + vec(p.au, m).dot(ut) + p.b);
      }
      total += best;
    }
    x = s.A * x + s.B * ut + c;
  }
  total += (x - xrT).dot(QT * (x - xrT));
  for (int i = 0; i < n; ++i) total += wxT(i) * std::abs(x(i));
  for (const AffineMaxTermSpec& term : s.terminal.max_terms) {
    double best = -INFINITY;
    for (const AffinePiece& p : term) best = std::max(best, vec(p.ax, n).dot(x) + p.b);
    total += best;
  }
  return total;
}

LinearProblemSpec hand_made() {
  LinearProblemSpec s;
  s.horizon = 4;
  s.x0 = Eigen::Vector3d(0.7, -1.2, 0.4);
  s.A.resize(3, 3);
  s.A << 1.0, 0.2, 0.0, -0.1, 0.9, 0.3, 0.05, 0.0, 1.1;
  s.B.resize(3, 2);
  s.B << 0.1, 0.0, 0.0, 0.2, 0.3, -0.1;
  s.c = Eigen::Vector3d(0.01, -0.02, 0.03);
  s.stage.Q.resize(3, 3);
  s.stage.Q << 2.0, 0.3, 0.0, 0.3, 1.0, 0.1, 0.0, 0.1, 0.5;
  s.stage.R.resize(2, 2);
  s.stage.R << 0.4, 0.1, 0.1, 0.3;
  s.stage.x_ref = Eigen::Vector3d(0.1, 0.2, -0.3);
  s.stage.u_ref = Eigen::Vector2d(-0.2, 0.1);
  s.stage.l1_x = Eigen::Vector3d(0.5, 0.0, 0.25);
  s.stage.l1_u = Eigen::Vector2d(0.0, 0.75);
  s.stage.max_terms = {
      {AffinePiece{Eigen::Vector3d(1, 0, -1), Eigen::Vector2d(0.5, 0), 0.1},
       AffinePiece{Eigen::VectorXd(), Eigen::Vector2d(-1, 1), -0.2},
       AffinePiece{Eigen::Vector3d(0, 2, 0), Eigen::VectorXd(), 0.0}},
      {AffinePiece{}, AffinePiece{Eigen::Vector3d(0, 0, 3), Eigen::VectorXd(), -1.0}}};
  s.terminal.Q = 5.0 * Eigen::Matrix3d::Identity();
  s.terminal.Q(0, 2) = s.terminal.Q(2, 0) = 1.0;
  s.terminal.x_ref = Eigen::Vector3d(1.0, 0.0, -1.0);
  s.terminal.l1_x = Eigen::Vector3d(0.0, 2.0, 0.0);
  s.terminal.max_terms = {{AffinePiece{Eigen::Vector3d(1, 1, 0), Eigen::VectorXd(), 0.0},
                           AffinePiece{Eigen::Vector3d(-1, 0, 0), Eigen::VectorXd(), 0.5}}};
  return s;
}

TEST(LinearToProblem, ObjectiveEqualsTheFormulaOfTheFormat) {
  const LinearProblemSpec spec = hand_made();
  ASSERT_EQ(spec.validate(), "");
  const ocp::Problem problem = to_problem(spec);
  EXPECT_EQ(problem.horizon(), 4);
  EXPECT_EQ(problem.state_dim(), 3);
  EXPECT_EQ(problem.control_dim(), 2);
  // Stage: 2 nonzero l1_x + 1 nonzero l1_u + 2 max-terms; terminal: 1 l1_x + 1 max-term.
  EXPECT_EQ(problem.stage_cost().num_max_terms(), 5);
  EXPECT_EQ(problem.terminal_cost().num_max_terms(), 2);
  EXPECT_TRUE(problem.is_convex_linear());
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::MatrixXd u = Eigen::MatrixXd::NullaryExpr(2, 4, [&] { return normal(rng); });
    const double expected = formula_objective(spec, u);
    EXPECT_NEAR(problem.objective(u), expected, 1e-12 * std::max(1.0, std::abs(expected)));
  }
}

TEST(LinearToProblem, CountsTheConstantStageTermsOnTheInitialState) {
  // T = 1, x0 = 1: J(u) = 2 x0^2 (constant) + u^2 + |u| + (x0 + u)^2, minimum 2.875 at -1/4.
  const LinearProblemSpec spec = read_linear_problem(TRON_SOURCE_DIR "/tests/data/linear_tiny.json");
  const ocp::Problem problem = to_problem(spec);
  auto closed_form = [](double u) { return 2.0 + u * u + std::abs(u) + (1.0 + u) * (1.0 + u); };
  for (double u : {-1.0, -0.25, 0.0, 0.6}) {
    EXPECT_NEAR(problem.objective(Eigen::MatrixXd::Constant(1, 1, u)), closed_form(u), 1e-14);
  }
}

TEST(LinearToProblem, DefaultsAreZeroCosts) {
  LinearProblemSpec spec;
  spec.horizon = 3;
  spec.x0 = Eigen::Vector2d(1.0, 2.0);
  spec.A = Eigen::Matrix2d::Identity();
  spec.B = Eigen::Matrix<double, 2, 1>(0.0, 1.0);
  const ocp::Problem problem = to_problem(spec);
  EXPECT_EQ(problem.objective(Eigen::MatrixXd::Ones(1, 3)), 0.0);
  EXPECT_EQ(problem.stage_cost().num_max_terms(), 0);
}

TEST(LinearToProblem, RejectsInvalidSpecsNamingTheField) {
  LinearProblemSpec spec = hand_made();
  spec.stage.R(0, 1) = 5.0;
  try {
    (void)to_problem(spec);
    FAIL() << "accepted an asymmetric R";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("stage.R: not symmetric", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace tron::io
