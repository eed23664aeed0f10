// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The differential-drive problem built from the public API: the RK4 step with analytic
// Jacobians, quadratic control and goal costs, one hinge max-term per obstacle and wall.
#include "experiments/diffdrive.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/quadratic_cost.hpp"

namespace tron::experiments {
namespace {

// The 15 clearances of the scene, in the authors' order: the 11 obstacles, then the bottom/left
// walls (x >= x_min + r), then the top/right ones (x <= x_max - r). A wall is the half-plane
// normal' p >= offset.
struct Wall {
  Eigen::Vector2d normal;
  double offset;
};

std::vector<Wall> walls(const DiffDriveTask& task) {
  const double r = task.robot_radius;
  return {{{1.0, 0.0}, task.x_min + r},
          {{0.0, 1.0}, task.y_min + r},
          {{-1.0, 0.0}, -(task.x_max - r)},
          {{0.0, -1.0}, -(task.y_max - r)}};
}

}  // namespace

DiffDriveDynamics::DiffDriveDynamics(double dt, double wheel_base)
    : dt_(dt), wheel_base_(wheel_base) {
  if (!std::isfinite(dt) || dt <= 0.0) {
    throw std::invalid_argument("DiffDriveDynamics: dt = " + std::to_string(dt) +
                                ": must be finite and > 0");
  }
  if (!std::isfinite(wheel_base) || wheel_base <= 0.0) {
    throw std::invalid_argument("DiffDriveDynamics: wheel_base = " + std::to_string(wheel_base) +
                                ": must be finite and > 0");
  }
}

void DiffDriveDynamics::step(int,
                             const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>& u,
                             Eigen::Ref<Eigen::VectorXd> x_next) const {
  const double s = 0.5 * (u[0] + u[1]);
  const double w = (u[1] - u[0]) / wheel_base_;
  const double h = x[2];
  const double a = dt_ / 6.0;
  const double hm = h + 0.5 * dt_ * w, h4 = h + dt_ * w;
  const double c = std::cos(h) + 4.0 * std::cos(hm) + std::cos(h4);
  const double sn = std::sin(h) + 4.0 * std::sin(hm) + std::sin(h4);
  x_next[0] = x[0] + a * s * c;
  x_next[1] = x[1] + a * s * sn;
  x_next[2] = h4;
}

void DiffDriveDynamics::linearize(int,
                                  const Eigen::Ref<const Eigen::VectorXd>& x,
                                  const Eigen::Ref<const Eigen::VectorXd>& u,
                                  Eigen::Ref<Eigen::VectorXd> x_next,
                                  Eigen::Ref<Eigen::MatrixXd> fx,
                                  Eigen::Ref<Eigen::MatrixXd> fu) const {
  const double s = 0.5 * (u[0] + u[1]);
  const double w = (u[1] - u[0]) / wheel_base_;
  const double h = x[2];
  const double a = dt_ / 6.0;
  const double hm = h + 0.5 * dt_ * w, h4 = h + dt_ * w;
  const double c1 = std::cos(h), s1 = std::sin(h);
  const double cm = std::cos(hm), sm = std::sin(hm);
  const double c4 = std::cos(h4), s4 = std::sin(h4);
  const double c = c1 + 4.0 * cm + c4;
  const double sn = s1 + 4.0 * sm + s4;
  x_next[0] = x[0] + a * s * c;
  x_next[1] = x[1] + a * s * sn;
  x_next[2] = h4;
  // d/dh, d/ds and d/dw of the two position components; s = (vl + vr)/2, w = (vr - vl)/L.
  const double px_w = -a * s * dt_ * (2.0 * sm + s4), py_w = a * s * dt_ * (2.0 * cm + c4);
  const double inv_l = 1.0 / wheel_base_;
  fx(0, 0) = 1.0, fx(0, 1) = 0.0, fx(0, 2) = -a * s * sn;
  fx(1, 0) = 0.0, fx(1, 1) = 1.0, fx(1, 2) = a * s * c;
  fx(2, 0) = 0.0, fx(2, 1) = 0.0, fx(2, 2) = 1.0;
  fu(0, 0) = 0.5 * a * c - inv_l * px_w, fu(0, 1) = 0.5 * a * c + inv_l * px_w;
  fu(1, 0) = 0.5 * a * sn - inv_l * py_w, fu(1, 1) = 0.5 * a * sn + inv_l * py_w;
  fu(2, 0) = -dt_ * inv_l, fu(2, 1) = dt_ * inv_l;
}

std::unique_ptr<ocp::Dynamics> DiffDriveDynamics::clone() const {
  return std::make_unique<DiffDriveDynamics>(*this);
}

std::vector<Obstacle> DiffDriveTask::obstacles() {
  const double r2 = std::sqrt(2.0);
  return {{{0.0, -13.5}, 2.0}, {{10.0, -5.0}, 2.0},  {{-9.5, -5.0}, 2.0},
          {{-2.0, 3.0}, 2.0},  {{8.0, 7.0}, 2.0},    {{11.0, 20.0}, 2.0},
          {{-12.0, 8.0}, 2.0}, {{-11.0, 21.0}, 2.0}, {{-1.0, 16.0}, 2.0},
          {{-11.0, -19.0}, 2.0}, {{10.0 + r2, -15.0 - r2}, 2.0}};
}

Eigen::Vector3d DiffDriveTask::start() { return {0.0, -25.0, M_PI}; }
Eigen::Vector3d DiffDriveTask::goal() { return {0.0, 25.0, M_PI}; }

ocp::Problem DiffDriveTask::problem() const {
  auto control_cost = std::make_unique<ocp::QuadraticCost>(Eigen::MatrixXd::Zero(3, 3),
                                                           0.6 * Eigen::MatrixXd::Identity(2, 2));
  control_cost->set_control_reference(Eigen::Vector2d(2.5, 2.5));
  ocp::Cost stage;
  stage.set_smooth(std::move(control_cost));
  // max(0, -s d_i) with s = rho nu: an analytic disc hinge per obstacle (d = |p - c| - 2 - r),
  // an affine hinge max(0, s (offset - normal' p)) per wall.
  const double s = rho * nu;
  for (const Obstacle& o : obstacles()) {
    stage.add_max_term(ocp::disc_hinge(0, 1, o.centre, o.radius + robot_radius, s));
  }
  for (const Wall& w : walls(*this)) {
    stage.add_max_term(ocp::hinge(-w.normal, Eigen::VectorXd(), w.offset, s));
  }

  auto goal_cost = std::make_unique<ocp::QuadraticCost>(30.0 * Eigen::MatrixXd::Identity(3, 3));
  goal_cost->set_state_reference(goal());
  ocp::Cost terminal;
  terminal.set_smooth(std::move(goal_cost));

  // RK4 and Kutta's RK3 are the same map here (DiffDriveDynamics), so `rk3` changes nothing;
  // the analytic Jacobians replace autodiff through the integrator.
  return ocp::Problem(horizon, start(), std::make_unique<DiffDriveDynamics>(dt), std::move(stage),
                      std::move(terminal));
}

ocp::ControlTrajectory DiffDriveTask::initial_controls() const {
  return ocp::ControlTrajectory::Zero(2, horizon);
}

solvers::TronIlqrOptions DiffDriveTask::tron_options() const {
  solvers::TronIlqrOptions options;
  options.max_iterations = iterations;
  options.schedule.eta_initial = tron_eta;
  options.schedule.eta_decrease = tron_eta_decrease;
  options.schedule.eta_min = std::min(tron_eta_min, tron_eta);
  options.initial_theta = Eigen::Vector2d(0.9, 0.1);
  options.stationarity_tolerance = tron_stationarity_tolerance;
  options.schedule.inner_tolerance_initial = tron_inner_tolerance;
  options.schedule.inner_tolerance_decrease = tron_inner_tolerance_decrease;
  return options;
}

solvers::TronIlqrOptions DiffDriveTask::paper_tron_options() const {
  solvers::TronIlqrOptions options = tron_options();
  options.schedule.eta_initial = options.schedule.eta_min = tron_paper_eta;
  options.schedule.eta_decrease = 1.0;
  const solvers::TronIlqrOptions library;
  options.schedule.inner_tolerance_initial = library.schedule.inner_tolerance_initial;
  options.schedule.inner_tolerance_decrease = library.schedule.inner_tolerance_decrease;
  return options;
}

solvers::IlqrOptions DiffDriveTask::ilqr_options() const {
  solvers::IlqrOptions options;
  options.max_iterations = iterations;
  return options;
}

double DiffDriveTask::min_clearance(const ocp::StateTrajectory& x) const {
  double best = std::numeric_limits<double>::infinity();
  const std::vector<Obstacle> discs = obstacles();
  const std::vector<Wall> sides = walls(*this);
  for (Eigen::Index t = 0; t < x.cols(); ++t) {
    const Eigen::Vector2d p = x.col(t).head<2>();
    for (const Obstacle& o : discs) best = std::min(best, (p - o.centre).norm() - o.radius - robot_radius);
    for (const Wall& w : sides) best = std::min(best, w.normal.dot(p) - w.offset);
  }
  return best;
}

}  // namespace tron::experiments
