// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The subgradient method for problem (B), the paper's other lasso baseline (Sec. 6.1):
// y_{k+1} = y_k - s_k d_k with d_k = grad f(y_k) + sum_i grad g_{i,a_i}(y_k) (a_i an active
// piece) and the decaying step s_k = s_0 / sqrt(k + 1), k = 0, 1, ...
#pragma once

#include <Eigen/Core>
#include <iosfwd>
#include <limits>
#include <string>

#include "tron/core/iteration_record.hpp"
#include "tron/core/solve_result.hpp"
#include "tron/core/structured_objective.hpp"

namespace tron::solvers {

/// Options of the subgradient method; defaults are the paper's lasso settings.
struct SubgradientOptions {
  /// Iterations (subgradient steps). >= 1.
  int max_iterations = 100;
  /// s_0 of the step s_k = s_0 / sqrt(k + 1); finite, > 0.
  double step_initial = 5e-4;
  /// Return the best iterate seen instead of the last one (the method is not monotone).
  bool return_best = false;
  /// Wall-time budget in seconds (> 0).
  double time_limit_s = std::numeric_limits<double>::infinity();
  /// Iteration log (null = silent; not owned) and per-iteration callback.
  std::ostream* log = nullptr;
  core::IterationCallback callback;

  [[nodiscard]] std::string validate() const;
};

/// The subgradient method on a StructuredObjective (which must outlive it).
class Subgradient {
 public:
  using Options = SubgradientOptions;

  /// Throws std::invalid_argument on invalid options.
  explicit Subgradient(const core::StructuredObjective& objective, Options options = {});

  /// Runs from y0 (size n, finite; else std::invalid_argument). The result's solver is
  /// "subgradient"; each history record has step_norm = |y_k - y_{k-1}|_inf and
  /// stationarity = |d_{k-1}|_inf, the subgradient used. Allocates nothing in the loop.
  core::SolveResult solve(const Eigen::Ref<const Eigen::VectorXd>& y0);

  const Options& options() const { return options_; }

 private:
  const core::StructuredObjective* objective_;
  Options options_;
  double setup_time_s_ = 0.0;
  Eigen::VectorXd y_, best_, previous_, direction_, gradient_scratch_;
  Eigen::MatrixXd hessian_scratch_;
};

}  // namespace tron::solvers
