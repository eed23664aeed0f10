// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The constraint model: autodiff Jacobians and weighted Hessians against central differences,
// linear constraints and bounds against their formulas, the violation measure, the multiplier
// layout, and exact-penalty max-terms against max(0, w c) / w |h|.
#include "tron/ocp/constraints.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "tron/ocp/autodiff_constraint.hpp"
#include "tron/ocp/linear_dynamics.hpp"
#include "tron/ocp/quadratic_cost.hpp"

namespace tron::ocp {
namespace {

// Two rows mixing x and u nonlinearly.
struct Rows {
  template <class S>
  void operator()(int t, const Eigen::Matrix<S, 3, 1>& x, const Eigen::Matrix<S, 2, 1>& u,
                  Eigen::Matrix<S, 2, 1>& c) const {
    using std::sin;
    using std::sqrt;
    c[0] = x[0] * u[1] + sin(x[2]) - 0.1 * t;
    c[1] = sqrt(1.0 + x[1] * x[1] + u[0] * u[0] * x[0]) - 2.0;
  }
};

double row_value(const Constraint& c, int t, const Eigen::VectorXd& z, int r) {
  Eigen::VectorXd v(c.dim());
  c.values(t, z.head(3), z.tail(2), v);
  return v[r];
}

TEST(AutoDiffConstraint, JacobiansAndWeightedHessiansMatchCentralDifferences) {
  const auto c = make_autodiff_inequality<3, 2, 2>(Rows{});
  EXPECT_EQ(c->dim(), 2);
  EXPECT_EQ(c->kind(), ConstraintKind::kInequality);
  EXPECT_EQ((make_autodiff_equality<3, 2, 2>(Rows{})->kind()), ConstraintKind::kEquality);
  Eigen::VectorXd z(5);
  z << 0.7, -0.4, 1.1, 0.3, -1.2;
  Eigen::VectorXd v(2);
  Eigen::MatrixXd cx(2, 3), cu(2, 2);
  c->jacobians(3, z.head(3), z.tail(2), v, cx, cu);
  const double h = 1e-6;
  for (int r = 0; r < 2; ++r) {
    EXPECT_NEAR(v[r], row_value(*c, 3, z, r), 1e-15);
    for (int k = 0; k < 5; ++k) {
      Eigen::VectorXd p = z, m = z;
      p[k] += h;
      m[k] -= h;
      const double numeric = (row_value(*c, 3, p, r) - row_value(*c, 3, m, r)) / (2 * h);
      const double analytic = k < 3 ? cx(r, k) : cu(r, k - 3);
      EXPECT_NEAR(analytic, numeric, 1e-8) << "row " << r << " variable " << k;
    }
  }
  // sum_r w_r hess c_r by differences of the weighted Jacobian.
  const Eigen::Vector2d w(0.8, -1.5);
  Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(3, 3), lux = Eigen::MatrixXd::Zero(2, 3);
  Eigen::MatrixXd luu = Eigen::MatrixXd::Zero(2, 2);
  c->add_weighted_hessians(3, z.head(3), z.tail(2), w, lxx, lux, luu);
  Eigen::MatrixXd H(5, 5);
  H << lxx, lux.transpose(), lux, luu;
  auto weighted_gradient = [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd vv(2);
    Eigen::MatrixXd jx(2, 3), ju(2, 2);
    c->jacobians(3, y.head(3), y.tail(2), vv, jx, ju);
    Eigen::VectorXd g(5);
    g << jx.transpose() * w, ju.transpose() * w;
    return g;
  };
  for (int k = 0; k < 5; ++k) {
    Eigen::VectorXd p = z, m = z;
    p[k] += h;
    m[k] -= h;
    const Eigen::VectorXd column = (weighted_gradient(p) - weighted_gradient(m)) / (2 * h);
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(H(i, k), column[i], 1e-7) << i << "," << k;
  }
  EXPECT_EQ(c->validate(3, 2), "");
  EXPECT_NE(c->validate(4, 2), "");
}

TEST(LinearConstraint, ValuesJacobiansAndValidation) {
  Eigen::MatrixXd cx(2, 2), cu(2, 1);
  cx << 1, 2, 3, 4;
  cu << -1, 0.5;
  const LinearConstraint c(cx, cu, Eigen::Vector2d(0.5, -1.0), ConstraintKind::kInequality);
  const Eigen::Vector3d x(1.0, -2.0, 7.0);  // the third state is not used
  const Eigen::Vector2d u(3.0, 9.0);        // nor the second control
  Eigen::VectorXd v(2);
  Eigen::MatrixXd jx(2, 3), ju(2, 2);
  c.jacobians(0, x, u, v, jx, ju);
  EXPECT_NEAR(v[0], 1 * 1 + 2 * -2 - 1 * 3 - 0.5, 1e-15);
  EXPECT_NEAR(v[1], 3 * 1 + 4 * -2 + 0.5 * 3 + 1.0, 1e-15);
  EXPECT_EQ(jx.leftCols(2), cx);
  EXPECT_EQ(jx.col(2), Eigen::Vector2d::Zero());
  EXPECT_EQ(ju.col(0), cu.col(0));
  EXPECT_EQ(ju.col(1), Eigen::Vector2d::Zero());
  EXPECT_TRUE(c.is_affine());
  EXPECT_EQ(c.validate(3, 2), "");
  EXPECT_NE(c.validate(1, 2).find("cx has 2 columns"), std::string::npos);
  EXPECT_NE(c.validate(3, 0).find("terminal"), std::string::npos);
  EXPECT_THROW(LinearConstraint(cx, cu, Eigen::Vector3d::Zero(), ConstraintKind::kEquality),
               std::invalid_argument);
  EXPECT_THROW(LinearConstraint(cx, cu, Eigen::Vector2d(NAN, 0), ConstraintKind::kEquality),
               std::invalid_argument);
}

TEST(Bounds, RowsForFiniteBoundsOnly) {
  const auto b = state_bounds(Eigen::Vector3d(-1.0, -INFINITY, 0.0),
                              Eigen::Vector3d(2.0, 5.0, INFINITY));
  EXPECT_EQ(b->dim(), 4);
  Eigen::VectorXd v(4);
  b->values(0, Eigen::Vector3d(3.0, 1.0, -0.5), Eigen::VectorXd(), v);
  // x0 <= 2, -x0 <= 1, x1 <= 5, -x2 <= 0.
  EXPECT_EQ(v, Eigen::Vector4d(1.0, -4.0, -4.0, 0.5));
  EXPECT_THROW(state_bounds(Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)), std::invalid_argument);
  EXPECT_THROW(state_bounds(Eigen::Vector2d(NAN, 0), Eigen::Vector2d(0, 1)), std::invalid_argument);
  EXPECT_THROW(state_bounds(Eigen::Vector2d::Constant(-INFINITY), Eigen::Vector2d::Constant(INFINITY)),
               std::invalid_argument);
  const auto u = control_bounds(Eigen::Vector2d(-1, -2), Eigen::Vector2d(1, 2));
  EXPECT_EQ(u->validate(3, 2), "");
  EXPECT_NE(u->validate(3, 0), "");  // not a terminal constraint
}

Problem small_problem(int T) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2), B = Eigen::MatrixXd::Ones(2, 1);
  Cost stage, terminal;
  stage.set_smooth(std::make_unique<QuadraticCost>(Eigen::MatrixXd::Identity(2, 2),
                                                   Eigen::MatrixXd::Identity(1, 1)));
  return Problem(T, Eigen::Vector2d(1.0, -1.0), std::make_unique<LinearDynamics>(A, B),
                 std::move(stage), std::move(terminal));
}

