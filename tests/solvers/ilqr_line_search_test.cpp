// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The iLQR line search: with linear dynamics (no control bounds) the trials after the full
// step interpolate between the iterate and the full step's trial instead of rolling out; the
// runs are checked against the same runs with every trial rolled out (the same dynamics
// presented as nonlinear), and every accepted iterate against a rollout of its controls.
// Interpolating backtracking against the closed form on a problem whose objective along the
// step is an exact quadratic.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <memory>

#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/quadratic_cost.hpp"
#include "src/solvers/ilqr_workspace.hpp"
#include "tron/ocp/dual_weights.hpp"
#include "tron/ocp/linear_dynamics.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/smoothed_objective.hpp"

namespace tron::solvers {
namespace {

// Linear dynamics that do not say so (is_linear() false): iLQR then rolls out every trial.
class HiddenLinear final : public ocp::Dynamics {
 public:
  explicit HiddenLinear(const ocp::Dynamics& linear) : linear_(linear.clone()) {}
  int state_dim() const override { return linear_->state_dim(); }
  int control_dim() const override { return linear_->control_dim(); }
  void step(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
            const Eigen::Ref<const Eigen::VectorXd>& u,
            Eigen::Ref<Eigen::VectorXd> x_next) const override {
    linear_->step(t, x, u, x_next);
  }
  void linearize(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> x_next,
                 Eigen::Ref<Eigen::MatrixXd> fx, Eigen::Ref<Eigen::MatrixXd> fu) const override {
    linear_->linearize(t, x, u, x_next, fx, fu);
  }
  std::unique_ptr<ocp::Dynamics> clone() const override {
    return std::make_unique<HiddenLinear>(*linear_);
  }

 private:
  std::unique_ptr<ocp::Dynamics> linear_;
};

ocp::Problem hidden(const ocp::Problem& p) {
  return ocp::Problem(p.horizon(), p.x0(), std::make_unique<HiddenLinear>(p.dynamics()),
                      p.stage_cost(), p.terminal_cost());
}

// Largest |x - rollout(u)| relative to max(1, |x|).
double rollout_error(const ocp::Problem& problem, const Eigen::MatrixXd& u,
                     const Eigen::MatrixXd& x) {
  Eigen::MatrixXd r(problem.state_dim(), problem.horizon() + 1);
  r.col(0) = problem.x0();
  for (int t = 0; t < problem.horizon(); ++t) {
    Eigen::VectorXd next(problem.state_dim());
    problem.dynamics().step(t, r.col(t), u.col(t), next);
    r.col(t + 1) = next;
  }
  return (x - r).cwiseAbs().maxCoeff() / std::max(1.0, r.cwiseAbs().maxCoeff());
}

double objective_at(StageObjective& objective, const Eigen::MatrixXd& u, const Eigen::MatrixXd& x) {
  double J = 0.0;
  const Eigen::VectorXd none(0);
  for (int t = 0; t < u.cols(); ++t) J += objective.value(t, x.col(t), u.col(t));
  return J + objective.value(static_cast<int>(u.cols()), x.col(u.cols()), none);
}

// Runs `iterations` single-iteration runs of the workspace type W on `problem` (linear
// dynamics: interpolated trials) and on the same problem with hidden linearity (rolled-out
// trials) from the same start; after each, both iterates agree and x is the rollout of u.
template <class W>
void expect_interpolation_matches_rollouts(const ocp::Problem& problem, int iterations,
                                           bool interpolate_backtracking) {
  const ocp::Problem rolled = hidden(problem);
  ASSERT_TRUE(problem.dynamics().is_linear());
  ASSERT_FALSE(rolled.dynamics().is_linear());
  ocp::DualWeights duals(problem);
  SmoothedObjective smoothed(problem, duals, 1e-3);
  IlqrOptions options;
  options.interpolate_backtracking = interpolate_backtracking;
  W a(problem, options), b(rolled, options);
  Eigen::MatrixXd ua = Eigen::MatrixXd::Constant(problem.control_dim(), problem.horizon(), 0.01);
  Eigen::MatrixXd ub = ua, xa, xb;
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < iterations; ++i) {
    SCOPED_TRACE(i);
    const IlqrRun ra = a.run(smoothed, ua, xa, 0.0, 1, inf, nullptr);
    const IlqrRun rb = b.run(smoothed, ub, xb, 0.0, 1, inf, nullptr);
    ASSERT_EQ(ra.status, rb.status);
    EXPECT_EQ(a.counters.line_search_steps, b.counters.line_search_steps);
    EXPECT_EQ(a.counters.rejected_steps, b.counters.rejected_steps);
    const double scale = std::max(1.0, ub.cwiseAbs().maxCoeff());
    EXPECT_LE((ua - ub).cwiseAbs().maxCoeff(), 1e-9 * scale);
    EXPECT_LE(rollout_error(problem, ua, xa), 1e-13);
    EXPECT_LE(rollout_error(problem, ub, xb), 1e-13);
    // The objective reported is the one at the iterate.
    EXPECT_NEAR(ra.objective, objective_at(smoothed, ua, xa), 1e-12 * std::abs(ra.objective));
    EXPECT_NEAR(ra.objective, rb.objective, 1e-9 * std::abs(rb.objective));
  }
  // The runs did backtrack (else nothing was interpolated).
  EXPECT_GT(a.counters.line_search_steps, a.counters.iterations + 2);
}

// Three double integrators (n = 6, m = 3, dt = 0.1, T = 60) with the satellite's costs scaled
// down: well conditioned, so that the two code paths agree to near rounding (on the satellite
// itself they drift apart by 1e-5 relative within two iterations, with or without
// interpolation).
ocp::Problem integrators_problem() {
  const double dt = 0.1;
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(6, 6), B = Eigen::MatrixXd::Zero(6, 3);
  for (int i = 0; i < 3; ++i) {
    A(i, 3 + i) = dt;
    B(i, i) = 0.5 * dt * dt;
    B(3 + i, i) = dt;
  }
  ocp::Cost stage, terminal;
  auto q = std::make_unique<ocp::QuadraticCost>(0.1 * Eigen::MatrixXd::Identity(6, 6),
                                                Eigen::MatrixXd::Identity(3, 3));
  q->set_scale(0.5);
  stage.set_smooth(std::move(q));
  stage.add_max_terms(ocp::l1_controls(Eigen::VectorXd::Constant(3, 2.0)));
  auto qT = std::make_unique<ocp::QuadraticCost>(10.0 * Eigen::MatrixXd::Identity(6, 6));
  qT->set_scale(0.5);
  terminal.set_smooth(std::move(qT));
  Eigen::VectorXd x0(6);
  x0 << 1.0, -2.0, 0.5, 0.3, 0.0, -0.4;
  return ocp::Problem(60, x0, std::make_unique<ocp::LinearDynamics>(A, B), std::move(stage),
                      std::move(terminal));
}

TEST(IlqrLineSearch, InterpolatedTrialsMatchRollouts) {
  const ocp::Problem problem = integrators_problem();
  for (bool interpolate : {false, true}) {
    SCOPED_TRACE(interpolate);
    expect_interpolation_matches_rollouts<IlqrWorkspaceT<6, 3>>(problem, 12, interpolate);
    expect_interpolation_matches_rollouts<IlqrWorkspaceT<Eigen::Dynamic, Eigen::Dynamic>>(
        problem, 12, interpolate);
  }
}

// s_0(x, u) = 1/2 (u - 1)^2, terminal 0, over x+ = x + u (n = 2, m = 1), with its curvature
// reported ten times too small: the Gauss-Newton step k = -10 (u - 1) overshoots and the
// objective along it is phi(alpha) = 1/2 (1 - 10 alpha)^2 (u - 1)^2, minimal at alpha = 0.1.
class Underestimated final : public StageObjective {
 public:
  double value(int t, const Eigen::Ref<const Eigen::VectorXd>&,
               const Eigen::Ref<const Eigen::VectorXd>& u) override {
    return t == 0 ? 0.5 * (u[0] - 1.0) * (u[0] - 1.0) : 0.0;
  }
  double derivatives(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                     const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> lx,
                     Eigen::Ref<Eigen::VectorXd> lu, Eigen::Ref<Eigen::MatrixXd> lxx,
                     Eigen::Ref<Eigen::MatrixXd> lux, Eigen::Ref<Eigen::MatrixXd> luu) override {
    lx.setZero();
    lxx.setZero();
    if (t == 1) return 0.0;
    lu[0] = u[0] - 1.0;
    lux.setZero();
    luu(0, 0) = 0.1;
    return value(t, x, u);
  }
};

ocp::Problem one_step_problem() {
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2), B(2, 1);
  B << 1.0, 0.0;
  return ocp::Problem(1, Eigen::VectorXd::Zero(2), std::make_unique<ocp::LinearDynamics>(A, B),
                      ocp::Cost(), ocp::Cost());
}

