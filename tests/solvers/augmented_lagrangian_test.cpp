// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The augmented Lagrangian solver against independent truth: on convex linear problems with
// L1 and max terms plus linear constraints, the weak-duality bound of the Lagrangian (dense,
// condensed, computed from the data) with the solver's multipliers brackets the optimum; on nonlinear unicycle problems with a goal
// equality and a disc inequality, the KKT conditions checked by central differences of
// J + multipliers' c; infeasible constraints end with kInfeasible.
#include "tron/solvers/augmented_lagrangian.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dense_convex_solver.hpp"
#include "test_models.hpp"
#include "tron/ocp/autodiff_constraint.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace tron::solvers {
namespace {

using test::ConvexData;

// x_t = Phi_t U + psi_t for the data's linear dynamics (U = stacked controls).
struct StateMaps {
  std::vector<Eigen::MatrixXd> Phi;
  std::vector<Eigen::VectorXd> psi;
};

StateMaps state_maps(const ConvexData& d) {
  StateMaps s;
  const int N = d.m * d.T;
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Zero(d.n, N);
  Eigen::VectorXd psi = d.x0;
  for (int t = 0; t <= d.T; ++t) {
    s.Phi.push_back(Phi);
    s.psi.push_back(psi);
    if (t == d.T) break;
    Eigen::MatrixXd next = d.A * Phi;
    next.middleCols(d.m * t, d.m) += d.B;
    psi = d.A * psi + d.c;
    Phi = next;
  }
  return s;
}

// One constraint row c = a'U + b in the condensed variables, at (step t, constraint i, row r).
struct CondensedRow {
  int t, i, r;
  Eigen::VectorXd a;
  double b;
};

struct ConstrainedCase {
  ConvexData data;
  ocp::Constraints constraints;
  std::vector<CondensedRow> rows;
};

// The Lagrangian's minimum min_U J_theta(U) + sum multiplier (a'U + b), with J_theta the
// smooth part plus theta-weighted pieces: a lower bound on the constrained optimum for any
// theta on the simplices, lambda >= 0 (inequalities) and any nu (equalities), by weak
// duality. Written from the data alone (no solver code).
double lagrangian_bound(const ConstrainedCase& k,
                        const ocp::DualWeights& duals,
                        const ocp::ConstraintValues& multipliers) {
  const test::Condensed c = test::condense(k.data);
  Eigen::VectorXd g = c.gc;
  double constant = c.c0;
  const int T = k.data.T;
  std::size_t term = 0;
  for (int t = 0; t <= T; ++t) {
    for (int i = 0; i < duals.num_terms(t); ++i, ++term) {
      const Eigen::VectorXd theta = duals.theta(t, i);
      EXPECT_NEAR(theta.sum(), 1.0, 1e-12);
      g += c.P[term] * theta;
      constant += c.q[term].dot(theta);
    }
  }
  EXPECT_EQ(term, c.P.size());
  for (const CondensedRow& row : k.rows) {
    const double lambda = multipliers.at(row.t, row.i)[row.r];
    g += lambda * row.a;
    constant += lambda * row.b;
  }
  const Eigen::VectorXd U = c.Hc.ldlt().solve(-g);
  return 0.5 * U.dot(c.Hc * U) + g.dot(U) + constant;
}

// A random convex problem with u_t[0] + u_t[1] <= d_u at every t, x_t[1] <= x_max for
// t = 1..T, and the terminal equality x_T[0] = target; bounds placed so that they bind.
ConstrainedCase make_case(unsigned seed) {
  std::mt19937 rng(seed);
  ConstrainedCase k;
  k.data = test::random_convex(rng, 6, 3, 2, 0.4);
  const ConvexData& d = k.data;
  const StateMaps maps = state_maps(d);
  // The unconstrained optimum decides where the bounds bind.
  const test::DenseOptimum free = test::solve_dense(test::condense(d), 1e-9);
  double max_x1 = -1e300, max_sum = -1e300;
  for (int t = 1; t <= d.T; ++t) max_x1 = std::max(max_x1, (maps.Phi[t] * free.u + maps.psi[t])[1]);
  for (int t = 0; t < d.T; ++t) max_sum = std::max(max_sum, free.u[2 * t] + free.u[2 * t + 1]);
  const double x_max = max_x1 - 0.3;
  const double d_u = max_sum - 0.2;
  const double target = (maps.Phi[d.T] * free.u + maps.psi[d.T])[0] + 0.5;

  Eigen::MatrixXd cu(1, 2);
  cu << 1.0, 1.0;
  k.constraints.add_stage(std::make_unique<ocp::LinearConstraint>(
      Eigen::MatrixXd(), cu, Eigen::VectorXd::Constant(1, d_u), ocp::ConstraintKind::kInequality));
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(3, -INFINITY);
  Eigen::VectorXd hi = Eigen::VectorXd::Constant(3, INFINITY);
  hi[1] = x_max;
  k.constraints.add_stage(ocp::state_bounds(lo, hi), 1);
  k.constraints.add_terminal(ocp::state_bounds(lo, hi));
  Eigen::MatrixXd cx = Eigen::MatrixXd::Zero(1, 3);
  cx(0, 0) = 1.0;
  k.constraints.add_terminal(std::make_unique<ocp::LinearConstraint>(
      cx, Eigen::MatrixXd(), Eigen::VectorXd::Constant(1, target), ocp::ConstraintKind::kEquality));

  const int N = d.m * d.T;
  for (int t = 0; t < d.T; ++t) {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(N);
    a[2 * t] = a[2 * t + 1] = 1.0;
    k.rows.push_back({t, 0, 0, a, -d_u});
  }
  for (int t = 1; t <= d.T; ++t) {
    k.rows.push_back({t, t < d.T ? 1 : 0, 0, maps.Phi[t].row(1).transpose(),
                      maps.psi[t][1] - x_max});
  }
  k.rows.push_back({d.T, 1, 0, maps.Phi[d.T].row(0).transpose(), maps.psi[d.T][0] - target});
  return k;
}

double max_abs_multiplier(const ocp::ConstraintValues& v) { return v.flat().cwiseAbs().maxCoeff(); }

TEST(AugmentedLagrangian, DefaultOptionsValidate) {
  EXPECT_EQ(AugmentedLagrangianOptions{}.validate(), "");
  AugmentedLagrangianOptions o;
  o.penalty_increase = 1.0;
  o.constraint_tolerance = 0.0;
  o.violation_decrease = 2.0;
  o.max_inner_iterations = 0;
  const std::string lines = o.validate();
  EXPECT_NE(lines.find("AugmentedLagrangianOptions::penalty_increase = 1: must be finite and > 1"),
            std::string::npos) << lines;
  EXPECT_NE(lines.find("constraint_tolerance"), std::string::npos);
  EXPECT_NE(lines.find("violation_decrease"), std::string::npos);
  EXPECT_NE(lines.find("max_inner_iterations"), std::string::npos);
}

TEST(AugmentedLagrangian, RejectsConstraintsThatDoNotFitTheProblem) {
  std::mt19937 rng(3);
  const ConvexData d = test::random_convex(rng, 4, 3, 2, 0.3);
  const ocp::Problem problem = test::make_problem(d);
  ocp::Constraints wrong;
  wrong.add_stage(std::make_unique<ocp::LinearConstraint>(
      Eigen::MatrixXd::Ones(1, 5), Eigen::MatrixXd(), Eigen::VectorXd::Zero(1),
      ocp::ConstraintKind::kInequality));
  try {
    AugmentedLagrangian solver(problem, wrong);
    FAIL() << "accepted a constraint on 5 states for a problem with 3";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stage[0]"), std::string::npos) << e.what();
  }
  ocp::Constraints terminal_on_u;
  terminal_on_u.add_terminal(ocp::control_bounds(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1)));
  EXPECT_THROW(AugmentedLagrangian(problem, terminal_on_u), std::invalid_argument);
  ocp::Constraints late;
  late.add_stage(ocp::control_bounds(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1)), 4);
  EXPECT_THROW(AugmentedLagrangian(problem, late), std::invalid_argument);
}

