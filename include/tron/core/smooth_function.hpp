// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// A twice-differentiable function R^n -> R (value, gradient, Hessian): the building block of
// the structured objective f(y) + sum_i max_j g_ij(y) of the paper's problem (B), and what
// core::Newton minimises. Ready-made: affine a'y + b, quadratic 1/2 y'Hy + q'y + c, and a
// function assembled from callables.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>

namespace tron::core {

/// A twice continuously differentiable function of y in R^n.
///
/// Implement evaluate(); the solvers call it with preallocated outputs, so an implementation
/// must not resize them (and should not allocate: it runs inside solver loops). Evaluation is
/// logically const; an implementation with mutable scratch is not thread-safe.
class SmoothFunction {
 public:
  virtual ~SmoothFunction() = default;

  /// Number of variables n (>= 1).
  virtual int dimension() const = 0;

  /// Value at y (size n). When `gradient` is non-null, overwrites it (size n) with the gradient;
  /// when `hessian` is non-null, overwrites it (n x n) with the Hessian. Non-finite results are
  /// allowed (the solvers detect them) but must not throw.
  virtual double evaluate(const Eigen::Ref<const Eigen::VectorXd>& y,
                          Eigen::VectorXd* gradient,
                          Eigen::MatrixXd* hessian) const = 0;

  /// True when the Hessian is identically zero (affine functions): solvers then skip it.
  virtual bool is_affine() const { return false; }

  /// Convenience: evaluate(y, nullptr, nullptr).
  double value(const Eigen::Ref<const Eigen::VectorXd>& y) const {
    return evaluate(y, nullptr, nullptr);
  }
};

/// a'y + b. Throws std::invalid_argument for an empty or non-finite a or a non-finite b.
class AffineFunction final : public SmoothFunction {
 public:
  AffineFunction(Eigen::VectorXd a, double b);
  int dimension() const override { return static_cast<int>(a_.size()); }
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& y,
                  Eigen::VectorXd* gradient,
                  Eigen::MatrixXd* hessian) const override;
  bool is_affine() const override { return true; }
  const Eigen::VectorXd& a() const { return a_; }
  double b() const { return b_; }

 private:
  Eigen::VectorXd a_;
  double b_;
};

/// 1/2 y'Hy + q'y + c with H symmetric (n x n). Throws std::invalid_argument for mismatched
/// sizes, an asymmetric H (beyond 1e-12 relative) or non-finite entries. Evaluation is O(n^2).
class QuadraticFunction final : public SmoothFunction {
 public:
  QuadraticFunction(Eigen::MatrixXd H, Eigen::VectorXd q, double c);
  int dimension() const override { return static_cast<int>(q_.size()); }
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& y,
                  Eigen::VectorXd* gradient,
                  Eigen::MatrixXd* hessian) const override;
  const Eigen::MatrixXd& H() const { return H_; }
  const Eigen::VectorXd& q() const { return q_; }
  double c() const { return c_; }

 private:
  Eigen::MatrixXd H_;
  Eigen::VectorXd q_;
  double c_;
  mutable Eigen::VectorXd Hy_;  // scratch, n
};

/// Callables for make_function: the gradient and Hessian callbacks overwrite their output.
using ValueCallback = std::function<double(const Eigen::Ref<const Eigen::VectorXd>&)>;
using GradientCallback =
    std::function<void(const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd>)>;
using HessianCallback =
    std::function<void(const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::MatrixXd>)>;

/// A function of n variables from callables. An empty `hessian` means the Hessian is zero
/// (the function is affine). Throws std::invalid_argument when n < 1 or value/gradient is empty.
///
/// Example (g(y) = y0^2 y1):
/// \code
///   auto g = tron::core::make_function(
///       2, [](const auto& y) { return y[0] * y[0] * y[1]; },
///       [](const auto& y, auto grad) { grad << 2 * y[0] * y[1], y[0] * y[0]; },
///       [](const auto& y, auto hess) { hess << 2 * y[1], 2 * y[0], 2 * y[0], 0; });
/// \endcode
std::unique_ptr<SmoothFunction> make_function(int dimension,
                                              ValueCallback value,
                                              GradientCallback gradient,
                                              HessianCallback hessian = {});

}  // namespace tron::core
