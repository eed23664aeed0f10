// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// A complete nonlinear trajectory problem: a unicycle driven to a goal pose around a disc
// obstacle, with an L1 cost on the controls (sparse, "bang-off" inputs) and a hinge on the
// obstacle's signed distance. Dynamics and the obstacle piece are written once, templated on the
// scalar type; tron differentiates them exactly (also through the RK4 integrator).
#include <cmath>
#include <cstdio>
#include <memory>

#include "tron/ocp/autodiff.hpp"
#include "tron/ocp/integrators.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/ocp/quadratic_cost.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace {

// xdot = (v cos(h), v sin(h), w) for the state (px, py, h) and the control (v, w).
struct Unicycle {
  template <class S>
  void operator()(const Eigen::Matrix<S, 3, 1>& x,
                  const Eigen::Matrix<S, 2, 1>& u,
                  Eigen::Matrix<S, 3, 1>& xdot) const {
    using std::cos;
    using std::sin;
    xdot[0] = u[0] * cos(x[2]);
    xdot[1] = u[0] * sin(x[2]);
    xdot[2] = u[1];
  }
};

// rho * max(0, clearance - |p - c|): the pieces (0, rho * (clearance - distance)) of x alone.
struct DiscObstacle {
  double cx, cy, clearance, rho;
  template <class S>
  void operator()(const Eigen::Matrix<S, 3, 1>& x,
                  const Eigen::Matrix<S, 0, 1>& /*u*/,
                  Eigen::Matrix<S, 2, 1>& g) const {
    using std::sqrt;
    const S dx = x[0] - cx, dy = x[1] - cy;
    g[0] = S(0.0);
    g[1] = rho * (clearance - sqrt(dx * dx + dy * dy));
  }
};

}  // namespace

int main() {
  using namespace tron;
  const int horizon = 60;
  const double dt = 0.1;

  // x_{t+1} = RK4 step of the unicycle, with exact Jacobians by automatic differentiation.
  std::unique_ptr<ocp::Dynamics> dynamics =
      ocp::make_continuous_dynamics<3, 2>(Unicycle(), dt, ocp::Integrator::kRk4);

  // Stage cost: 0.1 |u|^2 + 0.5 |v| + 0.5 |w| + obstacle hinge.
  ocp::Cost stage;
  stage.set_smooth(std::make_unique<ocp::QuadraticCost>(Eigen::MatrixXd::Zero(3, 3),
                                                        0.1 * Eigen::MatrixXd::Identity(2, 2)));
  stage.add_max_terms(ocp::l1_controls(Eigen::Vector2d(0.5, 0.5)));
  stage.add_max_term(ocp::make_autodiff_max_term<3, 0, 2>(DiscObstacle{1.5, 0.2, 0.6, 20.0}));

  // Terminal cost: 50 |x_T - goal|^2.
  const Eigen::Vector3d goal(3.0, 1.0, 0.0);
  auto terminal_quadratic = std::make_unique<ocp::QuadraticCost>(50.0 * Eigen::MatrixXd::Identity(3, 3));
  terminal_quadratic->set_state_reference(goal);
  ocp::Cost terminal;
  terminal.set_smooth(std::move(terminal_quadratic));

  const ocp::Problem problem(horizon, Eigen::Vector3d::Zero(), std::move(dynamics),
                             std::move(stage), std::move(terminal));

  // Initial guess: drive straight at 0.5 m/s (through the obstacle).
  ocp::ControlTrajectory u0 = ocp::ControlTrajectory::Zero(2, horizon);
  u0.row(0).setConstant(0.5);
  std::printf("initial objective %.6f\n", problem.objective(u0));

  // TRON-iLQR: every max-term smoothed, iLQR warm-started on the smoothed problem, then the
  // dual update; 100 outer iterations at a fixed eta.
  solvers::TronIlqr::Options options;
  options.max_iterations = 100;
  options.schedule.eta_initial = 0.1;
  options.schedule.eta_decrease = 1.0;
  solvers::TronIlqr tron_solver(problem, options);
  const solvers::TrajectoryResult result = tron_solver.solve(u0);
  std::printf("%s\n", result.brief_report().c_str());

  // The paper's baseline: iLQR on the non-smooth objective (active pieces' derivatives).
  solvers::Ilqr ilqr(problem);
  const solvers::TrajectoryResult baseline = ilqr.solve(u0);
  std::printf("%s\n", baseline.brief_report().c_str());

  // Reported objectives are the true non-smooth ones of the rolled-out controls.
  std::printf("objective recomputed: tron %.6f, ilqr %.6f\n", problem.objective(result.u),
              problem.objective(baseline.u));
  auto zeros = [&](const ocp::ControlTrajectory& u) {
    int count = 0;
    for (int t = 0; t < horizon; ++t) {
      for (int i = 0; i < 2; ++i) count += std::abs(u(i, t)) < 1e-6 ? 1 : 0;
    }
    return count;
  };
  std::printf("controls below 1e-6 in magnitude: tron %d, ilqr %d of %d\n", zeros(result.u),
              zeros(baseline.u), 2 * horizon);
  return result.usable() ? 0 : 1;
}
