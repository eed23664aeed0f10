// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// How a solve ended: one enum shared by every solver, with a stable JSON word per value.
#pragma once

#include <string_view>

namespace tron::core {

/// Why a solver stopped. Every value except kNotRun leaves a usable best iterate in the result.
enum class Status {
  kNotRun,             ///< solve() has not been called; the result holds NaNs.
  kConverged,          ///< the stopping tolerance was met.
  kMaxIterations,      ///< the iteration budget ran out; the iterate is the last accepted one.
  kTimeLimit,          ///< the wall-time budget ran out; the iterate is the last accepted one.
  kLineSearchFailed,   ///< no step decreased the objective; the iterate is the best found.
  kNumericalError,     ///< a non-finite value appeared; the iterate is the best finite one.
  kUserStop,           ///< the iteration callback returned false.
  kInterrupted,        ///< an interrupt (SIGINT) was received; the iterate is the best so far.
  kInfeasible,         ///< the constraints cannot be met; the iterate is the least violating.
};

/// Stable lower-case word for JSON and logs, e.g. "converged".
constexpr std::string_view to_string(Status status) {
  switch (status) {
    case Status::kNotRun: return "not_run";
    case Status::kConverged: return "converged";
    case Status::kMaxIterations: return "max_iterations";
    case Status::kTimeLimit: return "time_limit";
    case Status::kLineSearchFailed: return "line_search_failed";
    case Status::kNumericalError: return "numerical_error";
    case Status::kUserStop: return "user_stop";
    case Status::kInterrupted: return "interrupted";
    case Status::kInfeasible: return "infeasible";
  }
  return "unknown";
}

/// True when the solver left a meaningful iterate (everything but kNotRun).
constexpr bool is_usable(Status status) { return status != Status::kNotRun; }

}  // namespace tron::core
