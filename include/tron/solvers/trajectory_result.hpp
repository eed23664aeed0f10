// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// What every trajectory solver (iLQR, TRON-iLQR, ADMM) returns: the best trajectory, its true
// non-smooth objective, status, counts, timings and the per-iteration history.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "tron/core/iteration_record.hpp"
#include "tron/core/status.hpp"
#include "tron/ocp/dual_weights.hpp"
#include "tron/ocp/problem.hpp"

namespace tron::solvers {

/// Where the solve time went (seconds).
struct TimeBreakdown {
  double derivatives_s = 0.0;    ///< dynamics and cost derivatives
  double backward_pass_s = 0.0;  ///< Riccati-like backward passes
  double line_search_s = 0.0;    ///< forward rollouts of the line search
  double dual_update_s = 0.0;    ///< TRON dual updates (and stationarity) / ADMM z and w steps
  double certificate_s = 0.0;    ///< TRON: lower bounds by the Riccati pass (convex linear)
};

/// Sizes of the problem a result belongs to (for reports).
struct ProblemSize {
  int horizon = 0;
  int state_dim = 0;
  int control_dim = 0;
  int stage_max_terms = 0;     ///< max-terms per stage
  int terminal_max_terms = 0;  ///< max-terms of the terminal cost
  int pieces = 0;              ///< pieces over every term and step
};

/// Sizes of `problem` for reports.
ProblemSize problem_size(const ocp::Problem& problem);

/// Result of a trajectory solve. Before solve(): status kNotRun, NaN numbers, empty arrays.
struct TrajectoryResult {
  core::Status status = core::Status::kNotRun;
  std::string message = "solve() has not been called";
  std::string solver;  ///< "ilqr", "tron", "admm"

  /// True non-smooth objective of (x, u), recomputed by rolling u out from x0.
  double objective = std::numeric_limits<double>::quiet_NaN();
  double initial_objective = std::numeric_limits<double>::quiet_NaN();
  int iterations = 0;        ///< outer iterations (TRON: dual updates)
  int inner_iterations = 0;  ///< iLQR iterations in total
  int line_search_steps = 0; ///< trial step sizes evaluated
  int rejected_steps = 0;    ///< iLQR iterations whose step was rejected
  /// TRON: lower bounds computed (one exact Riccati pass each; TronIlqrOptions::
  /// skip_certificates leaves out those that cannot reach the gap tolerance), else 0.
  int certificates = 0;
  double time_s = 0.0;       ///< wall time of solve() alone
  double setup_time_s = 0.0; ///< wall time of the solver's constructor
  TimeBreakdown times;

  std::vector<core::IterationRecord> history;  ///< one record per outer iteration, row 0 first
  ocp::StateTrajectory x;                      ///< n x (T+1)
  ocp::ControlTrajectory u;                    ///< m x T
  ocp::DualWeights duals;                      ///< TRON only (final log-weights)

  /// Certified lower bound on the optimum and relative gap (convex linear problems), else NaN.
  double lower_bound = std::numeric_limits<double>::quiet_NaN();
  double gap = std::numeric_limits<double>::quiet_NaN();
  /// Final stationarity measure, else NaN. iLQR: inf-norm of the gradient of the minimised
  /// objective in u. TRON: max(inf-norm of the gradient in u of f + sum lambda-weighted pieces
  /// (through the dynamics), complementarity), the paper's theorem made a number.
  double stationarity = std::numeric_limits<double>::quiet_NaN();
  /// TRON: sum over terms of sum_j lambda_j (max_k g_k - g_j) >= 0 at the final iterate
  /// (0 when the duals only weight active pieces), else NaN.
  double complementarity = std::numeric_limits<double>::quiet_NaN();
  /// Why no certificate was computed or why it is trivial (empty when certified or when not
  /// applicable).
  std::string certificate_note;
  ProblemSize problem_size;
  /// The eta of the last outer iteration (TRON), else NaN.
  double final_eta = std::numeric_limits<double>::quiet_NaN();
  /// TRON: the outer iteration whose iterate (x, u) is returned (0 = the initial guess): the
  /// lowest true objective met. Other solvers: -1.
  int best_iteration = -1;
  /// TRON: the cost scale sigma at the end (TronIlqrOptions::cost_scale), else NaN.
  double cost_scale = std::numeric_limits<double>::quiet_NaN();
  /// Maximum constraint violation (constrained solves), else NaN.
  double max_violation = std::numeric_limits<double>::quiet_NaN();

  /// True when (x, u) is a valid best iterate (every status but kNotRun).
  bool usable() const { return core::is_usable(status) && u.size() > 0; }
  /// One line: solver, status, iterations, initial and final objective, time.
  std::string brief_report() const;
  /// Several lines: sizes, objective change, counts, time breakdown, termination.
  std::string full_report() const;
};

}  // namespace tron::solvers
