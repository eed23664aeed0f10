// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The differential-drive task (paper section 6.2, EXPERIMENTS.md section 2): a circular robot
// (radius 1.675) drives from (0, -25) to (0, 25) among 11 round obstacles and 4 walls; each
// obstacle or wall is a hinge max(0, -rho nu d_i(x)) on its signed distance d_i, so the cost is
// zero off the obstacles and grows linearly with penetration.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <vector>

#include "tron/ocp/problem.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace tron::experiments {

/// Continuous kinematics of a differential drive with wheel base 2.58:
///   px' = (vl + vr)/2 cos(h),  py' = (vl + vr)/2 sin(h),  h' = (vr - vl)/2.58,
/// scalar-templated for ocp::make_continuous_dynamics (RK4 by default, as the authors' code;
/// RK3 as the paper says).
struct DiffDriveKinematics {
  double wheel_base = 2.58;

  template <typename Scalar>
  void operator()(const Eigen::Matrix<Scalar, 3, 1>& x,
                  const Eigen::Matrix<Scalar, 2, 1>& u,
                  Eigen::Matrix<Scalar, 3, 1>& xdot) const {
    using std::cos;
    using std::sin;
    const Scalar speed = 0.5 * (u(0) + u(1));
    xdot(0) = speed * cos(x(2));
    xdot(1) = speed * sin(x(2));
    xdot(2) = (u(1) - u(0)) / wheel_base;
  }
};

/// The discrete diff-drive step with analytic Jacobians. With the wheel speeds held over a step
/// the heading rate w = (vr - vl)/2.58 is constant, so every Runge-Kutta stage sees the same w
/// and speed s = (vl + vr)/2, and only the stage headings differ: RK4's four stages sit at
/// h, h + dt w/2 (twice) and h + dt w, and Kutta's RK3's three at h, h + dt w/2, h + dt w, with
/// weights (1, 2+2, 1)/6 and (1, 4, 1)/6: both are Simpson's rule on cos/sin of the heading,
///   p+ = p + dt s/6 (c(h) + 4 c(h + dt w/2) + c(h + dt w)),  c = (cos, sin),  h+ = h + dt w,
/// the same map (up to rounding) as make_continuous_dynamics of DiffDriveKinematics with either
/// integrator, at three sincos and no autodiff per linearisation.
class DiffDriveDynamics final : public ocp::Dynamics {
 public:
  /// Throws std::invalid_argument when dt or wheel_base is not finite and > 0.
  explicit DiffDriveDynamics(double dt, double wheel_base = 2.58);

  int state_dim() const override { return 3; }
  int control_dim() const override { return 2; }
  void step(int t,
            const Eigen::Ref<const Eigen::VectorXd>& x,
            const Eigen::Ref<const Eigen::VectorXd>& u,
            Eigen::Ref<Eigen::VectorXd> x_next) const override;
  void linearize(int t,
                 const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u,
                 Eigen::Ref<Eigen::VectorXd> x_next,
                 Eigen::Ref<Eigen::MatrixXd> fx,
                 Eigen::Ref<Eigen::MatrixXd> fu) const override;
  std::unique_ptr<ocp::Dynamics> clone() const override;

 private:
  double dt_;
  double wheel_base_;
};

/// A round obstacle (centre, radius) of the scene.
struct Obstacle {
  Eigen::Vector2d centre;
  double radius;
};

/// The diff-drive task with EXPERIMENTS.md's settings; `iterations` may be lowered for tests.
struct DiffDriveTask {
  int horizon = 150;
  double dt = 1.0 / 6.0;
  /// RK3 (the paper) instead of RK4 (the authors' code): for these kinematics both are the
  /// same map (DiffDriveDynamics), so the flag is kept for the record and changes nothing.
  bool rk3 = false;
  /// Outer iterations of TRON and iterations of the iLQR baseline (EXPERIMENTS.md: 200).
  int iterations = 200;
  double robot_radius = 1.675;
  double rho = 10.0;
  double nu = 1.0;
  /// The paper's fixed eta (EXPERIMENTS.md), used by paper_tron_options().
  double tron_paper_eta = 1.0;
  /// eta_{k+1} = max(tron_eta_min, tron_eta_decrease * eta_k). The paper keeps eta = 1 fixed;
  /// a geometric decrease (Algorithm 1's schedule) is the default here because with eta fixed
  /// the iteration budget ends with penetrations of 1e-5 (docs/experiments.md). From eta = 6,
  /// halved per outer iteration.
  double tron_eta = 6.0;
  double tron_eta_decrease = 0.5;
  double tron_eta_min = 1e-6;
  /// Inner tolerance schedule eps_k = tron_inner_tolerance * tron_inner_tolerance_decrease^k
  /// (floor: the library's): loose early solves. At the rest start the gradient in u is only 3
  /// (the robot faces sideways, so the pull of the goal is of second order), so the first
  /// outer iteration is a dual update alone; the early smoothed problems are then solved only
  /// to a gradient of 3, 0.9, 0.27, ... With the library's 1e-3 halved, the first seven solves
  /// ran into the 50-iteration cap, and which route the solve ended on changed with a relative
  /// change of 1e-9 in eta (docs/benchmarks.md, "Diff drive").
  double tron_inner_tolerance = 10.0;
  double tron_inner_tolerance_decrease = 0.3;
  /// TRON stops when its stationarity measure is below this (the clearance is then at -1e-8
  /// or better and the objective settled to 1e-9 relative).
  double tron_stationarity_tolerance = 1e-6;
  /// Walls: the free box is [x_min, x_max] x [y_min, y_max].
  double x_min = -20.0, x_max = 20.0, y_min = -30.0, y_max = 30.0;

  /// The 11 obstacles of radius 2.
  static std::vector<Obstacle> obstacles();
  /// Start (0, -25, pi) and goal (0, 25, pi).
  static Eigen::Vector3d start();
  static Eigen::Vector3d goal();

  /// min sum_{t<T} [ (u_t - ubar)'R(u_t - ubar) + sum_{15 terms} max(0, -rho nu d_i(x_t)) ]
  ///     + (x_T - g)'Q(x_T - g),  Q = 30 I, R = 0.6 I, ubar = (2.5, 2.5).
  ocp::Problem problem() const;
  /// Zero controls.
  ocp::ControlTrajectory initial_controls() const;
  /// Duals (0.9, 0.1) on (0, -rho nu d), the eta and inner tolerance schedules above,
  /// `iterations` outer iterations.
  solvers::TronIlqrOptions tron_options() const;
  /// The paper's own TRON setting: tron_options() with eta fixed at tron_paper_eta and the
  /// library's inner tolerance schedule.
  solvers::TronIlqrOptions paper_tron_options() const;
  /// iLQR on the non-smooth cost, `iterations` iterations.
  solvers::IlqrOptions ilqr_options() const;

  /// Smallest signed clearance over x_1..x_T of the path (n x (T+1)) to every obstacle and
  /// wall (negative = penetration).
  double min_clearance(const ocp::StateTrajectory& x) const;
};

}  // namespace tron::experiments
