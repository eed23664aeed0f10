// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The satellite-rendezvous task (paper section 6.4, EXPERIMENTS.md section 4): Clohessy-
// Wiltshire relative dynamics (p2 radial), RK4 with dt = 6000/99 (linear, so A and B of the
// step are exact matrices), cost sum 1/2|u|^2 + 100|u|_1 + 1/2 x_T'(100 I)x_T. Convex: TRON's
// certificate applies, and the optimum thrusts at first and then coasts.
#pragma once

#include <Eigen/Core>

#include "tron/ocp/problem.hpp"
#include "tron/solvers/admm.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace tron::experiments {

/// The continuous model xdot = Ac x + Bc u of the chaser relative to the target, state
/// (p1, p2, p3, v1, v2, v3), control force u (3), mean motion n, mass m:
///   v1' = 2n v2 + u1/m,  v2' = -2n v1 + 3n^2 p2 + u2/m,  v3' = -n^2 p3 + u3/m.
struct ClohessyWiltshire {
  double mean_motion;  ///< n = sqrt(mu / a^3) in 1/s
  double mass;         ///< m in kg
  Eigen::Matrix<double, 6, 6> Ac() const;
  Eigen::Matrix<double, 6, 3> Bc() const;
  /// The exact matrices of one classical RK4 step of a linear ODE with the control held:
  /// A = sum_{k<=4} (h Ac)^k / k!, B = h sum_{k<=3} (h Ac)^k / (k+1)! Bc.
  void rk4(double h, Eigen::Matrix<double, 6, 6>& A, Eigen::Matrix<double, 6, 3>& B) const;
};

/// The satellite task with EXPERIMENTS.md's settings; `iterations` may be lowered for tests.
struct SatelliteTask {
  int horizon = 100;
  double dt = 6000.0 / 99.0;
  /// Outer iterations of every solver (EXPERIMENTS.md: 300).
  int iterations = 300;
  double l1_weight = 100.0;
  double terminal_weight = 100.0;
  double admm_rho = 1.0;
  /// The paper's fixed eta (EXPERIMENTS.md), used by paper_tron_options().
  double tron_paper_eta = 0.1;
  /// eta_k = max(tron_eta_min, tron_eta * tron_eta_decrease^k). The paper keeps eta = 0.1 fixed;
  /// a fixed eta makes the outer loop a linearly converging proximal method on the duals (437
  /// inner iterations with 0.95 per step from 0.1). Starting smooth (eta = 100, where the
  /// first smoothed problem is nearly the LQ problem without the L1 terms) and dividing by
  /// about 3 per outer iteration down to 1e-4 reaches the certified optimum in 16 outer
  /// iterations; the duals then make the zeros exact. The inner iLQR runs start loose
  /// (gradient inf-norm 30) and tighten by 0.6 per dual update (eps_k = 30 * 0.6^k): the early
  /// dual updates need no accurate inner solution, which saves a third of the inner
  /// iterations (16 outer / 55 inner against 16 / 88 with the defaults' 1e-3 halved, eta
  /// divided by 3.3 to 3e-4; docs/benchmarks.md, "Satellite TRON solve"). The stop is the
  /// issue's bar, a certified relative gap of 1e-6.
  double tron_eta = 100.0;
  double tron_eta_decrease = 0.35;
  double tron_eta_min = 1e-4;
  double tron_inner_tolerance = 30.0;
  double tron_inner_tolerance_decrease = 0.6;
  double tron_gap_tolerance = 1e-6;

  static ClohessyWiltshire model();
  static Eigen::Matrix<double, 6, 1> x0();

  /// LinearDynamics (RK4 matrices), stage 1/2 u'u + 100 |u|_1 (three abs_control terms),
  /// terminal 1/2 x'(100 I)x; is_convex_linear() holds.
  ocp::Problem problem() const;
  /// (1, 1, 1) at every step.
  ocp::ControlTrajectory initial_controls() const;
  /// Duals 0.5, the eta and inner-tolerance schedules above, `iterations` outer iterations,
  /// certificate on, stop at the certified gap tron_gap_tolerance.
  solvers::TronIlqrOptions tron_options() const;
  /// The paper's own TRON setting: tron_options() with eta fixed at tron_paper_eta and the
  /// default inner-tolerance schedule.
  solvers::TronIlqrOptions paper_tron_options() const;
  solvers::IlqrOptions ilqr_options() const;
  /// ADMM on all three components, rho = 1.
  solvers::AdmmOptions admm_options() const;
};

}  // namespace tron::experiments
