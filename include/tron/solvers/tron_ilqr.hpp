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
#include "tron/core/schedule.hpp"
#include "tron/ocp/dual_weights.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/trajectory_result.hpp"

namespace tron::solvers {

/// Options of TRON-iLQR. The defaults alone reach a certified relative gap <= 1e-6 on convex
/// linear problems (tests/solvers/tron_ilqr_test.cpp checks this on random problems).
struct TronIlqrOptions {
  /// Outer iterations (dual updates). >= 1.
  int max_iterations = 300;
  /// The eta and inner-tolerance schedule (core/schedule.hpp), eta and the tolerances in units
  /// of the cost scale (below). The default starts very smooth: at eta = 100 the first smoothed
  /// problem is nearly the LQ problem of the duals' average pieces, which one or a few iLQR
  /// iterations solve from any guess; the dual updates then sort the pieces while eta falls by
  /// 0.3 per outer iteration to its floor 1e-4 (reached in 13 outer iterations; at a fixed eta
  /// the dual updates still converge, the entropic proximal-point method, so the floor need not
  /// be tiny). The inner tolerance (inf-norm of the smoothed gradient in u) starts loose (30,
  /// halved per outer iteration): the early dual updates, at large eta, need no accurate inner
  /// solution; it is below 1e-3 from outer iteration 16 on.
  core::ScheduleOptions schedule;
  /// The cost scale sigma: eta (initial and floor), the inner tolerances, the stationarity
  /// tolerance and the floor of the gap's denominator are multiplied by it, so that a problem
  /// whose costs are all multiplied by s is solved the same way. 0 (default) = automatic:
  /// sigma = min(1, |J|) with J the lowest true objective met so far (the initial guess's at
  /// the start; at least 1e-30), so eta and the tolerances are in absolute cost units on
  /// problems whose objective stays >= 1, and relative to the objective below that. A positive
  /// value fixes sigma (1 = every quantity in absolute cost units). Finite, >= 0.
  double cost_scale = 0.0;
  /// Initial duals for every term (theta_1, ..., theta_K, entries > 0, normalised); empty =
  /// uniform 1/K. Every max-term of the problem must then have K pieces.
  Eigen::VectorXd initial_theta;
  /// Maximum inner iLQR iterations per outer iteration. >= 1.
  int max_inner_iterations = 50;
  /// Stop (kConverged) when the stationarity measure max(|grad_u (f + sum lambda g)|_inf,
  /// sum lambda_j (max g - g_j)) is at most this times the cost scale (finite, >= 0; 0
  /// disables). Used when no finite certificate is available (otherwise the gap decides, which
  /// is the sharper test).
  double stationarity_tolerance = 1e-9;
  /// Stop (kConverged) when the certified relative gap of the best iterate,
  /// (objective - lower_bound) / max(|objective|, cost scale), is at most this (convex linear
  /// problems; finite, >= 0; 0 disables).
  double gap_tolerance = 1e-7;
  /// Compute the certificate (one exact Riccati pass per outer iteration) when the problem is
  /// convex linear.
  bool certify = true;
  /// Compute the dual checks (stationarity and, when certifying, the bound) only at outer
  /// iterations where they can stop the solve. Weak duality bounds the gap from below by the
  /// complementarity C = sum_ij lambda_ij (max_k g_ik - g_ij), which the dual update gives at
  /// no extra pass: J - LB(lambda) = C + (L(u) - min L) >= C. While even the bound J - C
  /// would leave the best iterate's gap above gap_tolerance (and C exceeds the stationarity
  /// tolerance where that decides) nothing is computed. The iterates and the stop are those of
  /// false (checks at every iteration): a stop is always on checks computed at that iteration,
  /// and the returned iterate always has its own checks (computed at the end if they were
  /// skipped), so lower_bound and gap are certified for the returned objective. History rows
  /// carry the best bound computed so far.
  bool skip_certificates = true;
  /// Wall-time budget in seconds (> 0).
  double time_limit_s = std::numeric_limits<double>::infinity();
  /// With inner.second_order_dynamics (DDP): the first outer iteration (1-based) whose inner
  /// solve uses it; the ones before run Gauss-Newton. Far from a solution DDP's curvature is
  /// often indefinite, and the Levenberg-Marquardt regularisation it then needs makes its
  /// iterations no better than Gauss-Newton's, at a higher cost (the needle: 2). >= 1.
  int second_order_from_iteration = 1;
  /// Options of the inner iLQR (gradient_tolerance and max_iterations are replaced by the
  /// schedule above; its log and callback are not used: verbosity 2 above prints its rows).
  IlqrOptions inner;
  /// Iteration log (null = silent); not owned. Verbosity (>= 0): 0 silent; 1 one row per
  /// outer iteration; 2 also one indented row per accepted inner iLQR iteration (iteration,
  /// smoothed objective, gradient inf-norm, step inf-norm, LM mu after the step), printed as
  /// the inner run goes, so an outer row follows the inner rows that led to it.
  std::ostream* log = nullptr;
  int verbosity = 1;
  /// Called after every outer iteration; returning false stops with kUserStop.
  core::IterationCallback callback;

