// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The subgradient method with steps s_0 / sqrt(k + 1): the paper's slow-but-steady baseline.
#include "tron/solvers/subgradient.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "baseline_run.hpp"

namespace tron::solvers {

std::string SubgradientOptions::validate() const {
  detail::OptionRules rules("SubgradientOptions::");
  detail::require_budget(rules, *this);
  rules.require(step_initial > 0.0 && std::isfinite(step_initial), "step_initial", step_initial,
                "must be finite and > 0");
  return rules.lines();
}

Subgradient::Subgradient(const core::StructuredObjective& objective, Options options)
    : objective_(&objective), options_(std::move(options)) {
  const auto start = detail::BaselineRun::Clock::now();
  detail::throw_if_invalid(options_);
  const int n = objective.dimension();
  y_.resize(n);
  best_.resize(n);
  previous_.resize(n);
  direction_.resize(n);
  gradient_scratch_.resize(n);
  hessian_scratch_.resize(n, n);
  setup_time_s_ = detail::seconds_since(start);
}

core::SolveResult Subgradient::solve(const Eigen::Ref<const Eigen::VectorXd>& y0) {
  const core::StructuredObjective& F = *objective_;
  F.check_point(y0, "Subgradient::solve: y0");
  const Options& o = options_;
  detail::BaselineRun run("subgradient", o, setup_time_s_);
  core::SolveResult& result = run.result;

  y_ = y0;
  best_ = y_;
  double value = F.evaluate_active(y_, &direction_, nullptr, gradient_scratch_, hessian_scratch_);
  double best_value = value;
  core::IterationRecord record;
  record.objective = value;
  run.initial_row(record);

  core::Status status = core::Status::kMaxIterations;
  if (!std::isfinite(value) || !direction_.allFinite()) {
    status = core::Status::kNumericalError;
  } else if (const auto first_stop = run.stop(record)) {
    status = *first_stop;
  } else {
    for (int k = 1; k <= o.max_iterations; ++k) {
      // Step k (1-based) uses s_0 / sqrt(k), i.e. s_0 / sqrt(k' + 1) for k' = k - 1 = 0, 1, ...
      const double step = o.step_initial / std::sqrt(static_cast<double>(k));
      previous_ = y_;
      record.stationarity = direction_.lpNorm<Eigen::Infinity>();
      y_.noalias() -= step * direction_;
      value = F.evaluate_active(y_, &direction_, nullptr, gradient_scratch_, hessian_scratch_);
      if (!std::isfinite(value) || !direction_.allFinite()) {
        y_ = previous_;
        status = core::Status::kNumericalError;
        break;
      }
      if (value < best_value) {
        best_value = value;
        best_ = y_;
      }
      record.objective = value;
      record.step_norm = (y_ - previous_).lpNorm<Eigen::Infinity>();
      run.iteration_row(k, record);
      if (const auto stop = run.stop(record)) {
        status = *stop;
        break;
      }
    }
  }

  run.finish(status);
  result.y = o.return_best ? best_ : y_;
  result.objective = F.value(result.y);
  char text[200];
  std::snprintf(text, sizeof(text), "%s after %d iterations; best objective seen %.10e",
                std::string(core::to_string(status)).c_str(), result.iterations, best_value);
  result.message = text;
  return std::move(result);
}

}  // namespace tron::solvers
