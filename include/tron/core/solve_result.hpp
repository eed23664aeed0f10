// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// What a solver of the structured problem (B) returns (TRON and the lasso baselines): the point,
// its true non-smooth objective, status, counts, timings, per-iteration history and, for TRON,
// the final duals and their history.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "tron/core/iteration_record.hpp"
#include "tron/core/status.hpp"

namespace tron::core {

/// Result of a solve of min_y f(y) + sum_i max_j g_ij(y). Before solve(): kNotRun and NaNs.
struct SolveResult {
  Status status = Status::kNotRun;
  std::string message = "solve() has not been called";
  std::string solver;  ///< "tron", "newton", "subgradient"

  Eigen::VectorXd y;  ///< the returned point (the last accepted iterate, or best finite one)
  /// True non-smooth objective F(y) (never a smoothed value).
  double objective = std::numeric_limits<double>::quiet_NaN();
  double initial_objective = std::numeric_limits<double>::quiet_NaN();
  /// Non-smooth stationarity measure at y (TRON: see SmoothedObjective::stationarity), else NaN.
  double stationarity = std::numeric_limits<double>::quiet_NaN();

  int iterations = 0;          ///< outer iterations (TRON: dual updates)
  int inner_iterations = 0;    ///< inner Newton steps in total (TRON), else = iterations
  int line_search_steps = 0;   ///< trial points evaluated by line searches
  int regularized_steps = 0;   ///< Newton steps whose Hessian needed a diagonal shift
  int failed_inner_solves = 0; ///< TRON: inner solves that ended without meeting eps_k
  double time_s = 0.0;         ///< wall time of solve() alone
  double setup_time_s = 0.0;   ///< wall time of the solver's constructor

  /// One record per outer iteration; record 0 is the initial point.
  std::vector<IterationRecord> history;

  /// TRON: final duals theta_i per max-term (normalised, on the simplex).
  std::vector<Eigen::VectorXd> theta;
  /// TRON: final duals as flat log-weights (see StructuredObjective::piece_offset).
  Eigen::VectorXd log_theta;
  /// TRON (when recorded): total_pieces x history.size(); column k holds the flat duals theta
  /// (not logs) after outer iteration k, column 0 the initial duals.
  Eigen::MatrixXd theta_history;

  /// True when y is a valid best iterate (every status but kNotRun).
  bool usable() const { return is_usable(status) && y.size() > 0; }
  /// One line: solver, status, iterations, initial and final objective, time.
  std::string brief_report() const;
  /// Several lines: size, objective change, counts, timing, termination and message.
  std::string full_report() const;
};

}  // namespace tron::core
