// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The true non-smooth objective with active-piece derivatives (the paper's iLQR baseline).
#include "tron/solvers/active_piece_objective.hpp"

#include <algorithm>
#include <cmath>

namespace tron::solvers {
ActivePieceObjective::ActivePieceObjective(const ocp::Problem& problem)
    : problem_(&problem), table_(problem), scratch_(problem), w_(scratch_.g.size()), no_u_(0) {}

double ActivePieceObjective::value(int t,
                                   const Eigen::Ref<const Eigen::VectorXd>& x,
                                   const Eigen::Ref<const Eigen::VectorXd>& u) {
  const ocp::Cost& cost = t < problem_->horizon() ? problem_->stage_cost()
                                                  : problem_->terminal_cost();
  double total = cost.smooth() != nullptr ? cost.smooth()->value(t, x, u) : 0.0;
  for (int i = 0; i < cost.num_max_terms(); ++i) {
    const detail::TermEntry& e = table_.entry(t, i);
    if (e.kind == detail::TermKind::kControlAbs) {
      total += std::abs(e.a * u[e.index]);
      continue;
    }
    total += table_.evaluate(cost, t, i, e, x, u, false, scratch_).g.maxCoeff();
  }
  return total;
}

double ActivePieceObjective::evaluate(int t,
                                      const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& u,
                                      Eigen::Ref<Eigen::VectorXd>& lx,
                                      Eigen::Ref<Eigen::VectorXd>& lu,
                                      Eigen::Ref<Eigen::MatrixXd>& lxx,
                                      Eigen::Ref<Eigen::MatrixXd>& lux,
                                      Eigen::Ref<Eigen::MatrixXd>& luu,
                                      bool hessians) {
  const ocp::Cost& cost = t < problem_->horizon() ? problem_->stage_cost()
                                                  : problem_->terminal_cost();
  detail::set_zero(lx);
  detail::set_zero(lu);
  detail::set_zero(lxx);
  detail::set_zero(lux);
  detail::set_zero(luu);
  double total = 0.0;
  if (cost.smooth() != nullptr)
    total = cost.smooth()->add_derivatives(t, x, u, lx, lu, lxx, lux, luu);
  for (int i = 0; i < cost.num_max_terms(); ++i) {
    const detail::TermEntry& e = table_.entry(t, i);
    if (e.kind == detail::TermKind::kControlAbs) {
      const double v = e.a * u[e.index];
      total += std::abs(v);
      lu[e.index] += v >= 0.0 ? e.a : -e.a;  // first maximiser on ties
      continue;
    }
    const detail::TermPieces p = table_.evaluate(cost, t, i, e, x, u, true, scratch_);
    Eigen::Index active = 0;
    total += p.g.maxCoeff(&active);  // first maximiser on ties
    lx += p.gx.col(active);
    lu += p.gu.col(active);
    if (hessians && e.curved) {
      auto w = w_.head(e.pieces);
      w.setZero();
      w[active] = 1.0;
      cost.max_term(i).add_weighted_hessians(t, x, u, w, lxx, lux, luu);
    }
  }
  return total;
}

double ActivePieceObjective::total(const ocp::StateTrajectory& x, const ocp::ControlTrajectory& u) {
  const int horizon = problem_->horizon();
  double sum = 0.0;
  for (int t = 0; t < horizon; ++t) sum += value(t, x.col(t), u.col(t));
  return sum + value(horizon, x.col(horizon), no_u_);
}

}  // namespace tron::solvers