  /// Empty when valid, else one line per broken rule naming field, value and rule (the inner
  /// options' lines are prefixed `TronIlqrOptions::inner.`).
  [[nodiscard]] std::string validate() const;
};

/// The cost scale sigma of `options` when the lowest true objective so far is
/// `best_objective`: options.cost_scale when positive, else min(1, |best_objective|) clamped
/// to [1e-30, 1] (1 when not finite).
double tron_cost_scale(const TronIlqrOptions& options, double best_objective);
/// (objective - lower_bound) / max(|objective|, cost_scale); 0 when the bound reaches the
/// objective, NaN when either is NaN.
double tron_relative_gap(double objective, double lower_bound, double cost_scale);

class TronIlqrWorkspace;

/// TRON-iLQR on a problem; the problem must outlive the solver. Construction allocates every
/// buffer; solve(u0, result) on a result of an earlier solve allocates nothing.
///
/// The result is the best iterate: the outer iterate (the initial guess included) of lowest
/// true objective, with the duals, stationarity and complementarity computed at it
/// (`result.best_iteration` says which; `result.iterations` counts every outer iteration
/// done). At a fixed eta the iterates need not decrease the true objective monotonically
/// (state-only hinge costs can drift away from a good iterate), so the last one may be worse.
///
/// Example:
/// \code
///   tron::solvers::TronIlqrOptions options;
///   options.schedule.eta_initial = 0.1;
///   options.schedule.eta_decrease = 1.0;             // fixed eta, as the paper's satellite task
///   options.initial_theta = Eigen::Vector2d(0.5, 0.5);
///   tron::solvers::TronIlqr tron(problem, options);
///   tron::solvers::TrajectoryResult r = tron.solve(u0);
///   // r.objective, r.lower_bound, r.gap (convex linear problems), r.duals, r.history ...
/// \endcode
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
  /// Solves from controls u0 and given duals (warm start; sized for the problem).
  TrajectoryResult solve(const ocp::ControlTrajectory& u0, const ocp::DualWeights& duals);
  /// As above, writing into `result` (allocation-free when `result` is from an earlier solve
  /// of this solver).
  void solve(const ocp::ControlTrajectory& u0, const ocp::DualWeights& duals,
             TrajectoryResult& result);
  void solve(const ocp::ControlTrajectory& u0, TrajectoryResult& result);

  /// The duals solve(u0) starts from.
  const ocp::DualWeights& initial_duals() const;
  /// True when lower bounds are computed (options().certify and Problem::is_convex_linear()).
  bool certifies() const;

  const ocp::Problem& problem() const { return *problem_; }
  const Options& options() const { return options_; }

 private:
  const ocp::Problem* problem_;
  Options options_;
  std::unique_ptr<TronIlqrWorkspace> workspace_;
};

}  // namespace tron::solvers
