// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Not API. Everything a TRON-iLQR solve touches, sized once by the solver's constructor, and the
// best iterate of the current solve.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "dual_update.hpp"
#include "ilqr_workspace.hpp"
#include "tron/core/iteration_log.hpp"
#include "tron/core/schedule.hpp"
#include "tron/solvers/active_piece_objective.hpp"
#include "tron/solvers/lq_certificate.hpp"
#include "tron/solvers/smoothed_objective.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace tron::solvers {

class TronIlqrWorkspace {
 public:
  TronIlqrWorkspace(const ocp::Problem& problem, const TronIlqrOptions& options);

  /// True when J would be kept as the best iterate: finite and the lowest true objective so far
  /// (up to rounding ties, where the later iterate wins).
  bool improves(double J) const;
  /// Keeps (x, u), its objective J, the current duals and `check` (`checked`: computed at
  /// (x, u) with these duals, else stale) as the best iterate when improves(J).
  void offer(int iteration, double J, const ocp::StateTrajectory& x,
             const ocp::ControlTrajectory& u, const DualCheck& check, bool checked);
  /// Forgets the best iterate (start of a solve).
  void reset_best();

  ocp::DualWeights initial_duals;
  ocp::DualWeights duals;
  SmoothedObjective smoothed;
  Ilqr inner;
  ActivePieceObjective truth;
  LqCertificate certificate;
  detail::DualUpdate dual_update;
  core::Schedule schedule;
  ocp::ControlTrajectory u_previous;
  // The best iterate of the current solve (best_iteration -1: none yet).
  ocp::ControlTrajectory best_u;
  ocp::StateTrajectory best_x;
  ocp::DualWeights best_duals;
  DualCheck best_check;
  bool best_checked = false;
  double best_objective = std::numeric_limits<double>::infinity();
  double lowest = std::numeric_limits<double>::infinity();
  int best_iteration = -1;
  double setup_time_s = 0.0;
  // Verbosity 2: the solve's log while it runs, and the callback handed to the inner runs
  // (built once here, so that solve() allocates nothing).
  core::IterationLog* inner_log = nullptr;
  core::IterationCallback inner_row;

 private:
  void log_inner_row(const core::IterationRecord& r);
};

/// Runs TRON-iLQR (paper Algorithm 2) from u0 and ws.duals into `result` (which may alias
/// neither): the outer loop of TronIlqr::solve.
void run_tron_outer_loop(const ocp::Problem& problem, const TronIlqrOptions& options,
                         bool certify, TronIlqrWorkspace& ws, const ocp::ControlTrajectory& u0,
                         TrajectoryResult& result);

}  // namespace tron::solvers