class ConvexConstrained : public ::testing::TestWithParam<unsigned> {};

TEST_P(ConvexConstrained, DefaultTronMatchesTheDenseOptimumAndIsFeasible) {
  const ConstrainedCase k = make_case(GetParam());
  const ocp::Problem problem = test::make_problem(k.data);
  AugmentedLagrangian solver(problem, k.constraints);
  const TrajectoryResult r = solver.solve(ocp::ControlTrajectory::Zero(2, k.data.T));
  ASSERT_EQ(r.status, core::Status::kConverged) << r.message;
  // Feasibility, recomputed from the rolled-out trajectory.
  ocp::StateTrajectory x;
  ASSERT_TRUE(problem.rollout(r.u, x));
  EXPECT_LE(k.constraints.max_violation(x, r.u), 1e-8);
  EXPECT_LE(r.max_violation, 1e-8);
  // Weak duality with the solver's multipliers and duals brackets the optimum:
  // lower <= optimum <= objective (feasible, up to 1e-8 violation).
  const double lower = lagrangian_bound(k, r.duals, solver.multipliers());
  const double scale = std::max(1.0, std::abs(r.objective));
  EXPECT_LE(r.objective - lower, 1e-6 * scale);
  EXPECT_GE(r.objective - lower, -1e-9 * scale);
  EXPECT_NEAR(problem.objective(r.u), r.objective, 1e-12 * scale);
  // Inequality multipliers are >= 0.
  for (const CondensedRow& row : k.rows) {
    const bool equality = row.t == k.data.T && row.i == 1;
    if (!equality) {
      EXPECT_GE(solver.multipliers().at(row.t, row.i)[row.r], 0.0);
    }
  }
  // The constraints bind: some multiplier is positive.
  EXPECT_GT(max_abs_multiplier(solver.multipliers()), 1e-3);
  // History: one row per outer iteration with the violation.
  ASSERT_EQ(r.history.size(), static_cast<std::size_t>(r.iterations) + 1);
  EXPECT_LE(r.history.back().max_violation, 1e-8);
  EXPECT_GT(r.history.front().max_violation, 1e-3);
}

