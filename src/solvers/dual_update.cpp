// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// TRON's dual update over a trajectory; see dual_update.hpp.
#include "dual_update.hpp"

#include <algorithm>

#include "tron/core/smoothing.hpp"

namespace tron::solvers::detail {

DualUpdate::DualUpdate(const ocp::Problem& problem, const TermTable& table)
    : problem_(&problem),
      table_(&table),
      g_(std::max({1, problem.stage_cost().max_pieces(), problem.terminal_cost().max_pieces()})) {}

Eigen::Ref<Eigen::VectorXd> DualUpdate::values(int t,
                                               int i,
                                               const ocp::StateTrajectory& x,
                                               const ocp::ControlTrajectory& u) {
  const bool terminal = t == problem_->horizon();
  const ocp::Cost& cost = terminal ? problem_->terminal_cost() : problem_->stage_cost();
  const ocp::MaxTerm& term = cost.max_term(i);
  Eigen::Ref<Eigen::VectorXd> g = g_.head(term.num_pieces());
  if (terminal) {
    term.values(t, x.col(t), u.col(0).head(0), g);
  } else {
    term.values(t, x.col(t), u.col(t), g);
  }
  return g;
}

double DualUpdate::update(const ocp::StateTrajectory& x,
                          const ocp::ControlTrajectory& u,
                          double eta,
                          ocp::DualWeights& duals) {
  const int T = problem_->horizon();
  double complementarity = 0.0;
  for (int t = 0; t <= T; ++t) {
    const ocp::Cost& cost = t == T ? problem_->terminal_cost() : problem_->stage_cost();
    for (int i = 0; i < cost.num_max_terms(); ++i) {
      const TermEntry& e = table_->entry(t, i);
      if (e.kind == TermKind::kControlAbs) {
        // |a u_j| (an L1 cost): the pieces (a u_j, -a u_j) without the term's virtual call;
        // the same numbers as the general path.
        const double g1 = e.a * u(e.index, t);
        complementarity += core::dual_step2(g1, -g1, eta, duals.log_theta(t, i).data());
        continue;
      }
      complementarity += core::dual_step(values(t, i, x, u), eta, duals.log_theta(t, i));
    }
  }
  return complementarity;
}

double DualUpdate::complementarity(const ocp::StateTrajectory& x,
                                   const ocp::ControlTrajectory& u,
                                   const ocp::DualWeights& duals) {
  const int T = problem_->horizon();
  double complementarity = 0.0;
  for (int t = 0; t <= T; ++t) {
    const ocp::Cost& cost = t == T ? problem_->terminal_cost() : problem_->stage_cost();
    for (int i = 0; i < cost.num_max_terms(); ++i) {
      complementarity += core::complementarity(values(t, i, x, u), duals.log_theta(t, i));
    }
  }
  return complementarity;
}

}  // namespace tron::solvers::detail