TEST(Constraints, MaxViolationLayoutAndValidation) {
  const Problem problem = small_problem(3);
  Constraints cs;
  cs.add_stage(control_bounds(Eigen::VectorXd::Constant(1, -0.5), Eigen::VectorXd::Constant(1, 0.5)));
  cs.add_stage(state_bounds(Eigen::Vector2d(-INFINITY, -INFINITY), Eigen::Vector2d(1.2, INFINITY)), 1);
  Eigen::MatrixXd cx = Eigen::MatrixXd::Zero(1, 2);
  cx(0, 1) = 1.0;
  cs.add_terminal(std::make_unique<LinearConstraint>(cx, Eigen::MatrixXd(), Eigen::VectorXd::Zero(1),
                                                     ConstraintKind::kEquality));
  EXPECT_EQ(cs.validate(problem), "");
  EXPECT_EQ(cs.max_dim(), 2);
  ControlTrajectory u(1, 3);
  u << 0.3, -0.9, 0.1;
  StateTrajectory x;
  ASSERT_TRUE(problem.rollout(u, x));
  // x = (1,-1), (1.3,-0.7), (0.4,-1.6), (0.5,-1.5): u_1 violates by 0.4, x_1[0] by 0.1,
  // the terminal equality by 1.5; x_0[0] = 1 <= 1.2 is not checked anyway (first_step 1).
  EXPECT_NEAR(cs.max_violation(x, u), 1.5, 1e-12);
  u(0, 1) = -0.4;
  ASSERT_TRUE(problem.rollout(u, x));
  // (1,-1), (1.3,-0.7), (0.9,-1.1), (1.0,-1.0): terminal 1.0.
  EXPECT_NEAR(cs.max_violation(x, u), 1.0, 1e-12);
  ConstraintValues values(cs, 3);
  EXPECT_EQ(values.flat().size(), 3 * (2 + 1) + 1);
  values.at(1, 1)[0] = 7.0;
  values.at(3, 0)[0] = 9.0;
  EXPECT_EQ(values.flat()[3 + 2], 7.0);
  EXPECT_EQ(values.flat()[9], 9.0);
  Constraints late;
  late.add_stage(control_bounds(Eigen::VectorXd::Constant(1, -1), Eigen::VectorXd::Ones(1)), 3);
  EXPECT_NE(late.validate(problem).find("stage[0]: first_step = 3"), std::string::npos);
  EXPECT_THROW(late.add_stage(nullptr), std::invalid_argument);
  EXPECT_THROW(late.add_stage(control_bounds(Eigen::VectorXd::Constant(1, -1), Eigen::VectorXd::Ones(1)), -1),
               std::invalid_argument);
  // Copies are deep.
  const Constraints copy = cs;
  EXPECT_NE(&copy.stage(0), &cs.stage(0));
  EXPECT_NEAR(copy.max_violation(x, u), 1.0, 1e-12);
}

