// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Constraints c(t, x, u) <= 0 or h(t, x, u) = 0 written once as templates on the scalar type,
// with exact Jacobians and weighted Hessians by automatic differentiation (ocp/autodiff.hpp).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>

#include "tron/core/assert.hpp"
#include "tron/ocp/autodiff.hpp"
#include "tron/ocp/constraints.hpp"

namespace tron::ocp {

/// A constraint from a functor writing all P rows, templated on the scalar type: Jacobians by
/// forward mode, weighted Hessians by forward over forward (as AutoDiffMaxTerm).
///
/// \tparam Functor copyable, with `template <class S> void operator()(int t,
///   const Eigen::Matrix<S, Nx, 1>& x, const Eigen::Matrix<S, Nu, 1>& u,
///   Eigen::Matrix<S, P, 1>& c) const` (`int t` may be omitted).
/// \tparam Nu control size, or 0 for rows of x alone (terminal constraints, state-only stage
///   constraints such as obstacles: then cu is set to zero).
/// \tparam P number of rows >= 1.
template <class Functor, int Nx, int Nu, int P>
class AutoDiffConstraint
    : public detail::AutoDiffRows<Constraint, detail::GradientLayout::kRows, Functor, Nx, Nu, P> {
  static_assert(Nx >= 1 && Nu >= 0 && P >= 1, "AutoDiffConstraint: Nx >= 1, Nu >= 0, P >= 1");
  using Rows = detail::AutoDiffRows<Constraint, detail::GradientLayout::kRows, Functor, Nx, Nu, P>;

 public:
  explicit AutoDiffConstraint(Functor functor, ConstraintKind kind)
      : Rows(std::move(functor)), kind_(kind) {}

  int dim() const override { return P; }
  ConstraintKind kind() const override { return kind_; }

  [[nodiscard]] std::string validate(int state_dim, int control_dim) const override {
    return detail::fixed_size_mismatch<Nx, Nu>("AutoDiffConstraint", state_dim, control_dim);
  }

  std::unique_ptr<Constraint> clone() const override {
    return std::make_unique<AutoDiffConstraint>(*this);
  }

 private:
  ConstraintKind kind_;
};

/// c(t, x, u) <= 0 from a functor or generic lambda (Nu = 0 for rows of x alone).
template <int Nx, int Nu, int P, class Functor>
std::unique_ptr<Constraint> make_autodiff_inequality(Functor functor) {
  return std::make_unique<AutoDiffConstraint<Functor, Nx, Nu, P>>(std::move(functor),
                                                                  ConstraintKind::kInequality);
}

/// h(t, x, u) = 0 from a functor or generic lambda (Nu = 0 for rows of x alone).
template <int Nx, int Nu, int P, class Functor>
std::unique_ptr<Constraint> make_autodiff_equality(Functor functor) {
  return std::make_unique<AutoDiffConstraint<Functor, Nx, Nu, P>>(std::move(functor),
                                                                  ConstraintKind::kEquality);
}

}  // namespace tron::ocp
