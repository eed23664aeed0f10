// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The differential-drive problem built from the public API: RK4 kinematics with autodiff
// Jacobians, quadratic control and goal costs, one hinge max-term per obstacle and wall.
#include "experiments/diffdrive.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "tron/ocp/integrators.hpp"
#include "tron/ocp/quadratic_cost.hpp"

namespace tron::experiments {
namespace {

// max(0, -s d(x)) with s = rho nu and d the signed clearance of the robot to a disc
// (|p - c| - radius) or to a wall (normal' p - offset, the wall's half-plane being
// normal' p >= offset). Pieces: (0, -s d).
class ClearanceHinge final : public ocp::MaxTerm {
 public:
  static ClearanceHinge disc(const Eigen::Vector2d& centre, double radius, double scale) {
    return ClearanceHinge(true, centre, radius, scale);
  }
  static ClearanceHinge wall(const Eigen::Vector2d& normal, double offset, double scale) {
    return ClearanceHinge(false, normal, offset, scale);
  }

  int num_pieces() const override { return 2; }

  void values(int,
              const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>&,
              Eigen::Ref<Eigen::VectorXd> g) const override {
    g(0) = 0.0;
    g(1) = -scale_ * clearance(x(0), x(1));
  }

  void jacobians(int,
                 const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>&,
                 Eigen::Ref<Eigen::VectorXd> g,
                 Eigen::Ref<Eigen::MatrixXd> gx,
                 Eigen::Ref<Eigen::MatrixXd> gu) const override {
    gx.setZero();
    gu.setZero();
    g(0) = 0.0;
    if (is_disc_) {
      const double dx = x(0) - vector_(0), dy = x(1) - vector_(1);
      const double r = std::max(std::hypot(dx, dy), kTiny);
      g(1) = -scale_ * (r - scalar_);
      gx(0, 1) = -scale_ * dx / r;
      gx(1, 1) = -scale_ * dy / r;
    } else {
      g(1) = -scale_ * (vector_.dot(x.head<2>()) - scalar_);
      gx(0, 1) = -scale_ * vector_(0);
      gx(1, 1) = -scale_ * vector_(1);
    }
  }

  void add_weighted_hessians(int,
                             const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>&,
                             const Eigen::Ref<const Eigen::VectorXd>& w,
                             Eigen::Ref<Eigen::MatrixXd> lxx,
                             Eigen::Ref<Eigen::MatrixXd>,
                             Eigen::Ref<Eigen::MatrixXd>) const override {
    if (!is_disc_) return;
    // hess |p - c| = (I - n n') / r: the piece -s d is concave.
    const double dx = x(0) - vector_(0), dy = x(1) - vector_(1);
    const double r = std::max(std::hypot(dx, dy), kTiny);
    const double nx = dx / r, ny = dy / r;
    const double k = -w(1) * scale_ / r;
    lxx(0, 0) += k * (1.0 - nx * nx);
    lxx(0, 1) += -k * nx * ny;
    lxx(1, 0) += -k * nx * ny;
    lxx(1, 1) += k * (1.0 - ny * ny);
  }

  bool is_affine() const override { return !is_disc_; }

  std::unique_ptr<ocp::MaxTerm> clone() const override {
    return std::make_unique<ClearanceHinge>(*this);
  }

  double clearance(double px, double py) const {
    if (is_disc_) return std::hypot(px - vector_(0), py - vector_(1)) - scalar_;
    return vector_(0) * px + vector_(1) * py - scalar_;
  }

 private:
  static constexpr double kTiny = 1e-12;
  ClearanceHinge(bool is_disc, const Eigen::Vector2d& vector, double scalar, double scale)
      : is_disc_(is_disc), vector_(vector), scalar_(scalar), scale_(scale) {}

  bool is_disc_;
  Eigen::Vector2d vector_;  // disc centre or wall normal
  double scalar_;           // disc radius (robot included) or wall offset
  double scale_;            // rho nu
};

std::vector<ClearanceHinge> scene_terms(const DiffDriveTask& task) {
  const double s = task.rho * task.nu;
  std::vector<ClearanceHinge> terms;
  for (const Obstacle& o : DiffDriveTask::obstacles()) {
    terms.push_back(ClearanceHinge::disc(o.centre, o.radius + task.robot_radius, s));
  }
  // Bottom/left walls (x >= x_min + r), then top/right (x <= x_max - r), as the authors order.
  terms.push_back(ClearanceHinge::wall({1.0, 0.0}, task.x_min + task.robot_radius, s));
  terms.push_back(ClearanceHinge::wall({0.0, 1.0}, task.y_min + task.robot_radius, s));
  terms.push_back(ClearanceHinge::wall({-1.0, 0.0}, -(task.x_max - task.robot_radius), s));
  terms.push_back(ClearanceHinge::wall({0.0, -1.0}, -(task.y_max - task.robot_radius), s));
  return terms;
}

}  // namespace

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
  for (const ClearanceHinge& term : scene_terms(*this)) {
    stage.add_max_term(std::make_unique<ClearanceHinge>(term));
  }

  auto goal_cost = std::make_unique<ocp::QuadraticCost>(30.0 * Eigen::MatrixXd::Identity(3, 3));
  goal_cost->set_state_reference(goal());
  ocp::Cost terminal;
  terminal.set_smooth(std::move(goal_cost));

  auto dynamics = ocp::make_continuous_dynamics<3, 2>(
      DiffDriveKinematics{}, dt, rk3 ? ocp::Integrator::kRk3 : ocp::Integrator::kRk4);
  return ocp::Problem(horizon, start(), std::move(dynamics), std::move(stage),
                      std::move(terminal));
}

ocp::ControlTrajectory DiffDriveTask::initial_controls() const {
  return ocp::ControlTrajectory::Zero(2, horizon);
}

solvers::TronIlqrOptions DiffDriveTask::tron_options() const {
  solvers::TronIlqrOptions options;
  options.max_iterations = iterations;
  options.eta_initial = tron_eta;
  options.eta_decrease = tron_eta_decrease;
  options.eta_min = std::min(tron_eta_min, tron_eta);
  options.initial_theta = Eigen::Vector2d(0.9, 0.1);
  options.stationarity_tolerance = tron_stationarity_tolerance;
  return options;
}

solvers::TronIlqrOptions DiffDriveTask::paper_tron_options() const {
  solvers::TronIlqrOptions options = tron_options();
  options.eta_initial = options.eta_min = tron_paper_eta;
  options.eta_decrease = 1.0;
  return options;
}

solvers::IlqrOptions DiffDriveTask::ilqr_options() const {
  solvers::IlqrOptions options;
  options.max_iterations = iterations;
  return options;
}

double DiffDriveTask::min_clearance(const ocp::StateTrajectory& x) const {
  double best = std::numeric_limits<double>::infinity();
  const std::vector<ClearanceHinge> terms = scene_terms(*this);
  for (Eigen::Index t = 0; t < x.cols(); ++t) {
    for (const ClearanceHinge& term : terms) best = std::min(best, term.clearance(x(0, t), x(1, t)));
  }
  return best;
}

}  // namespace tron::experiments
