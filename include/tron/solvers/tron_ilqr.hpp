// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// TRON-iLQR (paper Algorithm 2): each outer iteration minimises the smoothed objective
// sum_t f_t + eta log sum_j theta_tij exp(g_tij / eta) by warm-started iLQR, then updates the
// duals theta <- lambda; eta fixed or decreasing. On convex linear problems the duals also give
// a lower bound on the optimum (weak duality, one Riccati pass), so the gap is certified.
#pragma once

#include <Eigen/Core>
#include <iosfwd>
#include <limits>
#include <memory>
#include <string>

#include "tron/core/iteration_record.hpp"
#include "tron/ocp/dual_weights.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/trajectory_result.hpp"

namespace tron::solvers {

/// Options of TRON-iLQR. Defaults reach a relative gap <= 1e-6 on convex linear problems.
struct TronIlqrOptions {
  /// Outer iterations (dual updates). >= 1.
  int max_iterations = 300;
  /// eta of the first outer iteration (> 0).
  double eta_initial = 1.0;
  /// eta_{k+1} = max(eta_min, eta_decrease * eta_k); 1 keeps eta fixed. In (0, 1].
  double eta_decrease = 1.0;
  /// Floor of the eta schedule (> 0, <= eta_initial).
  double eta_min = 1e-6;
  /// Initial duals for every 2-piece term (theta_1, theta_2); empty = uniform. Entries > 0.
  Eigen::VectorXd initial_theta;
  /// Inner tolerance schedule eps_k = max(inner_tolerance_min, eps_0 * decrease^k) on the
  /// inf-norm of the smoothed gradient in u.
  double inner_tolerance_initial = 1e-3;
  double inner_tolerance_decrease = 0.5;
  double inner_tolerance_min = 1e-10;
  /// Maximum inner iLQR iterations per outer iteration. >= 1.
  int max_inner_iterations = 50;
  /// Stop when the non-smooth stationarity measure is below this (0 disables).
  double stationarity_tolerance = 1e-9;
  /// Stop when the certified relative gap is below this (convex linear problems; 0 disables).
  double gap_tolerance = 1e-7;
  /// Compute the certificate when the problem is convex linear.
  bool certify = true;
  /// Wall-time budget in seconds.
  double time_limit_s = std::numeric_limits<double>::infinity();
  /// Options of the inner iLQR (its log and callback are not used).
  IlqrOptions inner;
  /// Iteration log (null = silent); not owned. verbosity 2 adds inner rows.
  std::ostream* log = nullptr;
  int verbosity = 1;
  core::IterationCallback callback;

  [[nodiscard]] std::string validate() const;
};

class TronIlqrWorkspace;

/// TRON-iLQR on a problem; the problem must outlive the solver.
class TronIlqr {
 public:
  using Options = TronIlqrOptions;

  /// Throws std::invalid_argument on invalid options (or initial_theta of the wrong size).
  explicit TronIlqr(const ocp::Problem& problem, Options options = {});
  ~TronIlqr();
  TronIlqr(TronIlqr&&) noexcept;
  TronIlqr& operator=(TronIlqr&&) noexcept;

  /// Solves from controls u0 (m x T). Duals start from options().initial_theta.
  TrajectoryResult solve(const ocp::ControlTrajectory& u0);
  /// Solves from controls u0 and given duals (warm start).
  TrajectoryResult solve(const ocp::ControlTrajectory& u0, const ocp::DualWeights& duals);

  const Options& options() const { return options_; }

 private:
  const ocp::Problem* problem_;
  Options options_;
  std::unique_ptr<TronIlqrWorkspace> workspace_;
};

}  // namespace tron::solvers
