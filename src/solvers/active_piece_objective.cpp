// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The true non-smooth objective with active-piece derivatives (the paper's iLQR baseline).
#include "tron/solvers/active_piece_objective.hpp"

#include <algorithm>

namespace tron::solvers {
namespace {

int largest_piece_count(const ocp::Problem& problem) {
  return std::max({1, problem.stage_cost().max_pieces(), problem.terminal_cost().max_pieces()});
}

}  // namespace

ActivePieceObjective::ActivePieceObjective(const ocp::Problem& problem)
    : problem_(&problem),
      g_(largest_piece_count(problem)),
      w_(largest_piece_count(problem)),
      gx_(problem.state_dim(), largest_piece_count(problem)),
      gu_(problem.control_dim(), largest_piece_count(problem)),
      no_u_(0) {}

double ActivePieceObjective::value(int t,
                                   const Eigen::Ref<const Eigen::VectorXd>& x,
                                   const Eigen::Ref<const Eigen::VectorXd>& u) {
  const ocp::Cost& cost = t < problem_->horizon() ? problem_->stage_cost()
                                                  : problem_->terminal_cost();
  double total = cost.smooth() != nullptr ? cost.smooth()->value(t, x, u) : 0.0;
  for (int i = 0; i < cost.num_max_terms(); ++i) {
    const ocp::MaxTerm& term = cost.max_term(i);
    auto g = g_.head(term.num_pieces());
    term.values(t, x, u, g);
    total += g.maxCoeff();
  }
  return total;
}

double ActivePieceObjective::derivatives(int t,
                                         const Eigen::Ref<const Eigen::VectorXd>& x,
                                         const Eigen::Ref<const Eigen::VectorXd>& u,
                                         Eigen::Ref<Eigen::VectorXd> lx,
                                         Eigen::Ref<Eigen::VectorXd> lu,
                                         Eigen::Ref<Eigen::MatrixXd> lxx,
                                         Eigen::Ref<Eigen::MatrixXd> lux,
                                         Eigen::Ref<Eigen::MatrixXd> luu) {
  const ocp::Cost& cost = t < problem_->horizon() ? problem_->stage_cost()
                                                  : problem_->terminal_cost();
  lx.setZero();
  lu.setZero();
  lxx.setZero();
  lux.setZero();
  luu.setZero();
  double total = 0.0;
  if (cost.smooth() != nullptr) total = cost.smooth()->add_derivatives(t, x, u, lx, lu, lxx, lux, luu);
  const int m = static_cast<int>(u.size());
  for (int i = 0; i < cost.num_max_terms(); ++i) {
    const ocp::MaxTerm& term = cost.max_term(i);
    const int k = term.num_pieces();
    auto g = g_.head(k);
    auto gx = gx_.leftCols(k);
    auto gu = gu_.topLeftCorner(m, k);
    term.jacobians(t, x, u, g, gx, gu);
    Eigen::Index active = 0;
    total += g.maxCoeff(&active);  // first maximiser on ties
    lx += gx.col(active);
    lu += gu.col(active);
    if (!term.is_affine()) {
      auto w = w_.head(k);
      w.setZero();
      w[active] = 1.0;
      term.add_weighted_hessians(t, x, u, w, lxx, lux, luu);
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
