// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
#include "tron/ocp/problem.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "tron/ocp/linear_dynamics.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/quadratic_cost.hpp"

namespace tron::ocp {
namespace {

// x+ = A x + B u + c with n = 2, m = 1; stage cost x'Qx + 3 u^2 + 0.5|u| + max(0, x_1 - 0.2);
// terminal cost 4 |x - g|^2 + 2 |x_0|.
struct Example {
  Eigen::Matrix2d A;
  Eigen::Vector2d B, c, x0, goal;
  Eigen::Matrix2d Q;

  Example() {
    A << 1.0, 0.1, -0.2, 0.9;
    B << 0.0, 0.1;
    c << 0.01, -0.02;
    x0 << 1.0, -0.5;
    goal << 0.3, 0.1;
    Q << 2.0, 0.5, 0.5, 1.0;
  }

  Problem problem(int horizon) const {
    Cost stage;
    stage.set_smooth(std::make_unique<QuadraticCost>(Q, Eigen::MatrixXd::Constant(1, 1, 3.0)));
    stage.add_max_term(abs_control(0, 0.5));
    Eigen::Vector2d ax(0.0, 1.0);
    stage.add_max_term(hinge(ax, Eigen::VectorXd(), -0.2));
    Cost terminal;
    auto qt = std::make_unique<QuadraticCost>(4.0 * Eigen::MatrixXd::Identity(2, 2));
    qt->set_state_reference(goal);
    terminal.set_smooth(std::move(qt));
    terminal.add_max_term(abs_state(0, 2.0));
    return Problem(horizon, x0, std::make_unique<LinearDynamics>(A, B, c), std::move(stage),
                   std::move(terminal));
  }

