// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The paper's Newton baseline for problem (B) (Sec. 6.1): Newton's method applied directly to
// the non-smooth F = f + sum_i max_j g_ij, using the derivatives of the active pieces, with a
// backtracking line search (Armijo constant 0.2, halving). Near a kink the line search returns
// ever smaller steps and the method stalls, which is what the paper shows.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <iosfwd>
#include <limits>
#include <string>

#include "tron/core/iteration_record.hpp"
#include "tron/core/solve_result.hpp"
#include "tron/core/structured_objective.hpp"

namespace tron::solvers {

/// Options of the non-smooth Newton baseline; defaults are the paper's lasso settings.
struct NonsmoothNewtonOptions {
  /// Newton steps. >= 1.
  int max_iterations = 100;
  /// Armijo constant c of F(y + t d) <= F(y) + c t g'd, in (0, 1).
  double armijo = 0.2;
  /// Step reduction factor of the backtracking, in (0, 1).
  double backtrack = 0.5;
  /// Trial steps per line search before giving up (kLineSearchFailed). >= 1. The default lets
  /// t fall to 2^-100, as the authors' unbounded loop effectively did.
  int max_line_search_steps = 100;
  /// Stop (kConverged) when the active-piece gradient's inf-norm is <= this. At a kink it need
  /// not vanish, so 0 (the default) disables the test. >= 0.
  double gradient_tolerance = 0.0;
  /// Diagonal shift for Hessians that are not positive definite: first value relative to
  /// max(1, max |H_ii|) (> 0), growth factor (> 1).
  double regularization_initial = 1e-10;
  double regularization_increase = 10.0;
  /// Wall-time budget in seconds (> 0).
  double time_limit_s = std::numeric_limits<double>::infinity();
  /// Iteration log (null = silent; not owned) and per-iteration callback.
  std::ostream* log = nullptr;
  core::IterationCallback callback;

  [[nodiscard]] std::string validate() const;
};

/// Newton with backtracking on a non-smooth StructuredObjective (which must outlive it).
class NonsmoothNewton {
 public:
  using Options = NonsmoothNewtonOptions;

  /// Throws std::invalid_argument on invalid options.
  explicit NonsmoothNewton(const core::StructuredObjective& objective, Options options = {});

  /// Runs from y0 (size n, finite; else std::invalid_argument). The result's solver is
  /// "newton"; y is the last accepted iterate (F never increases); history has one record per
  /// iteration with `stationarity` = |active gradient|_inf. Allocates nothing in the loop.
  core::SolveResult solve(const Eigen::Ref<const Eigen::VectorXd>& y0);

  const Options& options() const { return options_; }

 private:
  const core::StructuredObjective* objective_;
  Options options_;
  double setup_time_s_ = 0.0;
  Eigen::VectorXd y_, gradient_, direction_, trial_, gradient_scratch_;
  Eigen::MatrixXd hessian_, shifted_, hessian_scratch_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace tron::solvers
