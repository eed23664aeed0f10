// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The true non-smooth objective with active-piece derivatives (the paper's iLQR baseline).
#include "tron/solvers/active_piece_objective.hpp"

#include <algorithm>
#include <cmath>

namespace tron::solvers {
namespace {

int largest_piece_count(const ocp::Problem& problem) {
  return std::max({1, problem.stage_cost().max_pieces(), problem.terminal_cost().max_pieces()});
}

}  // namespace

ActivePieceObjective::ActivePieceObjective(const ocp::Problem& problem)
    : problem_(&problem),
      table_(problem),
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
  const int m = static_cast<int>(u.size());
  for (int i = 0; i < cost.num_max_terms(); ++i) {
    const detail::TermEntry& e = table_.entry(t, i);
    if (e.kind == detail::TermKind::kControlAbs) {
      total += std::abs(e.a * u[e.index]);
      continue;
    }
    auto g = g_.head(e.pieces);
    if (e.kind == detail::TermKind::kAffine) {
      g = table_.b(e, m);
      g.noalias() += table_.gx(e).transpose() * x;
      if (m > 0) g.noalias() += table_.gu(e, m).transpose() * u;
    } else {
      cost.max_term(i).values(t, x, u, g);
    }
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
    const detail::TermEntry& e = table_.entry(t, i);
    if (e.kind == detail::TermKind::kControlAbs) {
      const double v = e.a * u[e.index];
      total += std::abs(v);
      lu[e.index] += v >= 0.0 ? e.a : -e.a;  // first maximiser on ties
      continue;
    }
    const ocp::MaxTerm& term = cost.max_term(i);
    const int k = e.pieces;
    auto g = g_.head(k);
    auto gx = gx_.leftCols(k);
    auto gu = gu_.topLeftCorner(m, k);
    if (e.kind == detail::TermKind::kAffine) {
      gx = table_.gx(e);
      gu = table_.gu(e, m);
      g = table_.b(e, m);
      g.noalias() += gx.transpose() * x;
      if (m > 0) g.noalias() += gu.transpose() * u;
    } else {
      term.jacobians(t, x, u, g, gx, gu);
    }
    Eigen::Index active = 0;
    total += g.maxCoeff(&active);  // first maximiser on ties
    lx += gx.col(active);
    lu += gu.col(active);
    if (e.kind == detail::TermKind::kGeneral && !term.is_affine()) {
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
