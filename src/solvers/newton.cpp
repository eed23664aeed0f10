// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Newton with Armijo backtracking on the non-smooth objective: the paper's stalling baseline.
#include "tron/solvers/newton.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "baseline_run.hpp"

namespace tron::solvers {

std::string NonsmoothNewtonOptions::validate() const {
  detail::OptionRules rules("NonsmoothNewtonOptions::");
  detail::require_budget(rules, *this);
  rules.require(detail::in_open_unit(armijo), "armijo", armijo, "must lie in (0, 1)");
  rules.require(detail::in_open_unit(backtrack), "backtrack", backtrack, "must lie in (0, 1)");
  rules.require(max_line_search_steps >= 1, "max_line_search_steps", max_line_search_steps,
                "must be >= 1");
  rules.require(gradient_tolerance >= 0.0, "gradient_tolerance", gradient_tolerance,
                "must be >= 0");
  rules.require(regularization_initial > 0.0 && std::isfinite(regularization_initial),
                "regularization_initial", regularization_initial, "must be finite and > 0");
  rules.require(regularization_increase > 1.0 && std::isfinite(regularization_increase),
                "regularization_increase", regularization_increase, "must be finite and > 1");
  return rules.lines();
}

NonsmoothNewton::NonsmoothNewton(const core::StructuredObjective& objective, Options options)
    : objective_(&objective), options_(std::move(options)) {
  const auto start = detail::BaselineRun::Clock::now();
  detail::throw_if_invalid(options_);
  const int n = objective.dimension();
  y_.resize(n);
  gradient_.resize(n);
  direction_.resize(n);
  trial_.resize(n);
  gradient_scratch_.resize(n);
  hessian_.resize(n, n);
  shifted_.resize(n, n);
  hessian_scratch_.resize(n, n);
  // Factorise once here: sizes the storage and sets its status (see core/newton.cpp).
  llt_.compute(Eigen::MatrixXd::Identity(n, n));
  setup_time_s_ = detail::seconds_since(start);
}

core::SolveResult NonsmoothNewton::solve(const Eigen::Ref<const Eigen::VectorXd>& y0) {
  const core::StructuredObjective& F = *objective_;
  F.check_point(y0, "NonsmoothNewton::solve: y0");
  const Options& o = options_;
  detail::BaselineRun run("newton", o, setup_time_s_);
  core::SolveResult& result = run.result;

  y_ = y0;
  double value =
      F.evaluate_active(y_, &gradient_, &hessian_, gradient_scratch_, hessian_scratch_);
  core::IterationRecord record;
  record.objective = value;
  record.stationarity = gradient_.lpNorm<Eigen::Infinity>();
  run.initial_row(record);

  core::Status status = core::Status::kMaxIterations;
  if (!std::isfinite(value) || !std::isfinite(record.stationarity)) {
    status = core::Status::kNumericalError;
  } else if (const auto first_stop = run.stop(record)) {
    status = *first_stop;
  } else {
    for (int k = 1; k <= o.max_iterations; ++k) {
      if (record.stationarity <= o.gradient_tolerance) {
        status = core::Status::kConverged;
        break;
      }
      // Newton direction of the active pieces, with a diagonal shift if needed.
      shifted_ = hessian_;
      llt_.compute(shifted_);
      if (llt_.info() != Eigen::Success) {
        ++result.regularized_steps;
        double shift =
            o.regularization_initial * std::max(1.0, hessian_.diagonal().cwiseAbs().maxCoeff());
        do {
          shifted_ = hessian_;
          shifted_.diagonal().array() += shift;
          llt_.compute(shifted_);
          shift *= o.regularization_increase;
        } while (llt_.info() != Eigen::Success && shift < 1e300);
      }
      direction_ = -gradient_;
      if (llt_.info() == Eigen::Success) llt_.solveInPlace(direction_);
      double slope = gradient_.dot(direction_);
      if (!(slope < 0.0) || !direction_.allFinite()) {
        direction_ = -gradient_;
        slope = -gradient_.squaredNorm();
      }
      // Backtracking: t = 1, 1/2, 1/4, ... until the Armijo condition holds.
      double t = 1.0, trial_value = 0.0;
      bool accepted = false;
      for (int s = 0; s < o.max_line_search_steps; ++s) {
        trial_.noalias() = y_ + t * direction_;
        trial_value = F.value(trial_);
        ++result.line_search_steps;
        if (std::isfinite(trial_value) && trial_value <= value + o.armijo * t * slope) {
          accepted = true;
          break;
        }
        t *= o.backtrack;
      }
      if (!accepted) {
        status = core::Status::kLineSearchFailed;
        break;
      }
      record.step_norm = t * direction_.lpNorm<Eigen::Infinity>();
      y_ = trial_;
      value = F.evaluate_active(y_, &gradient_, &hessian_, gradient_scratch_, hessian_scratch_);
      record.objective = value;
      record.stationarity = gradient_.lpNorm<Eigen::Infinity>();
      run.iteration_row(k, record);
      if (!std::isfinite(record.stationarity) || !hessian_.allFinite()) {
        status = core::Status::kNumericalError;
        break;
      }
      if (const auto stop = run.stop(record)) {
        status = *stop;
        break;
      }
    }
    if (status == core::Status::kMaxIterations && record.stationarity <= o.gradient_tolerance) {
      status = core::Status::kConverged;
    }
  }

  run.finish(status);
  result.y = y_;
  result.objective = value;
  result.stationarity = record.stationarity;
  char text[200];
  switch (status) {
    case core::Status::kLineSearchFailed:
      std::snprintf(text, sizeof(text),
                    "no step of %d halvings satisfied the Armijo condition at iteration %d",
                    o.max_line_search_steps, result.iterations + 1);
      break;
    case core::Status::kConverged:
      std::snprintf(text, sizeof(text), "|gradient| %.3e <= %.3e after %d iterations",
                    result.stationarity, o.gradient_tolerance, result.iterations);
      break;
    default:
      std::snprintf(text, sizeof(text), "%s after %d iterations (%d line-search trials)",
                    std::string(core::to_string(status)).c_str(), result.iterations,
                    result.line_search_steps);
      break;
  }
  result.message = text;
  return std::move(result);
}

}  // namespace tron::solvers
