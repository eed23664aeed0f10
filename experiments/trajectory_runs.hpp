// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// `tron run diffdrive|needle|satellite`: each runs TRON and its baselines on the task with
// EXPERIMENTS.md's settings, writes DIR/TASK/SOLVER.json (result format with history) and the
// figures, and returns one summary row per solver.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "experiments/registry.hpp"
#include "experiments/summary.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/solvers/trajectory_result.hpp"

namespace tron::experiments {

/// Diff drive: TRON, TRON with the paper's fixed eta ("tron_paper") and iLQR (quick: 20
/// iterations each).
std::vector<SummaryRow> run_diffdrive(const RunOptions& options);
/// Needle: TRON, tron_paper, iLQR and ADMM (quick: 10 iterations each).
std::vector<SummaryRow> run_needle(const RunOptions& options);
/// Satellite: TRON, tron_paper, iLQR and ADMM (quick: 30 iterations each).
std::vector<SummaryRow> run_satellite(const RunOptions& options);
/// Satellite with thrust limits |u_i| <= 5e-3 (satellite_limited.hpp): the same four solvers.
std::vector<SummaryRow> run_satellite_limited(const RunOptions& options);

/// What the summary and the result file report besides the solver's own fields.
struct TrajectoryMetrics {
  SparsityCounts sparsity;  ///< of the L1-penalised control components
  double goal_distance = 0.0;  ///< |x_T - goal| (Euclidean, all state components)
  /// Minimum clearance of the path (diff drive), else NaN.
  double min_clearance = std::numeric_limits<double>::quiet_NaN();
};

/// Sparsity counts of the controls penalised by the problem's stage L1 terms
/// (ocp::MaxTerm::is_control_l1), over every time step.
SparsityCounts control_sparsity(const ocp::Problem& problem, const ocp::ControlTrajectory& u);

}  // namespace tron::experiments