  // The objective by explicit loops over plain doubles.
  double objective_by_hand(const Eigen::MatrixXd& u) const {
    double x[2] = {x0[0], x0[1]};
    double total = 0.0;
    for (int t = 0; t < u.cols(); ++t) {
      const double v = u(0, t);
      total += Q(0, 0) * x[0] * x[0] + 2.0 * Q(0, 1) * x[0] * x[1] + Q(1, 1) * x[1] * x[1];
      total += 3.0 * v * v + 0.5 * std::abs(v) + std::max(0.0, x[1] - 0.2);
      const double y0 = A(0, 0) * x[0] + A(0, 1) * x[1] + B[0] * v + c[0];
      const double y1 = A(1, 0) * x[0] + A(1, 1) * x[1] + B[1] * v + c[1];
      x[0] = y0;
      x[1] = y1;
    }
    const double d0 = x[0] - goal[0], d1 = x[1] - goal[1];
    return total + 4.0 * (d0 * d0 + d1 * d1) + 2.0 * std::abs(x[0]);
  }
};

Eigen::MatrixXd some_controls(int horizon) {
  Eigen::MatrixXd u(1, horizon);
  for (int t = 0; t < horizon; ++t) u(0, t) = std::sin(0.7 * t + 0.3) * (t % 3 == 0 ? 0.0 : 1.5);
  return u;
}

TEST(Problem, SizesAndAccessors) {
  const Problem p = Example().problem(7);
  EXPECT_EQ(p.horizon(), 7);
  EXPECT_EQ(p.state_dim(), 2);
  EXPECT_EQ(p.control_dim(), 1);
  EXPECT_EQ(p.stage_cost().num_max_terms(), 2);
  EXPECT_EQ(p.terminal_cost().num_max_terms(), 1);
  EXPECT_EQ(p.stage_cost().num_pieces(), 4);
  EXPECT_EQ(p.stage_cost().max_pieces(), 2);
}

TEST(Problem, RolloutMatchesExplicitLoop) {
  const Example ex;
  for (int horizon : {1, 2, 9}) {
    const Problem p = ex.problem(horizon);
    const Eigen::MatrixXd u = some_controls(horizon);
    Eigen::MatrixXd x;
    ASSERT_TRUE(p.rollout(u, x));
    ASSERT_EQ(x.rows(), 2);
    ASSERT_EQ(x.cols(), horizon + 1);
    Eigen::Vector2d state = ex.x0;
    EXPECT_EQ(x.col(0), ex.x0);
    for (int t = 0; t < horizon; ++t) {
      state = (ex.A * state + ex.B * u(0, t) + ex.c).eval();
      EXPECT_NEAR((x.col(t + 1) - state).norm(), 0.0, 1e-15) << "t = " << t;
    }
  }
}

TEST(Problem, ObjectiveMatchesHandComputedSum) {
  const Example ex;
  for (int horizon : {1, 3, 12}) {
    const Problem p = ex.problem(horizon);
    const Eigen::MatrixXd u = some_controls(horizon);
    const double expected = ex.objective_by_hand(u);
    EXPECT_NEAR(p.objective(u), expected, 1e-12 * std::abs(expected)) << "T = " << horizon;
    Eigen::MatrixXd x;
    ASSERT_TRUE(p.rollout(u, x));
    EXPECT_NEAR(p.objective(x, u), expected, 1e-12 * std::abs(expected));
  }
}

TEST(Problem, ObjectiveOfNonFiniteRolloutIsInfinite) {
  Problem p = Example().problem(4);
  Eigen::MatrixXd u = some_controls(4);
  u(0, 1) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(p.objective(u), std::numeric_limits<double>::infinity());
  Eigen::MatrixXd x;
  EXPECT_FALSE(p.rollout(u, x));
}

TEST(Problem, CopiesAreDeepAndIndependent) {
  const Example ex;
  Problem original = ex.problem(5);
  const Eigen::MatrixXd u = some_controls(5);
  const double before = original.objective(u);
  Problem copy(original);
  EXPECT_NE(&copy.dynamics(), &original.dynamics());
  EXPECT_NE(copy.stage_cost().smooth(), original.stage_cost().smooth());
  EXPECT_NE(&copy.stage_cost().max_term(0), &original.stage_cost().max_term(0));
  EXPECT_EQ(copy.objective(u), before);
  copy.set_x0(Eigen::Vector2d(0.0, 0.0));
  EXPECT_EQ(original.objective(u), before);
  EXPECT_NE(copy.objective(u), before);

  Problem assigned = ex.problem(1);
  assigned = original;
  EXPECT_EQ(assigned.horizon(), 5);
  EXPECT_EQ(assigned.objective(u), before);
  assigned = assigned;  // self-assignment keeps the problem intact
  EXPECT_EQ(assigned.objective(u), before);
  Problem moved(std::move(assigned));
  EXPECT_EQ(moved.objective(u), before);
}

TEST(Cost, CopiesAreDeep) {
  Cost cost;
  cost.set_smooth(std::make_unique<QuadraticCost>(Eigen::MatrixXd::Identity(2, 2)));
  cost.add_max_terms(l1_states(Eigen::Vector2d(1.0, 2.0)));
  Cost copy = cost;
  ASSERT_EQ(copy.num_max_terms(), 2);
  EXPECT_NE(copy.smooth(), cost.smooth());
  EXPECT_NE(&copy.max_term(1), &cost.max_term(1));
  Eigen::Vector2d x(0.5, -1.0);
  Eigen::VectorXd pieces(2), none;
  EXPECT_DOUBLE_EQ(copy.value(0, x, none, pieces), 0.25 + 1.0 + 0.5 + 2.0);
  EXPECT_DOUBLE_EQ(cost.value(0, x, none, pieces), 0.25 + 1.0 + 0.5 + 2.0);
  Cost assigned;
  assigned = cost;
  EXPECT_EQ(assigned.num_max_terms(), 2);
  EXPECT_NE(assigned.smooth(), nullptr);
}

TEST(Cost, RejectsShortOrNullMaxTerms) {
  Cost cost;
  EXPECT_THROW(cost.add_max_term(nullptr), std::invalid_argument);
  EXPECT_THROW(AffineMaxTerm(Eigen::MatrixXd(), Eigen::MatrixXd(), Eigen::VectorXd::Zero(1)),
               std::invalid_argument);
}

TEST(Problem, ConvexLinearDetection) {
  const Example ex;
  EXPECT_TRUE(ex.problem(3).is_convex_linear());
  // A non-convex quadratic makes it non-convex.
  Cost stage;
  Eigen::Matrix2d Q;
  Q << 1.0, 0.0, 0.0, -1.0;
  stage.set_smooth(std::make_unique<QuadraticCost>(Q, Eigen::MatrixXd::Identity(1, 1)));
  Problem p(3, ex.x0, std::make_unique<LinearDynamics>(ex.A, ex.B), stage, Cost());
  EXPECT_FALSE(p.is_convex_linear());
  // No costs at all: still convex and linear.
  Problem empty(3, ex.x0, std::make_unique<LinearDynamics>(ex.A, ex.B), Cost(), Cost());
  EXPECT_TRUE(empty.is_convex_linear());
}

// Expects `f` to throw std::invalid_argument with a message containing `field`.
template <class F>
void expect_invalid(F f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected one naming " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos)
        << "message '" << e.what() << "' does not name " << field;
  }
}

TEST(Problem, ValidationNamesTheField) {
  const Example ex;
  auto dyn = [&] { return std::make_unique<LinearDynamics>(ex.A, ex.B); };
  expect_invalid([&] { Problem(0, ex.x0, dyn(), Cost(), Cost()); }, "horizon");
  expect_invalid([&] { Problem(3, ex.x0, nullptr, Cost(), Cost()); }, "dynamics");
  expect_invalid([&] { Problem(3, Eigen::Vector3d::Zero(), dyn(), Cost(), Cost()); }, "x0");
  expect_invalid(
      [&] {
        Problem(3, Eigen::Vector2d(0.0, std::nan("")), dyn(), Cost(), Cost());
      },
      "x0(1)");
  {
    Cost stage;
    stage.set_smooth(std::make_unique<QuadraticCost>(Eigen::MatrixXd::Identity(3, 3),
                                                     Eigen::MatrixXd::Identity(1, 1)));
    expect_invalid([&] { Problem(3, ex.x0, dyn(), stage, Cost()); }, "stage_cost.smooth");
  }
  {
    Cost stage;
    stage.add_max_term(abs_control(0));
    stage.add_max_term(abs_control(2));  // m = 1
    expect_invalid([&] { Problem(3, ex.x0, dyn(), stage, Cost()); }, "stage_cost.max_term[1]");
  }
  {
    Cost terminal;
    terminal.add_max_term(abs_control(0));  // terminal pieces cannot depend on u
    expect_invalid([&] { Problem(3, ex.x0, dyn(), Cost(), terminal); },
                   "terminal_cost.max_term[0]");
  }
  {
    Cost terminal;
    terminal.set_smooth(std::make_unique<QuadraticCost>(Eigen::MatrixXd::Identity(2, 2),
                                                        Eigen::MatrixXd::Identity(1, 1)));
    expect_invalid([&] { Problem(3, ex.x0, dyn(), Cost(), terminal); }, "terminal_cost.smooth");
  }
  {
    // A reference trajectory too short for the horizon.
    Cost stage;
    auto q = std::make_unique<QuadraticCost>(Eigen::MatrixXd::Identity(2, 2),
                                             Eigen::MatrixXd::Identity(1, 1));
    q->set_state_reference(Eigen::MatrixXd::Zero(2, 3));
    stage.set_smooth(std::move(q));
    EXPECT_NO_THROW(Problem(3, ex.x0, dyn(), stage, Cost()));
    expect_invalid([&] { Problem(4, ex.x0, dyn(), stage, Cost()); }, "x_ref");
  }
  Problem p = ex.problem(3);
  expect_invalid([&] { p.set_x0(Eigen::VectorXd::Zero(1)); }, "x0");
  expect_invalid([&] { p.check_controls(Eigen::MatrixXd::Zero(1, 2)); }, "u");
  expect_invalid([&] { p.check_controls(Eigen::MatrixXd::Zero(2, 3)); }, "u");
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero(1, 3);
  bad(0, 2) = std::nan("");
  expect_invalid([&] { p.check_controls(bad); }, "u(0, 2)");
  EXPECT_NO_THROW(p.check_controls(Eigen::MatrixXd::Zero(1, 3)));
  Eigen::MatrixXd x;
  expect_invalid([&] { p.rollout(Eigen::MatrixXd::Zero(1, 4), x); }, "u");
  expect_invalid([&] { p.objective(Eigen::MatrixXd::Zero(2, 3)); }, "u");
  expect_invalid([&] { p.objective(Eigen::MatrixXd::Zero(2, 3), Eigen::MatrixXd::Zero(1, 3)); },
                 "x");
}

}  // namespace
}  // namespace tron::ocp
