// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Side constraints two ways: a unicycle with L1 control costs must end exactly at a goal
// (equality) and stay out of a disc (inequality at every step). (1) The augmented Lagrangian
// with TRON inside; (2) the same constraints as exact penalties w max(0, c), w |h|, which TRON
// handles as ordinary max-terms. Prints objective, violation and time of each (docs/constraints.md).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "tron/ocp/autodiff_constraint.hpp"
#include "tron/ocp/constraints.hpp"
#include "tron/ocp/integrators.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/ocp/quadratic_cost.hpp"
#include "tron/solvers/augmented_lagrangian.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace {

// xdot = (v cos(h), v sin(h), w) for the state (px, py, h) and the control (v, w).
struct Unicycle {
  template <class S>
  void operator()(const Eigen::Matrix<S, 3, 1>& x, const Eigen::Matrix<S, 2, 1>& u,
                  Eigen::Matrix<S, 3, 1>& xdot) const {
    using std::cos;
    using std::sin;
    xdot << u[0] * cos(x[2]), u[0] * sin(x[2]), u[1];
  }
};

// c(x) = radius - |p - centre| <= 0: outside the disc. Written once for every scalar type.
struct OutsideDisc {
  double cx, cy, radius;
  template <class S>
  void operator()(const Eigen::Matrix<S, 3, 1>& x, const Eigen::Matrix<S, 0, 1>& /*u*/,
                  Eigen::Matrix<S, 1, 1>& c) const {
    using std::sqrt;
    const S dx = x[0] - cx, dy = x[1] - cy;
    c[0] = radius - sqrt(dx * dx + dy * dy);
  }
};

// h(x_T) = position - goal = 0.
struct AtGoal {
  double gx, gy;
  template <class S>
  void operator()(const Eigen::Matrix<S, 3, 1>& x, const Eigen::Matrix<S, 0, 1>& /*u*/,
                  Eigen::Matrix<S, 2, 1>& h) const {
    h << x[0] - gx, x[1] - gy;
  }
};

double seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main() {
  using namespace tron;
  const int horizon = 60;
  auto problem_with = [&](ocp::Cost stage, ocp::Cost terminal) {
    return ocp::Problem(horizon, Eigen::Vector3d::Zero(),
                        ocp::make_continuous_dynamics<3, 2>(Unicycle(), 0.1), std::move(stage),
                        std::move(terminal));
  };
  // Stage cost 0.1 |u|^2 + 0.5 |v| + 0.5 |w|; no terminal cost: the goal is a constraint.
  ocp::Cost stage;
  stage.set_smooth(std::make_unique<ocp::QuadraticCost>(Eigen::MatrixXd::Zero(3, 3),
                                                        0.1 * Eigen::MatrixXd::Identity(2, 2)));
  stage.add_max_terms(ocp::l1_controls(Eigen::Vector2d(0.5, 0.5)));

  // The constraints: outside the disc at x_1..x_T, at the goal at x_T.
  ocp::Constraints constraints;
  constraints.add_stage(ocp::make_autodiff_inequality<3, 0, 1>(OutsideDisc{1.5, 0.1, 0.6}), 1);
  constraints.add_terminal(ocp::make_autodiff_inequality<3, 0, 1>(OutsideDisc{1.5, 0.1, 0.6}));
  constraints.add_terminal(ocp::make_autodiff_equality<3, 0, 2>(AtGoal{3.0, 0.0}));

  const ocp::Problem problem = problem_with(stage, ocp::Cost());
  ocp::ControlTrajectory u0 = ocp::ControlTrajectory::Zero(2, horizon);
  u0.row(0).setConstant(0.5);  // straight ahead, through the disc

  // (1) Augmented Lagrangian, TRON inside (the defaults).
  solvers::AugmentedLagrangian al(problem, constraints);
  const solvers::TrajectoryResult r = al.solve(u0);
  std::printf("augmented Lagrangian: %s\n  objective %.8f, max violation %.2e, %d outer / %d "
              "inner iterations, %.3f s\n",
              std::string(core::to_string(r.status)).c_str(), r.objective, r.max_violation,
              r.iterations, r.inner_iterations, r.time_s);

  // (2) Exact penalties: the same rows as max-terms of weight w.
  for (const double w : {10.0, 100.0}) {
    ocp::Cost penalised_stage = stage, penalised_terminal;
    ocp::add_exact_penalties(constraints, w, penalised_stage, penalised_terminal);
    const ocp::Problem penalised = problem_with(penalised_stage, penalised_terminal);
    solvers::TronIlqrOptions options;
    options.max_iterations = 60;
    options.max_inner_iterations = 20;
    const auto start = std::chrono::steady_clock::now();
    solvers::TronIlqr tron(penalised, options);
    const solvers::TrajectoryResult p = tron.solve(u0);
    const double time_s = seconds(start);
    std::printf("exact penalty w = %g: %s\n  objective %.8f (penalised %.8f), max violation "
                "%.2e, %d outer / %d inner iterations, %.3f s\n",
                w, std::string(core::to_string(p.status)).c_str(), problem.objective(p.u),
                p.objective, constraints.max_violation(p.x, p.u), p.iterations,
                p.inner_iterations, time_s);
  }
  return r.status == core::Status::kConverged && r.max_violation <= 1e-8 ? 0 : 1;
}
