// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Not API. Per step and max-term: how the solvers' objectives evaluate it. Affine terms have
// constant Jacobians per step, cached once here; an affine term equal to a |u_i| (pieces
// (a u_i, -a u_i)) gets a scalar fast path; other terms are called through MaxTerm.
// TermTable::evaluate() is the one place where a term's pieces are evaluated for the
// objectives (ActivePieceObjective, SmoothedObjective).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "tron/ocp/problem.hpp"

namespace tron::solvers::detail {

enum class TermKind { kControlAbs, kAffine, kGeneral };

struct TermEntry {
  TermKind kind = TermKind::kGeneral;
  int pieces = 0;
  int index = -1;          ///< kControlAbs: the control component
  double a = 0.0;          ///< kControlAbs: pieces (a u_i, -a u_i)
  Eigen::Index offset = 0; ///< kAffine: start of [gx (n x K) | gu (m_t x K) | b (K)] in data
  bool curved = false;     ///< kGeneral and not affine: has piece Hessians
};

/// Scratch of one objective for evaluate(): sized for the problem's largest term.
struct TermScratch {
  explicit TermScratch(const ocp::Problem& problem);
  Eigen::VectorXd g;   // K_max
  Eigen::MatrixXd gx;  // n x K_max
  Eigen::MatrixXd gu;  // m x K_max
};

/// Piece values and (when asked) Jacobians of one term, pointing into the table's cache
/// (affine terms) or into the scratch (valid until the scratch is used again).
struct TermPieces {
  using Matrix = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
  Eigen::Map<const Eigen::VectorXd> g;
  Matrix gx;  ///< n x K (empty when Jacobians were not asked for)
  Matrix gu;  ///< m_t x K
};

/// Fills `a` with zeros; one memset when it is contiguous (the usual case: a fixed-size
/// matrix behind the Ref), instead of a strided loop.
inline void set_zero(Eigen::Ref<Eigen::MatrixXd> a) {
  if (a.size() == 0) return;
  if (a.cols() == 1 || a.outerStride() == a.rows()) {
    std::fill_n(a.data(), a.size(), 0.0);
  } else {
    a.setZero();
  }
}
inline void set_zero(Eigen::Ref<Eigen::VectorXd> a) { std::fill_n(a.data(), a.size(), 0.0); }

class TermTable {
 public:
  explicit TermTable(const ocp::Problem& problem);

  const TermEntry& entry(int t, int i) const { return entries_[step_offset_[t] + i]; }

  /// Cached affine data of a kAffine entry (m_t = 0 at the terminal step).
  Eigen::Map<const Eigen::MatrixXd> gx(const TermEntry& e) const {
    return {data_.data() + e.offset, n_, e.pieces};
  }
  Eigen::Map<const Eigen::MatrixXd> gu(const TermEntry& e, int m_t) const {
    return {data_.data() + e.offset + n_ * e.pieces, m_t, e.pieces};
  }
  Eigen::Map<const Eigen::VectorXd> b(const TermEntry& e, int m_t) const {
    return {data_.data() + e.offset + (n_ + m_t) * e.pieces, e.pieces};
  }

  /// Piece values of term i of `cost` at step t (entry `e`), with their Jacobians when
  /// `jacobians` is true; u has m_t entries (0 at the terminal step).
  TermPieces evaluate(const ocp::Cost& cost,
                      int t,
                      int i,
                      const TermEntry& e,
                      const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      bool jacobians,
                      TermScratch& scratch) const;

 private:
  int n_;
  std::vector<TermEntry> entries_;
  std::vector<int> step_offset_;
  std::vector<double> data_;
};

}  // namespace tron::solvers::detail
