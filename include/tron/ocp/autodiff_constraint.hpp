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
class AutoDiffConstraint : public Constraint {
  static_assert(Nx >= 1 && Nu >= 0 && P >= 1, "AutoDiffConstraint: Nx >= 1, Nu >= 0, P >= 1");

 public:
  static constexpr int kNumVariables = Nx + Nu;
  using Dual = autodiff::Dual<kNumVariables>;
  using Dual2 = autodiff::Dual2<kNumVariables>;

  explicit AutoDiffConstraint(Functor functor, ConstraintKind kind)
      : functor_(std::move(functor)), kind_(kind) {}

  int dim() const override { return P; }
  ConstraintKind kind() const override { return kind_; }

  void values(int t,
              const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& u,
              Eigen::Ref<Eigen::VectorXd> c) const override {
    TRON_ASSERT(c.size() == P);
    const Eigen::Matrix<double, Nx, 1> xs = detail::to_fixed<Nx>(x);
    Eigen::Matrix<double, Nu, 1> us;
    if constexpr (Nu > 0) us = detail::to_fixed<Nu>(u);
    Eigen::Matrix<double, P, 1> out = Eigen::Matrix<double, P, 1>::Zero();
    detail::call_with_step(functor_, t, xs, us, out);
    c = out;
  }

  void jacobians(int t,
                 const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u,
                 Eigen::Ref<Eigen::VectorXd> c,
                 Eigen::Ref<Eigen::MatrixXd> cx,
                 Eigen::Ref<Eigen::MatrixXd> cu) const override {
    TRON_ASSERT(c.size() == P && cx.rows() == P && cx.cols() == Nx && cu.rows() == P);
    Eigen::Matrix<Dual, Nx, 1> xs;
    Eigen::Matrix<Dual, Nu, 1> us;
    detail::seed_first<Nx, Nu>(x, u, xs, us);
    Eigen::Matrix<Dual, P, 1> out;
    out.setConstant(Dual(0.0));
    detail::call_with_step(functor_, t, std::as_const(xs), std::as_const(us), out);
    for (int r = 0; r < P; ++r) {
      c[r] = out[r].value();
      for (int i = 0; i < Nx; ++i) cx(r, i) = out[r].derivatives()[i];
    }
    if constexpr (Nu > 0) {
      TRON_ASSERT(cu.cols() == Nu);
      for (int r = 0; r < P; ++r) {
        for (int i = 0; i < Nu; ++i) cu(r, i) = out[r].derivatives()[Nx + i];
      }
    } else {
      cu.setZero();
    }
  }

  void add_weighted_hessians(int t,
                             const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>& u,
                             const Eigen::Ref<const Eigen::VectorXd>& w,
                             Eigen::Ref<Eigen::MatrixXd> lxx,
                             Eigen::Ref<Eigen::MatrixXd> lux,
                             Eigen::Ref<Eigen::MatrixXd> luu) const override {
    TRON_ASSERT(w.size() == P);
    Eigen::Matrix<Dual2, Nx, 1> xs;
    Eigen::Matrix<Dual2, Nu, 1> us;
    detail::seed_second<Nx, Nu>(x, u, xs, us);
    Eigen::Matrix<Dual2, P, 1> out;
    out.setConstant(Dual2(0.0));
    detail::call_with_step(functor_, t, std::as_const(xs), std::as_const(us), out);
    Dual2 weighted = out[0] * Dual(w[0]);
    for (int r = 1; r < P; ++r) weighted += out[r] * Dual(w[r]);
    detail::add_hessian_blocks<Nx, Nu>(weighted, lxx, lux, luu);
  }

  [[nodiscard]] std::string validate(int state_dim, int control_dim) const override {
    return detail::fixed_size_mismatch<Nx, Nu>("AutoDiffConstraint", state_dim, control_dim);
  }

  std::unique_ptr<Constraint> clone() const override {
    return std::make_unique<AutoDiffConstraint>(*this);
  }

  const Functor& functor() const { return functor_; }

 private:
  Functor functor_;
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
