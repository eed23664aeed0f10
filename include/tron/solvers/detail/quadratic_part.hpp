// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Not API. The smooth part of a cost when it is an ocp::QuadraticCost, evaluated for the
// solvers' objectives without zeroing and re-adding its Hessian: that Hessian is constant
// (2 s Q, 2 s N, 2 s R at every step), so it is computed once here and copied into the
// derivative blocks, and the value and gradient are written into (not added to) lx, lu.
// The formulas and their order are QuadraticCost::value / add_derivatives' (the tests compare
// both on random instances with every feature).
#pragma once

#include <Eigen/Core>

#include "tron/ocp/quadratic_cost.hpp"

namespace tron::solvers::detail {

class QuadraticPart {
 public:
  /// Inactive (active() false) unless `smooth` is an ocp::QuadraticCost. Allocates here only.
  explicit QuadraticPart(const ocp::SmoothCost* smooth);

  bool active() const { return cost_ != nullptr; }

  /// f_t(x, u); lx, lu (m_t = u.size() entries) = its gradient (overwritten); with `hessians`
  /// also lxx, lux, luu = its Hessian (overwritten), else they are left as they are.
  double evaluate(int t,
                  const Eigen::Ref<const Eigen::VectorXd>& x,
                  const Eigen::Ref<const Eigen::VectorXd>& u,
                  Eigen::Ref<Eigen::VectorXd> lx,
                  Eigen::Ref<Eigen::VectorXd> lu,
                  Eigen::Ref<Eigen::MatrixXd> lxx,
                  Eigen::Ref<Eigen::MatrixXd> lux,
                  Eigen::Ref<Eigen::MatrixXd> luu,
                  bool hessians) const;

 private:
  using Structure = ocp::QuadraticCost::Structure;
  const ocp::QuadraticCost* cost_ = nullptr;
  Structure q_structure_ = Structure::kDense;
  Structure r_structure_ = Structure::kDense;
  bool has_cross_ = false;
  bool has_linear_ = false;
  Eigen::MatrixXd hxx_, hux_, huu_;  // 2 s Q, 2 s N, 2 s R
};

}  // namespace tron::solvers::detail
