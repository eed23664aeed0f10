// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// ADMM for trajectory problems whose non-smooth part is an L1 norm of some controls (Le Cleac'h
// & Manchester 2019, "Fast solution of optimal control problems with L1 cost"). With the split
// u = z and scaled dual w, one iteration is
//   u <- argmin f(u) + (rho/2) |u - z + w|^2      (warm-started iLQR, a few iterations),
//   z <- soft_threshold(u + w, weight / rho),       w <- w + u - z,
// and it stops when the primal residual |u - z| and the dual residual rho |z - z_prev| (both
// inf-norms over the split components) are small.
#pragma once

#include <Eigen/Core>
#include <iosfwd>
#include <limits>
#include <memory>
#include <string>

#include "tron/core/iteration_record.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/trajectory_result.hpp"

namespace tron::solvers {

/// The inner iLQR options ADMM starts from: IlqrOptions' defaults without the
/// relative-decrease stop, because near an ADMM fixed point the primal steps are tiny (their
/// decrease ~ |u - z|^2) yet still needed for the residuals to reach their tolerances.
inline IlqrOptions admm_inner_defaults() {
  IlqrOptions inner;
  inner.relative_decrease_tolerance = 0.0;
  return inner;
}

/// Options of ADMM. The defaults run to residuals of 1e-6 with rho = 1.
struct AdmmOptions {
  /// ADMM iterations (each: one warm-started inner iLQR solve, z step, w step). >= 1.
  int max_iterations = 300;
  /// Penalty rho > 0 of the augmented term (rho/2)|u - z + w|^2 (same for every split
  /// component). Larger rho enforces u = z faster but makes the z step shrink less per iteration.
  double rho = 1.0;
  /// iLQR iterations per ADMM iteration (>= 1). Few iterations = inexact, cheap primal steps.
  int max_inner_iterations = 10;
  /// Inner iLQR stops when the inf-norm of the augmented gradient in u is below this (>= 0).
  double inner_tolerance = 1e-8;
  /// Stop when |u - z|_inf <= primal_tolerance and rho |z - z_prev|_inf <= dual_tolerance
  /// (both >= 0; 0 and 0 run all iterations).
  double primal_tolerance = 1e-6;
  double dual_tolerance = 1e-6;
  /// Residual balancing (Boyd et al. 2011, sec. 3.4.1): when one residual exceeds
  /// `rho_balance` times the other, rho is multiplied or divided by `rho_factor` (w rescaled).
  /// Off by default (the paper's baseline keeps rho fixed).
  bool adaptive_rho = false;
  double rho_balance = 10.0;  ///< > 1
  double rho_factor = 2.0;    ///< > 1
  /// Wall-time budget in seconds (> 0).
  double time_limit_s = std::numeric_limits<double>::infinity();
  /// Options of the inner iLQR (its log and callback are not used); see admm_inner_defaults().
  IlqrOptions inner = admm_inner_defaults();
  /// Iteration log (null = silent); not owned. Rows carry the rho column.
  std::ostream* log = nullptr;
  int verbosity = 1;
  /// Called after every iteration; false stops with kUserStop.
  core::IterationCallback callback;

  /// Empty when valid, else one line per broken rule naming field, value and rule.
  [[nodiscard]] std::string validate() const;
};

class AdmmWorkspace;

/// ADMM on a problem whose every stage max-term is an L1 term on one control component
/// (ocp::MaxTerm::is_control_l1) and whose terminal cost has no max-terms. Construct once
/// (allocates), solve many times (no allocation in the loop). The problem must outlive the
/// solver.
///
/// The returned trajectory is the rolled-out u of the last iteration (dynamically feasible);
/// `objective` is its true non-smooth objective. `stationarity` holds the final |u - z|_inf.
/// \sa TronIlqr, which handles any max-terms and certifies convex problems.
class Admm {
 public:
  using Options = AdmmOptions;

  /// Throws std::invalid_argument on invalid options or a problem with non-L1 max-terms.
  explicit Admm(const ocp::Problem& problem, Options options = {});
  ~Admm();
  Admm(Admm&&) noexcept;
  Admm& operator=(Admm&&) noexcept;

  /// Solves from the controls u0 (m x T); z starts at u0 and w at 0. Throws
  /// std::invalid_argument if u0 is mis-sized or not finite.
  TrajectoryResult solve(const ocp::ControlTrajectory& u0);

  /// L1 weight of each control component (m): the sum of the weights of the stage L1 terms on
  /// it, 0 for components that are not split.
  const Eigen::VectorXd& l1_weights() const;

  const Options& options() const { return options_; }

 private:
  const ocp::Problem* problem_;
  Options options_;
  std::unique_ptr<AdmmWorkspace> workspace_;
};

/// soft_threshold(v, k) = sign(v) max(|v| - k, 0), the proximal map of k|.|, k >= 0.
inline double soft_threshold(double v, double k) {
  return v > k ? v - k : (v < -k ? v + k : 0.0);
}

}  // namespace tron::solvers
