// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The subgradient method with steps s_0 / sqrt(k + 1): the paper's slow-but-steady baseline.
#include "tron/solvers/subgradient.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "tron/core/iteration_log.hpp"

namespace tron::solvers {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

std::string SubgradientOptions::validate() const {
  std::string out;
  char line[200];
  if (max_iterations < 1) {
    std::snprintf(line, sizeof(line), "SubgradientOptions::max_iterations = %d: must be >= 1\n",
                  max_iterations);
    out += line;
  }
  if (!(step_initial > 0.0) || !std::isfinite(step_initial)) {
    std::snprintf(line, sizeof(line),
                  "SubgradientOptions::step_initial = %g: must be finite and > 0\n", step_initial);
    out += line;
  }
  if (!(time_limit_s > 0.0)) {
    std::snprintf(line, sizeof(line), "SubgradientOptions::time_limit_s = %g: must be > 0\n",
                  time_limit_s);
    out += line;
  }
  if (!out.empty()) out.pop_back();
  return out;
}

Subgradient::Subgradient(const core::StructuredObjective& objective, Options options)
    : objective_(&objective), options_(std::move(options)) {
  const auto start = Clock::now();
  const std::string problems = options_.validate();
  if (!problems.empty()) throw std::invalid_argument(problems);
  const int n = objective.dimension();
  y_.resize(n);
  best_.resize(n);
  previous_.resize(n);
  direction_.resize(n);
  gradient_scratch_.resize(n);
  hessian_scratch_.resize(n, n);
  setup_time_s_ = seconds_since(start);
}

core::SolveResult Subgradient::solve(const Eigen::Ref<const Eigen::VectorXd>& y0) {
  const core::StructuredObjective& F = *objective_;
  F.check_point(y0, "Subgradient::solve: y0");
  const auto start = Clock::now();
  const Options& o = options_;
  core::IterationLog log(o.log);
  core::SolveResult result;
  result.solver = "subgradient";
  result.setup_time_s = setup_time_s_;
  result.history.reserve(static_cast<std::size_t>(o.max_iterations) + 1);

  y_ = y0;
  best_ = y_;
  double value = F.evaluate_active(y_, &direction_, nullptr, gradient_scratch_, hessian_scratch_);
  double best_value = value;
  result.initial_objective = value;
  core::IterationRecord record;
  record.objective = value;
  record.time_s = seconds_since(start);
  result.history.push_back(record);
  log.row(record);

  core::Status status = core::Status::kMaxIterations;
  if (!std::isfinite(value) || !direction_.allFinite()) {
    status = core::Status::kNumericalError;
  } else if (o.callback && !o.callback(record)) {
    status = core::Status::kUserStop;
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
      result.iterations = k;
      result.inner_iterations = k;
      record.iteration = k;
      record.objective = value;
      record.step_norm = (y_ - previous_).lpNorm<Eigen::Infinity>();
      record.inner_iterations = 1;
      record.time_s = seconds_since(start);
      result.history.push_back(record);
      log.row(record);
      if (o.callback && !o.callback(record)) {
        status = core::Status::kUserStop;
        break;
      }
      if (record.time_s >= o.time_limit_s) {
        status = core::Status::kTimeLimit;
        break;
      }
    }
  }

  result.status = status;
  result.y = o.return_best ? best_ : y_;
  result.objective = F.value(result.y);
  result.time_s = seconds_since(start);
  char text[200];
  std::snprintf(text, sizeof(text), "%s after %d iterations; best objective seen %.10e",
                std::string(core::to_string(status)).c_str(), result.iterations, best_value);
  result.message = text;
  return result;
}

}  // namespace tron::solvers
