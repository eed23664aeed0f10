// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// iLQR (Li & Todorov 2004): Gauss-Newton backward pass with Levenberg-Marquardt regularisation
// and an Armijo backtracking line search on the expected decrease. On a problem with max-terms
// it is the paper's baseline: each max-term contributes its active piece's derivatives.
#pragma once

#include <iosfwd>
#include <limits>
#include <memory>
#include <string>

#include "tron/core/iteration_record.hpp"
#include "tron/core/status.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/solvers/stage_objective.hpp"
#include "tron/solvers/trajectory_result.hpp"

namespace tron::solvers {

/// Options of iLQR. The defaults solve smooth problems to a gradient inf-norm of 1e-9.
struct IlqrOptions {
  /// Maximum iLQR iterations (each: backward pass and line search at one iterate; a rejected
  /// step counts). >= 1.
  int max_iterations = 200;
  /// Stop (kConverged) when the inf-norm of the gradient of the objective with respect to the
  /// controls (exact, by an adjoint pass through the dynamics Jacobians) is at most this. >= 0.
  double gradient_tolerance = 1e-9;
  /// Stop (kConverged) when an accepted step decreases the objective by at most this times
  /// |objective|. >= 0 (0 disables).
  double relative_decrease_tolerance = 1e-14;
  /// Wall-time budget in seconds (> 0); the iterate is then the last accepted one (kTimeLimit).
  double time_limit_s = std::numeric_limits<double>::infinity();
  /// Levenberg-Marquardt regularisation: mu I is added to Quu in the backward pass. It starts
  /// at `regularization_initial` (>= 0; 0 = pure Gauss-Newton, which makes one iteration exact
  /// on linear-quadratic problems), grows by `regularization_increase` (> 1) after a failed
  /// backward pass (Quu + mu I not positive definite) or a rejected step (from at least
  /// `regularization_min`), shrinks by `regularization_decrease` (in (0, 1)) after an accepted
  /// step and drops to 0 below `regularization_min` (> 0). Past `regularization_max`
  /// (> regularization_min) the solve stops with kLineSearchFailed.
  double regularization_initial = 0.0;
  double regularization_min = 1e-8;
  double regularization_max = 1e10;
  double regularization_increase = 10.0;
  double regularization_decrease = 0.25;
  /// Armijo constant c: accept step size alpha when the objective decreases by at least
  /// c times the decrease the backward pass predicts for alpha. In (0, 1).
  double armijo = 1e-4;
  /// Step shrink factor of the backtracking line search; in (0, 1).
  double backtrack = 0.5;
  /// Interpolating backtracking: after a rejected trial of step alpha, the next step is the
  /// minimiser of the quadratic through the objective at 0, the slope there the backward pass
  /// predicts and the objective at alpha, kept within [min(0.1, backtrack), backtrack] * alpha
  /// (backtrack * alpha when that quadratic is not convex). false: backtrack * alpha.
  bool interpolate_backtracking = false;
  /// Trial step sizes per line search (1, backtrack, backtrack^2, ...) before the step is
  /// rejected. >= 1.
  int max_line_search_steps = 30;
  /// Differential dynamic programming: the backward pass adds the dynamics' curvature
  /// sum_i V_x,i(t+1) d2F_t,i/d(x, u)^2 (Dynamics::add_second_order, V_x the value gradient at
  /// t + 1) to Qxx, Qux and Quu, which Gauss-Newton iLQR (false, the default) drops. It pays
  /// where that curvature is large, e.g. nonlinear dynamics under a large terminal residual
  /// (the costates are then large), where Gauss-Newton converges only linearly; near a
  /// solution DDP converges quadratically. Each backward pass then also evaluates the second
  /// derivatives. Quu may be indefinite: the Levenberg-Marquardt rule above raises mu until
  /// Quu + mu I is positive definite, and the line search still accepts only steps that
  /// decrease the objective. The solver's constructor throws std::invalid_argument when the
  /// problem's dynamics provide no second derivatives (Dynamics::has_second_order() false);
  /// linear dynamics have none to add and are solved as with false.
  bool second_order_dynamics = false;
  /// Iteration log of solve() (null = silent); not owned. minimize() never logs.
  std::ostream* log = nullptr;
  /// 1: one row per iteration. (>= 0; 0 silences the log.)
  int verbosity = 1;
  /// Called by solve() after every iteration; returning false stops with kUserStop.
  core::IterationCallback callback;

