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
#include "tron/ocp/problem.hpp"
#include "tron/solvers/stage_objective.hpp"
#include "tron/solvers/trajectory_result.hpp"

namespace tron::solvers {

/// Options of iLQR. The defaults solve smooth problems to a gradient of 1e-9.
struct IlqrOptions {
  /// Maximum iLQR iterations (each: derivatives, backward pass, line search). >= 1.
  int max_iterations = 200;
  /// Stop when the inf-norm of the gradient of the objective with respect to u (from the
  /// backward pass) is below this. >= 0.
  double gradient_tolerance = 1e-9;
  /// Stop when an accepted step decreases the objective by less than this times |objective|.
  double relative_decrease_tolerance = 1e-14;
  /// Wall-time budget in seconds (> 0); the iterate is the last accepted one.
  double time_limit_s = std::numeric_limits<double>::infinity();
  /// Levenberg-Marquardt regularisation mu added to Quu (and to Vxx in the backward pass).
  double regularization_initial = 1e-6;
  double regularization_min = 1e-10;
  double regularization_max = 1e10;
  /// mu <- mu * factor after a failed backward pass / rejected step (> 1).
  double regularization_increase = 10.0;
  /// mu <- mu * factor after an accepted step (in (0, 1)).
  double regularization_decrease = 0.5;
  /// Armijo constant c in f(alpha) <= f(0) - c * alpha * expected_decrease; in (0, 1).
  double armijo = 1e-4;
  /// Step shrink factor of the backtracking line search; in (0, 1).
  double backtrack = 0.5;
  /// Trial steps per line search before the step is rejected. >= 1.
  int max_line_search_steps = 30;
  /// Iteration log (null = silent); not owned.
  std::ostream* log = nullptr;
  /// 1: one row per iteration; 2: also inner details.
  int verbosity = 1;
  /// Called after every iteration; false stops with kUserStop.
  core::IterationCallback callback;

  /// Empty when valid, else one line per broken rule naming field, value and rule.
  [[nodiscard]] std::string validate() const;
};

class IlqrWorkspace;

/// iLQR on a problem. Construct once (allocates), solve many times (allocates nothing in the
/// loop). The problem and objective are referenced, not copied: they must outlive the solver.
class Ilqr {
 public:
  using Options = IlqrOptions;

  /// iLQR on the problem itself: smooth parts plus, for each max-term, its active piece
  /// (the paper's non-smooth baseline). Throws std::invalid_argument on invalid options.
  explicit Ilqr(const ocp::Problem& problem, Options options = {});

  /// iLQR on any smooth objective over the problem's dynamics (TRON's smoothed objective,
  /// ADMM's augmented one). `objective` is not owned.
  Ilqr(const ocp::Problem& problem, StageObjective& objective, Options options = {});

  ~Ilqr();
  Ilqr(Ilqr&&) noexcept;
  Ilqr& operator=(Ilqr&&) noexcept;

  /// Solves from the controls u0 (m x T). Throws std::invalid_argument if u0 is mis-sized or
  /// not finite; numerical trouble is reported in the status, never thrown.
  TrajectoryResult solve(const ocp::ControlTrajectory& u0);

  /// Runs iLQR from `u` (m x T, updated in place, x its rollout) until the inner stopping
  /// rules of `options()` hold or `max_iterations` is reached; used warm-started by TRON and
  /// ADMM. Returns the number of iterations and sets `gradient_norm` and `status`. No
  /// allocation.
  int minimize(ocp::ControlTrajectory& u,
               ocp::StateTrajectory& x,
               double gradient_tolerance,
               int max_iterations,
               double* gradient_norm,
               core::Status* status);

  /// Replaces the objective minimised (same problem); not owned.
  void set_objective(StageObjective& objective);

  const Options& options() const { return options_; }

 private:
  const ocp::Problem* problem_;
  Options options_;
  std::unique_ptr<StageObjective> own_objective_;  // the active-piece baseline
  StageObjective* objective_;
  std::unique_ptr<IlqrWorkspace> workspace_;
};

}  // namespace tron::solvers
