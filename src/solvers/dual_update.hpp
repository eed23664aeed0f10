// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Not API. TRON's dual update over a trajectory (paper Algorithm 2, line 6): for every step and
// max-term theta <- softmax(log theta + g(x_t, u_t) / eta), with the complementarity
// sum_tij theta_tij (max_k g_tik - g_tij) of the new duals; the one loop shared by TRON-iLQR
// and the augmented Lagrangian (the per-term step is core::dual_step).
#pragma once

#include <Eigen/Core>

#include "tron/ocp/dual_weights.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/solvers/detail/term_table.hpp"

namespace tron::solvers::detail {

class DualUpdate {
 public:
  /// `problem` and `table` (built for it, or for a problem with the same max-terms) are
  /// referenced and must outlive this object. Allocates only here.
  DualUpdate(const ocp::Problem& problem, const TermTable& table);

  /// Updates every term's duals at (x, u) (x the rollout of u) and returns the complementarity
  /// of the new duals. Allocation-free.
  double update(const ocp::StateTrajectory& x,
                const ocp::ControlTrajectory& u,
                double eta,
                ocp::DualWeights& duals);
  /// The complementarity of `duals` (log-weights, need not be normalised) at (x, u), without
  /// updating them.
  double complementarity(const ocp::StateTrajectory& x,
                         const ocp::ControlTrajectory& u,
                         const ocp::DualWeights& duals);

 private:
  // Piece values of term i at step t into g_ (its head).
  Eigen::Ref<Eigen::VectorXd> values(int t,
                                     int i,
                                     const ocp::StateTrajectory& x,
                                     const ocp::ControlTrajectory& u);

  const ocp::Problem* problem_;
  const TermTable* table_;
  Eigen::VectorXd g_;  // the largest term's piece count
};

}  // namespace tron::solvers::detail
