// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The paper's non-smooth baseline as a StageObjective: the true cost f_t + sum_i max_j g_tij,
// whose "derivatives" are those of f_t plus, for each max-term, its active piece's gradient and
// Hessian (the first maximiser on ties).
#pragma once

#include <Eigen/Core>

#include "tron/ocp/problem.hpp"
#include "tron/solvers/detail/term_table.hpp"
#include "tron/solvers/stage_objective.hpp"

namespace tron::solvers {

/// True non-smooth objective of a problem, differentiated piecewise (active pieces). value() is
/// exact and is what every solver reports as `objective`. The problem must outlive this object.
/// Allocates only in its constructor.
class ActivePieceObjective final : public StageObjectiveWithGradient {
 public:
  explicit ActivePieceObjective(const ocp::Problem& problem);

  double value(int t,
               const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& u) override;

  /// True objective of a whole trajectory (x: n x (T+1), u: m x T); no allocation.
  double total(const ocp::StateTrajectory& x, const ocp::ControlTrajectory& u);

 private:
  // No second derivatives of the max-terms when `hessians` is false.
  double evaluate(int t,
                  const Eigen::Ref<const Eigen::VectorXd>& x,
                  const Eigen::Ref<const Eigen::VectorXd>& u,
                  Eigen::Ref<Eigen::VectorXd>& lx,
                  Eigen::Ref<Eigen::VectorXd>& lu,
                  Eigen::Ref<Eigen::MatrixXd>& lxx,
                  Eigen::Ref<Eigen::MatrixXd>& lux,
                  Eigen::Ref<Eigen::MatrixXd>& luu,
                  bool hessians) override;

  const ocp::Problem* problem_;
  detail::TermTable table_;
  detail::TermScratch scratch_;  // piece values and Jacobians
  Eigen::VectorXd w_;            // one-hot weights (K_max)
  Eigen::VectorXd no_u_;         // size 0: the terminal control
};

}  // namespace tron::solvers
