// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The bookkeeping that the StructuredObjective baselines (NonsmoothNewton, Subgradient) share
// (private helper): the clock, the iteration log, the history, the counts of one inner
// iteration per outer one, and the stops on the callback and the time limit.
#pragma once

#include <chrono>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>

#include "tron/core/iteration_log.hpp"
#include "tron/core/iteration_record.hpp"
#include "tron/core/solve_result.hpp"
#include "tron/core/status.hpp"
#include "option_rules.hpp"

namespace tron::solvers::detail {

/// Seconds since `start` on the steady clock.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The rules on the budget every baseline's options share: max_iterations >= 1 and
/// time_limit_s > 0.
template <typename Options>
void require_budget(OptionRules& rules, const Options& options) {
  rules.require(options.max_iterations >= 1, "max_iterations", options.max_iterations,
                "must be >= 1");
  rules.require(options.time_limit_s > 0.0, "time_limit_s", options.time_limit_s, "must be > 0");
}

/// Throws std::invalid_argument with the lines of options.validate(), if any.
template <typename Options>
void throw_if_invalid(const Options& options) {
  const std::string problems = options.validate();
  if (!problems.empty()) throw std::invalid_argument(problems);
}

class BaselineRun {
 public:
  using Clock = std::chrono::steady_clock;

  /// Starts the clock; `options` gives log, callback, time_limit_s and max_iterations (the
  /// history is reserved for all of them and row 0). `options` must outlive the run.
  template <typename Options>
  BaselineRun(const char* solver, const Options& options, double setup_time_s)
      : start_(Clock::now()),
        log_(options.log),
        callback_(&options.callback),
        time_limit_s_(options.time_limit_s) {
    result.solver = solver;
    result.setup_time_s = setup_time_s;
    result.history.reserve(static_cast<std::size_t>(options.max_iterations) + 1);
  }

  /// Seconds since construction.
  double elapsed_s() const { return seconds_since(start_); }

  /// Row 0 (the initial guess): sets its time, adds it to the history and the log.
  void initial_row(core::IterationRecord& record) {
    result.initial_objective = record.objective;
    add_row(record);
  }

  /// The row of iteration k (one inner iteration each): sets the counts and the time, adds it
  /// to the history and the log.
  void iteration_row(int k, core::IterationRecord& record) {
    result.iterations = k;
    result.inner_iterations = k;
    record.iteration = k;
    record.inner_iterations = 1;
    add_row(record);
  }

  /// After a row: kUserStop when the callback returns false, kTimeLimit once the time limit
  /// is reached (only past row 0), else nothing (go on).
  std::optional<core::Status> stop(const core::IterationRecord& record) const {
    if (*callback_ && !(*callback_)(record)) return core::Status::kUserStop;
    if (record.iteration > 0 && record.time_s >= time_limit_s_) return core::Status::kTimeLimit;
    return std::nullopt;
  }

  /// Sets the final status and the solve time.
  void finish(core::Status status) {
    result.status = status;
    result.time_s = elapsed_s();
  }

  core::SolveResult result;

 private:
  void add_row(core::IterationRecord& record) {
    record.time_s = elapsed_s();
    result.history.push_back(record);
    log_.row(record);
  }

  Clock::time_point start_;
  core::IterationLog log_;
  const core::IterationCallback* callback_;
  double time_limit_s_;
};

}  // namespace tron::solvers::detail
