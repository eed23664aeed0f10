// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Dual checks of TRON's iterate for duals theta on the simplex (one vector per step and term):
//  - stationarity: the gradient in u, through the dynamics (adjoint pass), of the Lagrangian
//    f + sum_ij theta_ij g_ij, and the complementarity sum_ij theta_ij (max_k g_ik - g_ij);
//  - on convex linear problems, the exact lower bound
//      LB(theta) = min over trajectories of f + sum_ij theta_ij g_ij  <=  optimum
//    (weak duality: sum_j theta_j g_j <= max_j g_j). That minimisation is an LQ problem whose
//    data one derivative evaluation gives exactly; one Riccati pass solves it and LB is the
//    Lagrangian evaluated at the rolled-out minimiser (with control bounds, see can_bound()).
#pragma once

#include <limits>
#include <memory>

#include "tron/ocp/dual_weights.hpp"
#include "tron/ocp/problem.hpp"

namespace tron::solvers {

/// What LqCertificate::evaluate() found.
struct DualCheck {
  /// Inf-norm over t of d/du_t [f + sum theta g] (through the dynamics).
  double gradient_norm = std::numeric_limits<double>::quiet_NaN();
  /// sum_ij theta_ij (max_k g_ik - g_ij) >= 0.
  double complementarity = std::numeric_limits<double>::quiet_NaN();
  /// LB(theta): a certified lower bound on the optimum; -inf when the LQ problem is not
  /// strictly convex in u (then no finite bound is claimed); NaN when not computed.
  double lower_bound = std::numeric_limits<double>::quiet_NaN();
  /// False when a bound was asked for but the Riccati pass met a Quu that is not (numerically)
  /// positive definite.
  bool strictly_convex = true;
};

/// Evaluates DualCheck for a problem; sized in the constructor, allocation-free afterwards.
/// The problem must outlive this object.
class LqCertificate {
 public:
  explicit LqCertificate(const ocp::Problem& problem);
  ~LqCertificate();
  LqCertificate(LqCertificate&&) noexcept;
  LqCertificate& operator=(LqCertificate&&) noexcept;

  /// True when lower bounds are available: Problem::is_convex_linear() and, when the problem
  /// has control bounds, every bound finite. (With a box, LB = L(v) + min over the box of
  /// grad L(v)'(w - v) at v the box-constrained minimiser of the Lagrangian found by
  /// control-limited iLQR: exact at the exact minimiser, valid at any v by convexity. A box with
  /// an infinite side gives no such bound: then no certificate, never a wrong one.)
  bool can_bound() const;

  /// At (x, u) (x the rollout of u) with duals `duals` (log-weights): the stationarity
  /// numbers and, when `bound` and can_bound(), the lower bound.
  DualCheck evaluate(const ocp::DualWeights& duals,
                     const ocp::StateTrajectory& x,
                     const ocp::ControlTrajectory& u,
                     bool bound);

  /// Minimiser of the last bound's LQ problem (m x T) and its states (n x (T+1)).
  const ocp::ControlTrajectory& minimiser_controls() const;
  const ocp::StateTrajectory& minimiser_states() const;

  /// Quu of the Riccati pass counts as strictly convex when (min/max Cholesky pivot)^2, an
  /// estimate of its reciprocal condition number, exceeds this (default 1e-13).
  void set_rcond_threshold(double threshold) { rcond_threshold_ = threshold; }

 private:
  struct Impl;
  bool can_bound_;
  double rcond_threshold_ = 1e-13;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tron::solvers
