// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The result file of every trajectory solver (DESIGN.md section 5, docs/cli.md): status,
// true objective, counts, time, the trajectory x (T+1 rows) and u (T rows), the per-iteration
// history, TRON's certificate (lower_bound, gap) and duals. Written atomically; read back for
// tests and summaries.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "tron/solvers/trajectory_result.hpp"

namespace tron::io {

/// The format word written in a result file's `"format"`.
inline constexpr const char* kResultFormat = "tron.result.v1";

/// What write_result_json adds to (or leaves out of) the standard fields.
struct ResultJsonExtras {
  /// Extra top-level numbers, e.g. {"sparsity", 0.93}; NaN and inf are written as null.
  std::vector<std::pair<std::string, double>> numbers;
  /// Extra top-level strings, e.g. {"experiment", "lasso"}.
  std::vector<std::pair<std::string, std::string>> strings;
  /// Extra top-level members given as the text of a JSON object (anything structured, e.g.
  /// R"({"problem": {"T": 100}})"); empty = none. Must parse as an object.
  std::string json_object;
  /// Write the final duals theta (when the result has them, i.e. TRON) as
  /// `"duals": {"stage": [t][term][piece], "terminal": [term][piece]}`.
  bool duals = true;
  /// Write the per-iteration history.
  bool history = true;
};

/// The result as JSON text. Standard fields: format, status, message, solver, objective,
/// initial_objective, iterations, inner_iterations, line_search_steps, rejected_steps, time_s,
/// setup_time_s, time_breakdown_s, x, u, history; lower_bound and gap when certified (finite);
/// stationarity and max_violation when finite; duals (see extras). Numbers that are not finite
/// are written as null. Throws std::invalid_argument when an extra's name is a standard field or
/// repeats, or json_object is not a JSON object.
std::string result_to_json(const solvers::TrajectoryResult& result,
                           const ResultJsonExtras& extras = {});

/// Writes result_to_json(result, extras) to `path` atomically: a temporary file in the same
/// directory, then a rename, so a failed run never leaves a truncated or partial file (an
/// existing file at `path` is kept until the new one is complete). Throws std::invalid_argument
/// as result_to_json does, std::runtime_error naming the path when the file cannot be written.
void write_result_json(const std::string& path,
                       const solvers::TrajectoryResult& result,
                       const ResultJsonExtras& extras = {});

/// A result file read back.
struct ResultFile {
  /// status, message, solver, objective, initial_objective, iterations, inner_iterations,
  /// line_search_steps, rejected_steps, time_s, setup_time_s, lower_bound, gap, stationarity,
  /// max_violation, x (n x (T+1)), u (m x T) and history; null numbers read as NaN; duals are
  /// below (a DualWeights needs its problem).
  solvers::TrajectoryResult result;
  /// duals.stage[t][i] = theta of stage term i at step t; duals.terminal[i] likewise. Empty when
  /// the file has no duals.
  std::vector<std::vector<Eigen::VectorXd>> stage_duals;
  std::vector<Eigen::VectorXd> terminal_duals;
  /// Every other top-level number (extras), in file order; null as NaN.
  std::vector<std::pair<std::string, double>> numbers;
};

/// Parses a result file's text. Throws std::invalid_argument naming the field when it is not a
/// result (missing status/objective/x/u, wrong types, ragged trajectories).
ResultFile parse_result_json(const std::string& json_text);
/// Reads and parses a result file; messages are prefixed by the path.
ResultFile read_result_json(const std::string& path);

}  // namespace tron::io
