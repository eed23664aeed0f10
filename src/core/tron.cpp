// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Algorithm 1 of the paper: warm-started Newton on the smoothed objective, then the dual update.
#include "tron/core/tron.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "tron/core/detail/option_rules.hpp"
#include "tron/core/iteration_log.hpp"
#include "tron/core/smoothing.hpp"

namespace tron::core {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

std::string TronOptions::validate() const {
  detail::OptionRules rules("TronOptions::");
  rules.require(max_iterations >= 1, "max_iterations", max_iterations, "must be >= 1");
  rules.append(schedule.validate("TronOptions::schedule."));
  detail::require_initial_theta(rules, initial_theta);
  rules.require(detail::finite_nonnegative(stationarity_tolerance), "stationarity_tolerance",
                stationarity_tolerance, "must be finite and >= 0");
  rules.require(time_limit_s > 0.0, "time_limit_s", time_limit_s, "must be > 0");
  const std::string inner_problems = inner.validate();
  if (!inner_problems.empty()) rules.append("TronOptions::inner: " + inner_problems);
  return rules.lines();
}

/// Everything solve() touches, sized once.
class TronWorkspace {
 public:
  TronWorkspace(const StructuredObjective& objective, const NewtonOptions& inner)
      : smoothed(objective),
        newton(objective.dimension(), inner),
        y(objective.dimension()),
        y_previous(objective.dimension()),
        log_theta(objective.total_pieces()),
        initial_log_theta(objective.total_pieces()) {}

