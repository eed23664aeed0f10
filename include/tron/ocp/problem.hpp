// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// A trajectory optimisation problem (paper problem A without side constraints): horizon T,
// fixed x_0, dynamics, stage cost l_t (t = 0..T-1) and terminal cost l_T. Plain data: it holds
// no solver state, and a solver keeps a reference to it.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "tron/ocp/cost.hpp"
#include "tron/ocp/dynamics.hpp"

namespace tron::ocp {

/// Trajectories are stored column-wise: x is n x (T+1) (column t = x_t), u is m x T.
using StateTrajectory = Eigen::MatrixXd;
using ControlTrajectory = Eigen::MatrixXd;

/// min_u sum_{t<T} l_t(x_t, u_t) + l_T(x_T)  s.t.  x_{t+1} = F_t(x_t, u_t), x_0 given.
/// Time-varying costs are written inside the cost objects, which receive t.
class Problem {
 public:
  /// Throws std::invalid_argument on horizon < 1, a null model, x0 of the wrong size or
  /// non-finite, or a terminal max-term that depends on u (checked via sizes only).
  Problem(int horizon,
          Eigen::VectorXd x0,
          std::unique_ptr<Dynamics> dynamics,
          Cost stage_cost,
          Cost terminal_cost);

  Problem(const Problem& other);
  Problem& operator=(const Problem& other);
  Problem(Problem&&) noexcept = default;
  Problem& operator=(Problem&&) noexcept = default;

  int horizon() const { return horizon_; }
  int state_dim() const { return dynamics_->state_dim(); }
  int control_dim() const { return dynamics_->control_dim(); }
  const Eigen::VectorXd& x0() const { return x0_; }
  const Dynamics& dynamics() const { return *dynamics_; }
  const Cost& stage_cost() const { return stage_cost_; }
  const Cost& terminal_cost() const { return terminal_cost_; }

  /// Replaces x0 (same size, finite), e.g. for receding-horizon use.
  void set_x0(const Eigen::Ref<const Eigen::VectorXd>& x0);

  /// Rolls u (m x T) out from x0 into x (n x (T+1), resized if needed).
  /// Returns false (and stops) at the first non-finite state.
  bool rollout(const ControlTrajectory& u, StateTrajectory& x) const;

  /// The true non-smooth objective sum_t l_t(x_t, u_t) + l_T(x_T) of a given (x, u);
  /// does not check that x is the rollout of u. Allocates nothing beyond one piece buffer.
  double objective(const StateTrajectory& x, const ControlTrajectory& u) const;

  /// Rolls u out and returns its true objective (+inf when the rollout is not finite).
  double objective(const ControlTrajectory& u) const;

  /// True when the dynamics are linear, the smooth parts convex quadratics and every piece
  /// affine: the problem is convex and TRON-iLQR can certify optimality.
  bool is_convex_linear() const;

  /// Throws std::invalid_argument naming the problem when u is not m x T or not finite.
  /// Does not check the control bounds: solvers project initial controls onto the box.
  void check_controls(const ControlTrajectory& u) const;

  /// Control bounds u_min <= u_t <= u_max for every t = 0..T-1 (componentwise, the same box
  /// at every step). Components may be -inf / +inf (unbounded); u_min(i) == u_max(i) fixes a
  /// component. Throws std::invalid_argument naming the argument (u_min or u_max) on a wrong
  /// size, a NaN, u_min(i) = +inf, u_max(i) = -inf, or u_min(i) > u_max(i) (an empty box).
  /// A box with every component unbounded clears the bounds (has_control_bounds() is false).
  void set_control_bounds(const Eigen::VectorXd& u_min, const Eigen::VectorXd& u_max);
  /// Removes the control bounds.
  void clear_control_bounds();
  /// True when some component of the box is finite.
  bool has_control_bounds() const { return has_control_bounds_; }
  /// The box (size m; -inf / +inf when there are no bounds).
  const Eigen::VectorXd& control_min() const { return u_min_; }
  const Eigen::VectorXd& control_max() const { return u_max_; }

  /// True when every u(i, t) lies in [u_min(i) - tol, u_max(i) + tol] (always true without
  /// bounds). u must be m x T.
  bool controls_within_bounds(const ControlTrajectory& u, double tol = 0.0) const;
  /// The largest bound violation max(u_min - u, u - u_max, 0) over all components and steps.
  double control_bound_violation(const ControlTrajectory& u) const;
  /// Projects u (m x T) onto the box in place (no-op without bounds); returns the number of
  /// entries that moved.
  int project_controls(ControlTrajectory& u) const;

 private:
  int horizon_;
  Eigen::VectorXd x0_;
  std::unique_ptr<Dynamics> dynamics_;
  Cost stage_cost_;
  Cost terminal_cost_;
  Eigen::VectorXd u_min_;
  Eigen::VectorXd u_max_;
  bool has_control_bounds_ = false;
};

}  // namespace tron::ocp
