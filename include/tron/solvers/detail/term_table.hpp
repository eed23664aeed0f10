// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Not API. Per step and max-term: how the solvers' objectives evaluate it. Affine terms have
// constant Jacobians per step, cached once here; an affine term equal to a |u_i| (pieces
// (a u_i, -a u_i)) gets a scalar fast path; other terms are called through MaxTerm.
// TermTable::evaluate() is the one place where a term's pieces are evaluated for the
// objectives (ActivePieceObjective, SmoothedObjective). Hinges max(0, h) (a zero piece first,
// then h: ocp::hinge, ocp::DiscHinge) are also marked with their h, which lets
// SmoothedObjective evaluate them without the MaxTerm calls and skip a piece whose weight
// underflows (HingeKind; the kind stays kAffine / kGeneral for every other user).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "tron/ocp/problem.hpp"

namespace tron::solvers::detail {

enum class TermKind { kControlAbs, kAffine, kGeneral };

/// How the h of a hinge max(0, h) (pieces (0, h)) is known, if the term is one.
enum class HingeKind {
  kNone,
  kAffine,  ///< h affine (a kAffine entry): hinge_nonzeros() lists its gradient's non-zeros
  kDisc,    ///< ocp::DiscHinge: h = weight (radius - |(x_ix, x_iy) - centre|)
};

/// A non-zero entry of an affine h's gradient over the stacked (x, u): position (< n: x_pos,
/// else u_{pos - n}) and value.
struct HingeNonzero {
  int pos;
  double value;
};

/// A disc hinge's data (ocp::DiscHinge).
struct DiscData {
  int ix, iy;
  double cx, cy, radius, weight;
};

struct TermEntry {
  TermKind kind = TermKind::kGeneral;
  int pieces = 0;
  int index = -1;          ///< kControlAbs: the control component
  double a = 0.0;          ///< kControlAbs: pieces (a u_i, -a u_i)
  Eigen::Index offset = 0; ///< kAffine: start of [gx (n x K) | gu (m_t x K) | b (K)] in data
  bool curved = false;     ///< kGeneral and not affine: has piece Hessians
  HingeKind hinge = HingeKind::kNone;
  int hinge_data = 0;      ///< kAffine hinge: first of hinge_count HingeNonzero; kDisc: DiscData
  int hinge_count = 0;
  double hinge_b = 0.0;    ///< kAffine hinge: h = b + sum of the non-zeros times (x, u)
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

  /// The non-zeros of an affine hinge's gradient (HingeKind::kAffine).
  const HingeNonzero* hinge_nonzeros(const TermEntry& e) const {
    return hinge_nonzeros_.data() + e.hinge_data;
  }
  /// A disc hinge's data (HingeKind::kDisc).
  const DiscData& disc(const TermEntry& e) const { return discs_[e.hinge_data]; }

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
  std::vector<HingeNonzero> hinge_nonzeros_;
  std::vector<DiscData> discs_;
};

}  // namespace tron::solvers::detail
