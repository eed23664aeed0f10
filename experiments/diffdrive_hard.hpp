// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The diff-drive task with hard obstacles (issue "constraints", item 4): EXPERIMENTS.md
// section 2's robot, dynamics, control and goal costs, but each obstacle and wall a constraint
// d_i(x_t) >= 0 on the signed clearance (t = 1..T) instead of the hinge rho max(0, -nu d_i),
// solved by the augmented Lagrangian (solvers/augmented_lagrangian.hpp).
#pragma once

#include <vector>

#include "experiments/diffdrive.hpp"
#include "experiments/registry.hpp"
#include "experiments/summary.hpp"
#include "tron/ocp/constraints.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/solvers/augmented_lagrangian.hpp"

namespace tron::experiments {

/// The hard-obstacle diff drive. The geometry, dynamics and costs are DiffDriveTask's.
struct DiffDriveHardTask {
  DiffDriveTask scene;
  /// Outer iterations of the augmented Lagrangian (each: one warm-started inner solve).
  int iterations = 200;
  /// Inner iLQR iterations per outer iteration.
  int inner_iterations = 50;
  /// Largest allowed penetration: the solve converges only when every clearance is >= -this.
  double tolerance = 1e-8;
  /// Penalty schedule of the augmented Lagrangian. A small first penalty lets the early inner
  /// solves cross the obstacles (zero controls start at rest, far from every route) and the
  /// multipliers then push the path out: from penalty 1 the path gets caught on the first
  /// obstacle (objective 287), from 0.01 it reaches 13.714 (docs/constraints.md).
  double penalty_initial = 0.01;
  double penalty_increase = 10.0;

  /// min sum_{t<T} (u_t - ubar)'R(u_t - ubar) + (x_T - g)'Q(x_T - g), the diff drive's cost
  /// without the hinge terms.
  ocp::Problem problem() const;
  /// d_i(x_t) >= 0 for the 11 discs and 4 walls, as one 15-row inequality -d(x) <= 0 on
  /// x_1..x_{T-1} (stage, from t = 1) and on x_T (terminal).
  ocp::Constraints constraints() const;
  /// The augmented Lagrangian's options with `inner` inside (zero controls to start).
  solvers::AugmentedLagrangianOptions options(solvers::AugmentedLagrangianInner inner) const;
};

/// `tron run diffdrive-hard`: the augmented Lagrangian with TRON ("tron") and with plain iLQR
/// ("ilqr") inside, and for comparison the same obstacles as exact penalties solved by TRON
/// ("tron_penalty": DiffDriveTask, the hinge formulation). Quick: 20 outer iterations each.
std::vector<SummaryRow> run_diffdrive_hard(const RunOptions& options);

}  // namespace tron::experiments