TEST(ExactPenalty, IsTheWeightedHingeOrAbsoluteValue) {
  const auto ineq = make_autodiff_inequality<3, 2, 2>(Rows{});
  const auto eq = make_autodiff_equality<3, 2, 2>(Rows{});
  Eigen::VectorXd z(5);
  z << 0.7, -0.4, 1.1, 0.3, -1.2;
  const double w = 3.0;
  for (int r = 0; r < 2; ++r) {
    const auto hinge = exact_penalty(*ineq, r, w);
    const auto absolute = exact_penalty(*eq, r, w);
    ASSERT_EQ(hinge->validate(3, 2, 5), "");
    ASSERT_EQ(absolute->validate(3, 2, 5), "");
    Eigen::VectorXd g(2);
    hinge->values(2, z.head(3), z.tail(2), g);
    const double c = row_value(*ineq, 2, z, r);
    EXPECT_NEAR(g.maxCoeff(), std::max(0.0, w * c), 1e-15);
    absolute->values(2, z.head(3), z.tail(2), g);
    EXPECT_NEAR(g.maxCoeff(), w * std::abs(c), 1e-15);
    // Piece Jacobians: w times the row's gradient (central differences of the row).
    Eigen::MatrixXd gx(3, 2), gu(2, 2);
    hinge->jacobians(2, z.head(3), z.tail(2), g, gx, gu);
    for (int k = 0; k < 5; ++k) {
      Eigen::VectorXd p = z, m = z;
      p[k] += 1e-6;
      m[k] -= 1e-6;
      const double numeric = w * (row_value(*ineq, 2, p, r) - row_value(*ineq, 2, m, r)) / 2e-6;
      EXPECT_NEAR(k < 3 ? gx(k, 1) : gu(k - 3, 1), numeric, 1e-7);
      EXPECT_EQ(k < 3 ? gx(k, 0) : gu(k - 3, 0), 0.0);
    }
    // Before first_step the term is zero.
    const auto later = exact_penalty(*ineq, r, w, 5);
    ASSERT_EQ(later->validate(3, 2, 5), "");
    later->values(2, z.head(3), z.tail(2), g);
    EXPECT_EQ(g, Eigen::Vector2d::Zero());
  }
  EXPECT_THROW(exact_penalty(*ineq, 2, 1.0), std::invalid_argument);
  EXPECT_THROW(exact_penalty(*ineq, 0, -1.0), std::invalid_argument);
  Constraints cs;
  cs.add_stage(ineq->clone(), 1);
  cs.add_terminal(state_bounds(Eigen::Vector3d::Constant(-1), Eigen::Vector3d::Constant(1)));
  Cost stage, terminal;
  add_exact_penalties(cs, 10.0, stage, terminal);
  EXPECT_EQ(stage.num_max_terms(), 2);
  EXPECT_EQ(terminal.num_max_terms(), 6);
}

}  // namespace
}  // namespace tron::ocp
