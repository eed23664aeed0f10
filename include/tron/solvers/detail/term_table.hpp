// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Not API. Per step and max-term: how the solvers' objectives evaluate it. Affine terms have
// constant Jacobians per step, cached once here; an affine term equal to a |u_i| (pieces
// (a u_i, -a u_i)) gets a scalar fast path; other terms are called through MaxTerm.
#pragma once

#include <Eigen/Core>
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
};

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

 private:
  int n_;
  std::vector<TermEntry> entries_;
  std::vector<int> step_offset_;
  std::vector<double> data_;
};

}  // namespace tron::solvers::detail