  SmoothedObjective smoothed;
  Newton newton;
  Eigen::VectorXd y;
  Eigen::VectorXd y_previous;
  Eigen::VectorXd log_theta;
  Eigen::VectorXd initial_log_theta;
};

Tron::Tron(const StructuredObjective& objective, Options options)
    : objective_(&objective), options_(std::move(options)) {
  const auto start = Clock::now();
  const std::string problems = options_.validate();
  if (!problems.empty()) throw std::invalid_argument(problems);
  workspace_ = std::make_unique<TronWorkspace>(objective, options_.inner);
  // Initial duals: uniform, or options.initial_theta for every term.
  for (int i = 0; i < objective.num_terms(); ++i) {
    const int k = objective.num_pieces(i);
    auto segment = workspace_->initial_log_theta.segment(objective.piece_offset(i), k);
    if (options_.initial_theta.size() == 0) {
      segment.setConstant(-std::log(static_cast<double>(k)));
    } else if (options_.initial_theta.size() != k) {
      throw std::invalid_argument("TronOptions::initial_theta has " +
                                  std::to_string(options_.initial_theta.size()) +
                                  " entries but max-term " + std::to_string(i) + " has " +
                                  std::to_string(k) + " pieces");
    } else {
      segment = log_weights(options_.initial_theta);
    }
  }
  setup_time_s_ = seconds_since(start);
}

Tron::~Tron() = default;
Tron::Tron(Tron&&) noexcept = default;
Tron& Tron::operator=(Tron&&) noexcept = default;

SolveResult Tron::solve(const Eigen::Ref<const Eigen::VectorXd>& y0) {
  objective_->check_point(y0, "Tron::solve: y0");
  workspace_->log_theta = workspace_->initial_log_theta;
  return run(y0);
}

SolveResult Tron::solve(const Eigen::Ref<const Eigen::VectorXd>& y0,
                        const std::vector<Eigen::VectorXd>& theta0) {
  objective_->check_point(y0, "Tron::solve: y0");
  const StructuredObjective& F = *objective_;
  if (static_cast<int>(theta0.size()) != F.num_terms()) {
    throw std::invalid_argument("Tron::solve: theta0 has " + std::to_string(theta0.size()) +
                                " vectors but the objective has " +
                                std::to_string(F.num_terms()) + " max-terms");
  }
  for (int i = 0; i < F.num_terms(); ++i) {
    if (theta0[i].size() != F.num_pieces(i)) {
      throw std::invalid_argument("Tron::solve: theta0[" + std::to_string(i) + "] has " +
                                  std::to_string(theta0[i].size()) + " entries, the term " +
                                  std::to_string(F.num_pieces(i)) + " pieces");
    }
    workspace_->log_theta.segment(F.piece_offset(i), F.num_pieces(i)) = log_weights(theta0[i]);
  }
  return run(y0);
}

SolveResult Tron::run(const Eigen::Ref<const Eigen::VectorXd>& y0) {
  const auto start = Clock::now();
  const StructuredObjective& F = *objective_;
  TronWorkspace& ws = *workspace_;
  const Options& o = options_;
  IterationLog log(o.log);

  SolveResult result;
  result.solver = "tron";
  result.setup_time_s = setup_time_s_;
  result.history.reserve(static_cast<std::size_t>(o.max_iterations) + 1);
  if (o.record_duals) result.theta_history.resize(F.total_pieces(), o.max_iterations + 1);

  // Writes theta = exp(log_theta), normalised per term, into column `col` of theta_history.
  auto record_duals = [&](int col) {
    if (!o.record_duals) return;
    for (int i = 0; i < F.num_terms(); ++i) {
      const int k = F.num_pieces(i);
      const auto lt = ws.log_theta.segment(F.piece_offset(i), k);
      auto theta = result.theta_history.col(col).segment(F.piece_offset(i), k);
      const double shift = lt.maxCoeff();
      for (int j = 0; j < k; ++j) theta[j] = std::exp(lt[j] - shift);
      theta /= theta.sum();
    }
  };

  ws.y = y0;
  result.initial_objective = F.value(ws.y);
  IterationRecord record;
  record.iteration = 0;
  record.objective = result.initial_objective;
  record.stationarity = ws.smoothed.stationarity(ws.y, ws.log_theta);
  record.time_s = seconds_since(start);
  result.history.push_back(record);
  record_duals(0);
  log.row(record);
  result.stationarity = record.stationarity;
  result.objective = result.initial_objective;

  Status status = Status::kMaxIterations;
  Status inner_trouble = Status::kNotRun;
  if (!std::isfinite(result.initial_objective)) {
    status = Status::kNumericalError;
  } else if (o.callback && !o.callback(record)) {
    status = Status::kUserStop;
  } else if (o.stationarity_tolerance > 0.0 &&
             record.stationarity <=
                 o.stationarity_tolerance * std::max(1.0, std::abs(record.objective))) {
    status = Status::kConverged;
  } else {
    Schedule schedule(o.schedule);
    for (int k = 1; k <= o.max_iterations; ++k) {
      // 1. y^k: Newton on L_eta(., theta^{k-1}), warm-started at y^{k-1}.
      ws.y_previous = ws.y;
      const double eta = schedule.eta();
      ws.smoothed.set_duals(eta, ws.log_theta);
      const NewtonReport inner = ws.newton.minimize(ws.smoothed, ws.y, schedule.inner_tolerance());
      result.inner_iterations += inner.iterations;
      result.line_search_steps += inner.line_search_steps;
      result.regularized_steps += inner.regularized_steps;
      if (inner.status != Status::kConverged) {
        ++result.failed_inner_solves;
        inner_trouble = inner.status;
      }
      if (o.log != nullptr && o.verbosity >= 2) {
        char text[160];
        std::snprintf(text, sizeof(text), "inner: %s after %d Newton steps, |grad L| = %.3e",
                      std::string(to_string(inner.status)).c_str(), inner.iterations,
                      inner.gradient_norm);
        log.line(text);
      }
      const double objective = F.value(ws.y);
      if (inner.status == Status::kNumericalError || !std::isfinite(objective)) {
        ws.y = ws.y_previous;
        status = Status::kNumericalError;
        break;
      }
      // 2. theta^k = softmax(log theta^{k-1} + g(y^k) / eta^k).
      ws.smoothed.dual_update(ws.y, eta, ws.log_theta);

      record.iteration = k;
      record.objective = objective;
      record.eta = eta;
      record.stationarity = ws.smoothed.stationarity(ws.y, ws.log_theta);
      record.inner_iterations = inner.iterations;
      record.step_norm = (ws.y - ws.y_previous).lpNorm<Eigen::Infinity>();
      record.time_s = seconds_since(start);
      result.history.push_back(record);
      record_duals(k);
      log.row(record);
      result.iterations = k;
      result.objective = objective;
      result.stationarity = record.stationarity;

      if (o.callback && !o.callback(record)) {
        status = Status::kUserStop;
        break;
      }
      if (o.stationarity_tolerance > 0.0 &&
          record.stationarity <= o.stationarity_tolerance * std::max(1.0, std::abs(objective))) {
        status = Status::kConverged;
        break;
      }
      if (record.time_s >= o.time_limit_s) {
        status = Status::kTimeLimit;
        break;
      }
      schedule.advance();
    }
  }

  // After the loop: the returned point, duals and message (allocation is fine here).
  result.status = status;
  result.y = ws.y;
  result.objective = F.value(ws.y);
  result.log_theta = ws.log_theta;
  result.theta.resize(F.num_terms());
  for (int i = 0; i < F.num_terms(); ++i) {
    result.theta[i] = weights(ws.log_theta.segment(F.piece_offset(i), F.num_pieces(i)));
  }
  if (o.record_duals) {
    result.theta_history.conservativeResize(Eigen::NoChange,
                                            static_cast<Eigen::Index>(result.history.size()));
  }
  result.time_s = seconds_since(start);

  char text[256];
  switch (status) {
    case Status::kConverged:
      std::snprintf(text, sizeof(text), "stationarity %.3e <= %.3e * max(1, |F|) after %d iterations",
                    result.stationarity, o.stationarity_tolerance, result.iterations);
      break;
    case Status::kMaxIterations:
      std::snprintf(text, sizeof(text), "%d iterations done; stationarity %.3e",
                    result.iterations, result.stationarity);
      break;
    case Status::kTimeLimit:
      std::snprintf(text, sizeof(text), "time limit %.3g s reached after %d iterations",
                    o.time_limit_s, result.iterations);
      break;
    case Status::kUserStop:
      std::snprintf(text, sizeof(text), "callback stopped the solve after %d iterations",
                    result.iterations);
      break;
    case Status::kNumericalError:
      std::snprintf(text, sizeof(text),
                    "non-finite value at iteration %d; returning the last finite iterate",
                    result.iterations + 1);
      break;
    default:
      std::snprintf(text, sizeof(text), "%s", std::string(to_string(status)).c_str());
      break;
  }
  result.message = text;
  if (result.failed_inner_solves > 0) {
    result.message += "; " + std::to_string(result.failed_inner_solves) +
                      " inner solves ended short of eps_k (last: " +
                      std::string(to_string(inner_trouble)) + ")";
  }
  return result;
}

}  // namespace tron::core
