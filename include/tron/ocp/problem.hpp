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
  void check_controls(const ControlTrajectory& u) const;

 private:
  int horizon_;
  Eigen::VectorXd x0_;
  std::unique_ptr<Dynamics> dynamics_;
  Cost stage_cost_;
  Cost terminal_cost_;
};

}  // namespace tron::ocp