TEST_P(ConvexConstrained, IlqrInnerReachesTheSameOptimumOnSmoothData) {
  // Only the quadratic part (no max-terms): iLQR is exact on it.
  ConstrainedCase k = make_case(GetParam());
  k.data.stage_terms.clear();
  k.data.terminal_terms.clear();
  const ocp::Problem problem = test::make_problem(k.data);
  AugmentedLagrangianOptions o;
  o.method = AugmentedLagrangianInner::kIlqr;
  AugmentedLagrangian ilqr(problem, k.constraints, o);
  AugmentedLagrangian tron(problem, k.constraints);
  const TrajectoryResult a = ilqr.solve(ocp::ControlTrajectory::Zero(2, k.data.T));
  const TrajectoryResult b = tron.solve(ocp::ControlTrajectory::Zero(2, k.data.T));
  ASSERT_EQ(a.status, core::Status::kConverged) << a.message;
  ASSERT_EQ(b.status, core::Status::kConverged) << b.message;
  EXPECT_LE(a.max_violation, 1e-8);
  EXPECT_NEAR(a.objective, b.objective, 1e-7 * std::max(1.0, std::abs(b.objective)));
}

TEST_P(ConvexConstrained, AdmmInnerAgreesWithTronOnL1ControlCosts) {
  // ADMM takes L1 costs on the controls only (ocp::l1_controls, which it recognises).
  const ConstrainedCase k = make_case(GetParam());
  const ConvexData& d = k.data;
  ocp::Cost stage, terminal;
  stage.set_smooth(std::make_unique<test::TestQuadratic>(d.H, d.h));
  stage.add_max_terms(ocp::l1_controls(Eigen::Vector2d(0.3, 0.2)));
  terminal.set_smooth(std::make_unique<test::TestQuadratic>(d.HT, d.hT));
  const ocp::Problem problem(d.T, d.x0, std::make_unique<test::TestLinear>(d.A, d.B, d.c),
                             std::move(stage), std::move(terminal));
  AugmentedLagrangianOptions o;
  o.method = AugmentedLagrangianInner::kAdmm;
  o.max_iterations = 40;  // each outer iteration is a whole ADMM solve
  AugmentedLagrangian admm(problem, k.constraints, o);
  AugmentedLagrangian tron(problem, k.constraints);
  const TrajectoryResult a = admm.solve(ocp::ControlTrajectory::Zero(2, k.data.T));
  const TrajectoryResult b = tron.solve(ocp::ControlTrajectory::Zero(2, k.data.T));
  ASSERT_EQ(b.status, core::Status::kConverged) << b.message;
  EXPECT_EQ(a.solver, "admm-al");
  // ADMM's own tolerances (1e-6 residuals) limit the agreement.
  EXPECT_LE(a.max_violation, 1e-5) << a.message;
  EXPECT_NEAR(a.objective, b.objective, 1e-4 * std::max(1.0, std::abs(b.objective))) << a.message;
}

