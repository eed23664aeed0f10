// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Classifies and caches every (step, max-term) of a problem; see detail/term_table.hpp.
#include "tron/solvers/detail/term_table.hpp"

namespace tron::solvers::detail {

TermTable::TermTable(const ocp::Problem& problem) : n_(problem.state_dim()) {
  const int T = problem.horizon();
  const int m = problem.control_dim();
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n_);
  for (int t = 0; t <= T; ++t) {
    const bool terminal = t == T;
    const ocp::Cost& cost = terminal ? problem.terminal_cost() : problem.stage_cost();
    const int mt = terminal ? 0 : m;
    const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(mt);
    step_offset_.push_back(static_cast<int>(entries_.size()));
    for (int i = 0; i < cost.num_max_terms(); ++i) {
      const ocp::MaxTerm& term = cost.max_term(i);
      TermEntry e;
      e.pieces = term.num_pieces();
      if (term.is_affine()) {
        Eigen::VectorXd g(e.pieces);
        Eigen::MatrixXd gx(n_, e.pieces), gu(mt, e.pieces);
        term.jacobians(t, x0, u0, g, gx, gu);
        int nonzero_rows = 0;
        int row = -1;
        for (int r = 0; r < mt; ++r) {
          if (gu.row(r).cwiseAbs().maxCoeff() > 0.0) {
            ++nonzero_rows;
            row = r;
          }
        }
        if (e.pieces == 2 && g.isZero(0.0) && gx.isZero(0.0) && nonzero_rows == 1 &&
            gu(row, 0) == -gu(row, 1)) {
          e.kind = TermKind::kControlAbs;
          e.index = row;
          e.a = gu(row, 0);
        } else {
          e.kind = TermKind::kAffine;
          e.offset = static_cast<Eigen::Index>(data_.size());
          data_.insert(data_.end(), gx.data(), gx.data() + gx.size());
          data_.insert(data_.end(), gu.data(), gu.data() + gu.size());
          data_.insert(data_.end(), g.data(), g.data() + g.size());
        }
      }
      entries_.push_back(e);
    }
  }
  step_offset_.push_back(static_cast<int>(entries_.size()));
}

}  // namespace tron::solvers::detail