  /// Empty when valid, else one line per broken rule naming field, value and rule.
  [[nodiscard]] std::string validate() const;
};

/// Counters accumulated over every iteration since the last reset_counters() (solve() resets
/// them; TRON reads them after its inner runs).
struct IlqrCounters {
  int iterations = 0;         ///< backward passes + line searches (rejected ones included)
  int line_search_steps = 0;  ///< trial rollouts
  int rejected_steps = 0;     ///< iterations whose line search found no acceptable step
  TimeBreakdown times;        ///< derivatives, backward passes, line searches
};

class IlqrWorkspace;

/// iLQR on a problem. Construct once (allocates), solve many times (allocates nothing in the
/// loop). The problem and objective are referenced, not copied: they must outlive the solver.
///
/// Example (baseline on the true non-smooth objective):
/// \code
///   tron::solvers::Ilqr ilqr(problem);
///   tron::solvers::TrajectoryResult r = ilqr.solve(Eigen::MatrixXd::Zero(m, T));
///   std::cout << r.brief_report() << "\n";
/// \endcode
/// Example (warm-started inner solver on any smooth StageObjective, as TRON and ADMM use it):
/// \code
///   tron::solvers::Ilqr inner(problem, my_objective, options);
///   core::Status status; double gradient;
///   int iterations = inner.minimize(u, x, 1e-8, 50, &gradient, &status);  // u, x updated
/// \endcode
class Ilqr {
 public:
  using Options = IlqrOptions;

  /// iLQR on the problem itself: smooth parts plus, for each max-term, its active piece
  /// (the paper's non-smooth baseline). Throws std::invalid_argument on invalid options.
  explicit Ilqr(const ocp::Problem& problem, Options options = {});

  /// iLQR on any smooth objective over the problem's dynamics (TRON's smoothed objective,
  /// ADMM's augmented one). `objective` is not owned. The result's `objective` (and every
  /// history row's) is still the problem's true non-smooth objective.
  Ilqr(const ocp::Problem& problem, StageObjective& objective, Options options = {});

  ~Ilqr();
  Ilqr(Ilqr&&) noexcept;
  Ilqr& operator=(Ilqr&&) noexcept;

  /// Solves from the controls u0 (m x T). Throws std::invalid_argument if u0 is mis-sized or
  /// not finite; numerical trouble is reported in the status, never thrown. Allocates only the
  /// returned result.
  TrajectoryResult solve(const ocp::ControlTrajectory& u0);

  /// As solve(u0), writing into `result`. When `result` comes from an earlier solve of this
  /// solver (or was prepared by prepare_result()), nothing at all is allocated.
  void solve(const ocp::ControlTrajectory& u0, TrajectoryResult& result);

  /// Sizes `result` (trajectories, history capacity, message capacity) for allocation-free
  /// solve(u0, result) calls.
  void prepare_result(TrajectoryResult& result) const;

  /// Runs iLQR from `u` (m x T, updated in place; `x` is set to its rollout, n x (T+1), sized
  /// here if needed) until the gradient inf-norm is at most `gradient_tolerance`, a step
  /// decreases the objective by at most options().relative_decrease_tolerance * |objective|,
  /// or `max_iterations` iterations were done; used warm-started by TRON and ADMM. Returns the
  /// number of iterations, sets `*gradient_norm` (at the returned u) and `*status`. `u` is
  /// always the best finite iterate. No allocation (once x is sized). Counters accumulate.
  int minimize(ocp::ControlTrajectory& u,
               ocp::StateTrajectory& x,
               double gradient_tolerance,
               int max_iterations,
               double* gradient_norm,
               core::Status* status);
  /// As above, calling `each_iteration` at the start (iteration 0) and after every accepted
  /// iteration of this run (a rejected step, which raises mu, gives no row) with: iteration,
  /// the minimised objective (`objective`), its gradient inf-norm (`stationarity`), trial
  /// steps of the line search (`inner_iterations`) and the step's inf-norm (`step_norm`);
  /// regularization() is then the mu the next iteration starts from. Returning false stops the
  /// run (status kUserStop). TRON's verbosity-2 log uses it.
  int minimize(ocp::ControlTrajectory& u,
               ocp::StateTrajectory& x,
               double gradient_tolerance,
               int max_iterations,
               double* gradient_norm,
               core::Status* status,
               const core::IterationCallback& each_iteration);

  /// Objective value (the one minimised) of the last minimize()/solve() iterate.
  double last_objective() const;
  /// LM regularisation at the end of the last run; it is kept for the next minimize() call.
  double regularization() const;
  /// Resets the regularisation to options().regularization_initial.
  void reset_regularization();

  /// Switches DDP (IlqrOptions::second_order_dynamics) on or off for the next runs (TRON
  /// starts its inner solves with Gauss-Newton this way). Throws std::invalid_argument when
  /// switching it on for dynamics without second derivatives.
  void set_second_order_dynamics(bool on);

  /// Replaces the objective minimised (same problem); not owned.
  void set_objective(StageObjective& objective);
  StageObjective& objective() { return *objective_; }

  const IlqrCounters& counters() const;
  void reset_counters();

  const ocp::Problem& problem() const { return *problem_; }
  const Options& options() const { return options_; }

 private:
  const ocp::Problem* problem_;
  Options options_;
  std::unique_ptr<StageObjective> own_objective_;  // the active-piece baseline
  StageObjective* objective_;
  std::unique_ptr<IlqrWorkspace> workspace_;
};

}  // namespace tron::solvers