TEST(AugmentedLagrangian, AdmmRejectsProblemsWithOtherMaxTerms) {
  const ConstrainedCase k = make_case(1);
  const ocp::Problem problem = test::make_problem(k.data);  // has max-of-affine terms
  AugmentedLagrangianOptions o;
  o.method = AugmentedLagrangianInner::kAdmm;
  EXPECT_THROW(AugmentedLagrangian(problem, k.constraints, o), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Seeds, ConvexConstrained, ::testing::Values(1u, 2u, 5u, 11u));

// ---- nonlinear: a unicycle --------------------------------------------------------------------

constexpr int kT = 30;

ocp::Problem unicycle_problem(double terminal_weight) {
  ocp::Cost stage, terminal;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(5, 5);
  H.bottomRightCorner(2, 2) = 0.2 * Eigen::Matrix2d::Identity();
  stage.set_smooth(std::make_unique<test::TestQuadratic>(H, Eigen::VectorXd::Zero(5)));
  // Terminal pull towards (2, 0): through the disc below.
  Eigen::MatrixXd HT = Eigen::MatrixXd::Zero(3, 3);
  HT(0, 0) = HT(1, 1) = terminal_weight;
  Eigen::VectorXd hT = Eigen::VectorXd::Zero(3);
  hT[0] = -2.0 * terminal_weight;
  terminal.set_smooth(std::make_unique<test::TestQuadratic>(HT, hT));
  return ocp::Problem(kT, Eigen::Vector3d::Zero(), std::make_unique<test::TestUnicycle>(0.1),
                      std::move(stage), std::move(terminal));
}

ocp::ControlTrajectory forward_controls() {
  ocp::ControlTrajectory u = ocp::ControlTrajectory::Zero(2, kT);
  u.row(0).setConstant(0.5);
  u.row(1).setConstant(0.05);
  return u;
}

// max over u of |d/du (J + sum multiplier' c)| by central differences, relative to the
// gradient of J alone (independent of the solver's derivatives).
double kkt_residual(const ocp::Problem& problem,
                    const ocp::Constraints& cs,
                    const ocp::ConstraintValues& multipliers,
                    const ocp::ControlTrajectory& u,
                    double* objective_gradient) {
  auto lagrangian = [&](const ocp::ControlTrajectory& v, bool with_constraints) {
    ocp::StateTrajectory x;
    problem.rollout(v, x);
    double L = problem.objective(x, v);
    if (!with_constraints) return L;
    const int T = problem.horizon();
    for (int t = 0; t <= T; ++t) {
      for (int i = 0; i < cs.num_at(t, T); ++i) {
        if (!cs.applies(t, T, i)) continue;
        const ocp::Constraint& c = cs.at(t, T, i);
        Eigen::VectorXd value(c.dim());
        if (t < T) {
          c.values(t, x.col(t), v.col(t), value);
        } else {
          c.values(t, x.col(t), Eigen::VectorXd(), value);
        }
        L += multipliers.at(t, i).dot(value);
      }
    }
    return L;
  };
  double worst = 0.0, reference = 0.0;
  const double h = 1e-6;
  for (Eigen::Index k = 0; k < u.size(); ++k) {
    ocp::ControlTrajectory plus = u, minus = u;
    plus.data()[k] += h;
    minus.data()[k] -= h;
    worst = std::max(worst, std::abs(lagrangian(plus, true) - lagrangian(minus, true)) / (2 * h));
    reference =
        std::max(reference, std::abs(lagrangian(plus, false) - lagrangian(minus, false)) / (2 * h));
  }
  *objective_gradient = reference;
  return worst;
}

struct Disc {
  double cx, cy, radius;
  template <class S>
  void operator()(const Eigen::Matrix<S, 3, 1>& x, const Eigen::Matrix<S, 0, 1>&,
                  Eigen::Matrix<S, 1, 1>& c) const {
    using std::sqrt;
    const S dx = x[0] - cx, dy = x[1] - cy;
    c[0] = radius - sqrt(dx * dx + dy * dy);
  }
};

struct Goal {
  double gx, gy;
  template <class S>
  void operator()(const Eigen::Matrix<S, 3, 1>& x, const Eigen::Matrix<S, 0, 1>&,
                  Eigen::Matrix<S, 2, 1>& h) const {
    h[0] = x[0] - gx;
    h[1] = x[1] - gy;
  }
};

class Methods : public ::testing::TestWithParam<AugmentedLagrangianInner> {};

TEST_P(Methods, UnicycleReachesTheGoalExactlyWithAStationaryLagrangian) {
  const ocp::Problem problem = unicycle_problem(0.0);
  ocp::Constraints cs;
  cs.add_terminal(ocp::make_autodiff_equality<3, 0, 2>(Goal{1.0, 0.6}));
  AugmentedLagrangianOptions o;
  o.method = GetParam();
  AugmentedLagrangian solver(problem, cs, o);
  const TrajectoryResult r = solver.solve(forward_controls());
  ASSERT_EQ(r.status, core::Status::kConverged) << r.message;
  ocp::StateTrajectory x;
  ASSERT_TRUE(problem.rollout(r.u, x));
  EXPECT_NEAR(x(0, kT), 1.0, 1e-8);
  EXPECT_NEAR(x(1, kT), 0.6, 1e-8);
  double gradient = 0.0;
  const double residual = kkt_residual(problem, cs, solver.multipliers(), r.u, &gradient);
  EXPECT_GT(gradient, 1e-2);  // the goal costs effort: the multipliers matter
  EXPECT_LE(residual, 1e-6 * std::max(1.0, gradient));
}

TEST_P(Methods, UnicycleStaysOutOfTheDiscWithComplementaryMultipliers) {
  const ocp::Problem problem = unicycle_problem(5.0);
  ocp::Constraints cs;
  const Disc disc{1.0, 0.05, 0.3};
  cs.add_stage(ocp::make_autodiff_inequality<3, 0, 1>(disc), 1);
  cs.add_terminal(ocp::make_autodiff_inequality<3, 0, 1>(disc));
  AugmentedLagrangianOptions o;
  o.method = GetParam();
  AugmentedLagrangian solver(problem, cs, o);
  const TrajectoryResult r = solver.solve(forward_controls());
  ASSERT_EQ(r.status, core::Status::kConverged) << r.message;
  ocp::StateTrajectory x;
  ASSERT_TRUE(problem.rollout(r.u, x));
  EXPECT_LE(cs.max_violation(x, r.u), 1e-8);
  // Complementarity: lambda >= 0, lambda c = 0; and some lambda > 0 (the disc is in the way).
  const ocp::ConstraintValues& lambda = solver.multipliers();
  double largest = 0.0;
  for (int t = 1; t <= kT; ++t) {
    const double l = lambda.at(t, 0)[0];
    const double c = disc.radius - std::hypot(x(0, t) - disc.cx, x(1, t) - disc.cy);
    EXPECT_GE(l, 0.0);
    EXPECT_LE(std::abs(l * c), 1e-8) << "t = " << t;
    largest = std::max(largest, l);
  }
  EXPECT_GT(largest, 1e-3);
  double gradient = 0.0;
  const double residual = kkt_residual(problem, cs, lambda, r.u, &gradient);
  EXPECT_LE(residual, 1e-6 * std::max(1.0, gradient));
}

INSTANTIATE_TEST_SUITE_P(Inner, Methods,
                         ::testing::Values(AugmentedLagrangianInner::kTron,
                                           AugmentedLagrangianInner::kIlqr));

// ---- infeasible ----------------------------------------------------------------------------

TEST(AugmentedLagrangian, InfeasibleConstraintsEndWithInfeasibleAndTheLeastViolatingIterate) {
  std::mt19937 rng(7);
  const ConvexData d = test::random_convex(rng, 5, 3, 2, 0.3);
  const ocp::Problem problem = test::make_problem(d);
  // |u| <= 0.01 and a terminal state far beyond what such controls reach.
  ocp::Constraints cs;
  cs.add_stage(ocp::control_bounds(Eigen::Vector2d::Constant(-0.01), Eigen::Vector2d::Constant(0.01)));
  Eigen::MatrixXd cx = Eigen::MatrixXd::Zero(1, 3);
  cx(0, 0) = 1.0;
  cs.add_terminal(std::make_unique<ocp::LinearConstraint>(
      cx, Eigen::MatrixXd(), Eigen::VectorXd::Constant(1, 1e3), ocp::ConstraintKind::kEquality));
  AugmentedLagrangian solver(problem, cs);
  const TrajectoryResult r = solver.solve(ocp::ControlTrajectory::Zero(2, d.T));
  EXPECT_EQ(r.status, core::Status::kInfeasible) << r.message;
  EXPECT_NE(r.message.find("cannot be met"), std::string::npos) << r.message;
  EXPECT_GT(r.max_violation, 1.0);
  EXPECT_TRUE(std::isfinite(r.objective));
  ocp::StateTrajectory x;
  ASSERT_TRUE(problem.rollout(r.u, x));
  EXPECT_NEAR(cs.max_violation(x, r.u), r.max_violation, 1e-9 * r.max_violation);
}

TEST(AugmentedLagrangian, AStateConstraintViolatedAtTheFixedStartIsInfeasible) {
  std::mt19937 rng(8);
  const ConvexData d = test::random_convex(rng, 4, 3, 2, 0.3);
  const ocp::Problem problem = test::make_problem(d);
  ocp::Constraints cs;
  const double below = d.x0[0] - 1.0;
  cs.add_stage(ocp::state_bounds(Eigen::Vector3d::Constant(-INFINITY),
                                 Eigen::Vector3d(below, INFINITY, INFINITY)));  // t = 0 too
  AugmentedLagrangianOptions o;
  o.infeasible_patience = 3;
  AugmentedLagrangian solver(problem, cs, o);
  const TrajectoryResult r = solver.solve(ocp::ControlTrajectory::Zero(2, d.T));
  EXPECT_EQ(r.status, core::Status::kInfeasible) << r.message;
  EXPECT_NEAR(r.max_violation, 1.0, 1e-9);
}

TEST(AugmentedLagrangian, MaxIterationsSaysWhetherTheConstraintsWereMet) {
  const ConstrainedCase k = make_case(1);
  const ocp::Problem problem = test::make_problem(k.data);
  AugmentedLagrangianOptions o;
  o.max_iterations = 2;
  AugmentedLagrangian solver(problem, k.constraints, o);
  const TrajectoryResult r = solver.solve(ocp::ControlTrajectory::Zero(2, k.data.T));
  EXPECT_EQ(r.status, core::Status::kMaxIterations);
  EXPECT_NE(r.message.find("constraints NOT met"), std::string::npos) << r.message;
  EXPECT_EQ(r.iterations, 2);
}

}  // namespace
}  // namespace tron::solvers
