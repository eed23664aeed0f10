// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The summary report of `tron run`: one row per (task, solver) with the final true objective,
// time, iteration counts, sparsity of the penalised components and, for the trajectory tasks,
// minimum clearance and goal distance; written as a markdown table to DIR/summary.md.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace tron::experiments {

/// How many of `total` penalised components are below 1e-8, 1e-6 and 1e-4 in magnitude.
struct SparsityCounts {
  int below_1e8 = 0;
  int below_1e6 = 0;
  int below_1e4 = 0;
  int total = 0;
};

/// Counts |values_i| below 1e-8, 1e-6, 1e-4 (EXPERIMENTS.md, "Counting and reporting").
SparsityCounts count_sparsity(const Eigen::Ref<const Eigen::VectorXd>& values);

/// One (task, solver) line of the summary. NaN numbers and an empty sparsity print as "-".
struct SummaryRow {
  std::string task;    ///< experiment name, e.g. "lasso"
  std::string solver;  ///< e.g. "tron"
  std::string status;  ///< core::to_string of the solver's status
  double objective = std::numeric_limits<double>::quiet_NaN();  ///< true non-smooth objective
  double time_s = std::numeric_limits<double>::quiet_NaN();     ///< solve wall time
  int outer_iterations = 0;
  int inner_iterations = 0;
  std::optional<SparsityCounts> sparsity;  ///< of the L1-penalised components, if any
  double min_clearance = std::numeric_limits<double>::quiet_NaN();  ///< obstacle tasks
  double goal_distance = std::numeric_limits<double>::quiet_NaN();  ///< |x_T - goal|
};

/// The rows as a markdown table (columns min clearance / goal distance only when some row has
/// them), preceded by a "# tron run summary" heading.
std::string summary_markdown(const std::vector<SummaryRow>& rows);

/// Writes summary_markdown(rows) to `path` (directories created). Throws std::runtime_error
/// naming the path when it cannot be written.
void write_summary(const std::string& path, const std::vector<SummaryRow>& rows);

}  // namespace tron::experiments
