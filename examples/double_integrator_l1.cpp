// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// A convex linear problem from the analytic models: a double integrator with 1/2 |u|^2 + |u|_1
// per step, a hinge keeping the position below 1, and 1/2 * 100 |x_T|^2 (docs/modeling.md).
#include <cstdio>
#include <memory>

#include "tron/ocp/linear_dynamics.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/ocp/quadratic_cost.hpp"
#include "tron/solvers/tron_ilqr.hpp"

int main() {
  // Double integrator, 1/2 |u|^2 + |u|_1 per step, 1/2 * 100 |x_T|^2, and x_0 <= 1 as a hinge.
  Eigen::Matrix2d A;
  A << 1, 0.1, 0, 1;
  Eigen::Vector2d B(0.005, 0.1);
  tron::ocp::Cost stage;
  auto effort = std::make_unique<tron::ocp::QuadraticCost>(Eigen::MatrixXd::Zero(2, 2),
                                                           Eigen::MatrixXd::Identity(1, 1));
  effort->set_scale(0.5);
  stage.set_smooth(std::move(effort));
  stage.add_max_terms(tron::ocp::l1_controls(Eigen::VectorXd::Ones(1)));
  stage.add_max_term(tron::ocp::hinge(Eigen::Vector2d(1.0, 0.0), Eigen::VectorXd(), -1.0, 10.0));
  tron::ocp::Cost terminal;
  auto final_cost =
      std::make_unique<tron::ocp::QuadraticCost>(100.0 * Eigen::MatrixXd::Identity(2, 2));
  final_cost->set_scale(0.5);
  terminal.set_smooth(std::move(final_cost));
  tron::ocp::Problem problem(50, Eigen::Vector2d(-2.0, 0.0),
                             std::make_unique<tron::ocp::LinearDynamics>(A, B), std::move(stage),
                             std::move(terminal));
  std::printf("convex and linear: %s\n", problem.is_convex_linear() ? "yes" : "no");

  const tron::ocp::ControlTrajectory u0 = tron::ocp::ControlTrajectory::Zero(1, 50);
  std::printf("initial objective %.6f\n", problem.objective(u0));
  // Convex and linear: TRON-iLQR's default options stop on a certified relative gap.
  tron::solvers::TronIlqr solver(problem);
  const tron::solvers::TrajectoryResult result = solver.solve(u0);
  std::printf("%s\n", result.brief_report().c_str());
  std::printf("objective %.10f, certified lower bound %.10f, relative gap %.2e\n",
              result.objective, result.lower_bound, result.gap);
  return result.usable() && problem.is_convex_linear() ? 0 : 1;
}