template <class W>
void expect_steps(const ocp::Problem& problem, bool interpolate, int trials, double u_final) {
  Underestimated objective;
  IlqrOptions options;
  options.interpolate_backtracking = interpolate;
  W w(problem, options);
  Eigen::MatrixXd u = Eigen::MatrixXd::Constant(1, 1, 3.0), x;
  w.run(objective, u, x, 0.0, 1, std::numeric_limits<double>::infinity(), nullptr);
  EXPECT_EQ(w.counters.line_search_steps, trials);
  EXPECT_NEAR(u(0, 0), u_final, 1e-14);
  EXPECT_LE(rollout_error(problem, u, x), 1e-15);
}

// Halving: alpha = 1, 1/2, 1/4 are rejected, 1/8 gives u = 3 - 20/8 = 0.5. Interpolating:
// the quadratic through phi(0), phi'(0) and phi(1) is phi itself, so the second trial is its
// minimiser alpha = 0.1 and u = 1. The same with every trial rolled out.
TEST(IlqrLineSearch, InterpolatingBacktrackingTakesTheQuadraticsMinimiser) {
  const ocp::Problem problem = one_step_problem();
  const ocp::Problem rolled = hidden(problem);
  for (const ocp::Problem* p : {&problem, &rolled}) {
    SCOPED_TRACE(p->dynamics().is_linear());
    expect_steps<IlqrWorkspaceT<2, 1>>(*p, false, 4, 0.5);
    expect_steps<IlqrWorkspaceT<2, 1>>(*p, true, 2, 1.0);
    expect_steps<IlqrWorkspaceT<Eigen::Dynamic, Eigen::Dynamic>>(*p, false, 4, 0.5);
    expect_steps<IlqrWorkspaceT<Eigen::Dynamic, Eigen::Dynamic>>(*p, true, 2, 1.0);
  }
}

TEST(IlqrLineSearch, InterpolateBacktrackingIsAnOption) {
  IlqrOptions options;
  EXPECT_FALSE(options.interpolate_backtracking);
  options.interpolate_backtracking = true;
  EXPECT_TRUE(options.validate().empty());
}

}  // namespace
}  // namespace tron::solvers
