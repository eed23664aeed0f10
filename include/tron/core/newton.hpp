// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Newton's method for a smooth function with Armijo backtracking and Hessian regularisation:
// d = -(H + mu I)^{-1} grad, mu = 0 when H is positive definite, otherwise increased until the
// Cholesky factorisation succeeds; accept the first t in {1, beta, beta^2, ...} with
// L(y + t d) <= L(y) + c t grad'd (Nocedal & Wright, Numerical Optimization, alg. 3.1 and 3.2).
// TRON's inner solver for problem (B); all storage is allocated in the constructor.
#pragma once

#include <Eigen/Core>
#include <Eigen/Cholesky>
#include <string>

#include "tron/core/smooth_function.hpp"
#include "tron/core/status.hpp"

namespace tron::core {

/// Options of Newton's method. The defaults suit well-scaled problems of any size.
struct NewtonOptions {
  /// Newton iterations per minimize() call. >= 1.
  int max_iterations = 50;
  /// Stop when |grad|_inf <= gradient_tolerance (used when minimize() is given no tolerance).
  /// >= 0.
  double gradient_tolerance = 1e-10;
  /// Rounding guard. When the Newton decrement grad'(H + mu I)^{-1} grad / 2 (the predicted
  /// decrease) is below roundoff_decrement * max(1, |L|), the Armijo test only sees rounding
  /// noise in L: the full step is taken without a line search, and the solve ends (kConverged)
  /// once such steps stop halving |grad|_inf. A line search that fails with a decrement below
  /// 1e3 * roundoff_decrement * max(1, |L|) also ends as kConverged. >= 0.
  double roundoff_decrement = 1e-12;
  /// Armijo sufficient-decrease constant c in (0, 1/2).
  double armijo = 1e-4;
  /// Backtracking factor beta in (0, 1).
  double backtrack = 0.5;
  /// Trial steps per line search before giving up. >= 1.
  int max_line_search_steps = 60;
  /// First diagonal shift tried when H is not positive definite, relative to
  /// max(1, max_i |H_ii|). > 0.
  double regularization_initial = 1e-10;
  /// Factor by which the shift grows after each failed factorisation. > 1.
  double regularization_increase = 10.0;

  /// Empty when valid, else one line per broken rule (field, value, rule).
  [[nodiscard]] std::string validate() const;
};

/// What one minimize() call did.
struct NewtonReport {
  /// kConverged (gradient or decrement test met), kMaxIterations, kLineSearchFailed (no step
  /// decreased L; y is the best point), kNumericalError (non-finite value or gradient at y).
  Status status = Status::kNotRun;
  int iterations = 0;          ///< Newton steps taken (accepted)
  int line_search_steps = 0;   ///< trial points evaluated
  int regularized_steps = 0;   ///< iterations whose Hessian needed a diagonal shift
  double value = 0.0;          ///< L at the returned y
  double gradient_norm = 0.0;  ///< |grad L|_inf at the returned y (as last evaluated)
};

/// Newton's method with preallocated workspace for functions of a fixed dimension.
///
/// Example:
/// \code
///   tron::core::QuadraticFunction q(H, g, 0.0);
///   tron::core::Newton newton(q.dimension());
///   Eigen::VectorXd y = Eigen::VectorXd::Zero(q.dimension());
///   tron::core::NewtonReport r = newton.minimize(q, y);  // one step: y = -H^{-1} g
/// \endcode
class Newton {
 public:
  using Options = NewtonOptions;

  /// Sizes the workspace for n variables. Throws std::invalid_argument for n < 1 or invalid
  /// options (the message lists every broken rule).
  explicit Newton(int dimension, Options options = {});

  /// Minimises `function` from y (updated in place; size dimension()). `tolerance` < 0 means
  /// options().gradient_tolerance. Allocates nothing. Never throws for numerical trouble:
  /// the status says what happened and y holds the best finite point.
  NewtonReport minimize(const SmoothFunction& function,
                        Eigen::Ref<Eigen::VectorXd> y,
                        double tolerance = -1.0);

  int dimension() const { return static_cast<int>(gradient_.size()); }
  const Options& options() const { return options_; }

 private:
  Options options_;
  Eigen::VectorXd gradient_;
  Eigen::MatrixXd hessian_;
  Eigen::MatrixXd shifted_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd direction_;
  Eigen::VectorXd trial_;
};

}  // namespace tron::core
