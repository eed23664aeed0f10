// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Classifies and caches every (step, max-term) of a problem; see detail/term_table.hpp.
#include "tron/solvers/detail/term_table.hpp"

#include <algorithm>

#include "tron/ocp/max_terms.hpp"

namespace tron::solvers::detail {
namespace {

int largest_piece_count(const ocp::Problem& problem) {
  return std::max({1, problem.stage_cost().max_pieces(), problem.terminal_cost().max_pieces()});
}

TermPieces::Matrix pieces_matrix(const double* data,
                                 Eigen::Index rows,
                                 Eigen::Index cols,
                                 Eigen::Index stride) {
  return {data, rows, cols, Eigen::OuterStride<>(stride)};
}

TermPieces values_only(const double* g, int k) {
  return {{g, k}, pieces_matrix(nullptr, 0, 0, 1), pieces_matrix(nullptr, 0, 0, 1)};
}

}  // namespace

TermScratch::TermScratch(const ocp::Problem& problem)
    : g(largest_piece_count(problem)),
      gx(problem.state_dim(), largest_piece_count(problem)),
      gu(problem.control_dim(), largest_piece_count(problem)) {}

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
      e.curved = !term.is_affine();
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
          // A hinge: the first piece is identically zero, the second is h.
          if (e.pieces == 2 && g[0] == 0.0 && gx.col(0).isZero(0.0) && gu.col(0).isZero(0.0)) {
            e.hinge = HingeKind::kAffine;
            e.hinge_data = static_cast<int>(hinge_nonzeros_.size());
            e.hinge_b = g[1];
            for (int r = 0; r < n_ + mt; ++r) {
              const double a = r < n_ ? gx(r, 1) : gu(r - n_, 1);
              if (a != 0.0) hinge_nonzeros_.push_back({r, a});
            }
            e.hinge_count = static_cast<int>(hinge_nonzeros_.size()) - e.hinge_data;
          }
        }
      } else if (const auto* disc = dynamic_cast<const ocp::DiscHinge*>(&term)) {
        e.hinge = HingeKind::kDisc;
        e.hinge_data = static_cast<int>(discs_.size());
        discs_.push_back({disc->ix(), disc->iy(), disc->centre()[0], disc->centre()[1],
                          disc->radius(), disc->weight()});
      }
      entries_.push_back(e);
    }
  }
  step_offset_.push_back(static_cast<int>(entries_.size()));
}

TermPieces TermTable::evaluate(const ocp::Cost& cost,
                               int t,
                               int i,
                               const TermEntry& e,
                               const Eigen::Ref<const Eigen::VectorXd>& x,
                               const Eigen::Ref<const Eigen::VectorXd>& u,
                               bool jacobians,
                               TermScratch& scratch) const {
  const int k = e.pieces;
  const int m = static_cast<int>(u.size());
  auto g = scratch.g.head(k);
  if (e.kind == TermKind::kAffine) {
    // g = b + gx' x + gu' u from the cache, column by column (K and the sizes are small).
    const auto gx = this->gx(e);
    const auto gu = this->gu(e, m);
    const auto b = this->b(e, m);
    for (int j = 0; j < k; ++j) {
      double v = b[j] + gx.col(j).dot(x);
      if (m > 0) v += gu.col(j).dot(u);
      g[j] = v;
    }
    if (!jacobians) return values_only(g.data(), k);
    return {{g.data(), k},
            pieces_matrix(gx.data(), n_, k, n_),
            pieces_matrix(gu.data(), m, k, std::max(m, 1))};
  }
  if (e.kind == TermKind::kControlAbs) {
    g[0] = e.a * u[e.index];
    g[1] = -g[0];
  } else if (!jacobians) {
    cost.max_term(i).values(t, x, u, g);
  }
  if (!jacobians) return values_only(g.data(), k);
  auto gx = scratch.gx.leftCols(k);
  auto gu = scratch.gu.topLeftCorner(m, k);
  if (e.kind == TermKind::kControlAbs) {
    gx.setZero();
    gu.setZero();
    gu(e.index, 0) = e.a;
    gu(e.index, 1) = -e.a;
  } else {
    cost.max_term(i).jacobians(t, x, u, g, gx, gu);
  }
  const Eigen::Index n = scratch.gx.rows(), mu = std::max<Eigen::Index>(scratch.gu.rows(), 1);
  return {{g.data(), k}, pieces_matrix(gx.data(), n, k, n), pieces_matrix(gu.data(), m, k, mu)};
}

}  // namespace tron::solvers::detail
