// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Augmented Lagrangian for side constraints c(x_t, u_t) <= 0, h(x_t, u_t) = 0 (ocp/constraints),
// ALTRO-style (Howell, Jackson & Manchester 2019) and merged with TRON's dual update: one outer
// iteration minimises, warm-started, the smoothed cost plus the augmented terms
//   (1/(2 mu)) (max(0, lambda + mu c)^2 - lambda^2)  and  nu h + (mu/2) h^2,
// then updates TRON's duals theta <- softmax(log theta + g/eta), the multipliers
// lambda <- max(0, lambda + mu c), nu <- nu + mu h, and the penalty mu (times
// penalty_increase when the violation fell by less than violation_decrease).
#pragma once

#include <Eigen/Core>
#include <iosfwd>
#include <limits>
#include <memory>
#include <string>

#include "tron/core/iteration_record.hpp"
#include "tron/core/schedule.hpp"
#include "tron/ocp/constraints.hpp"
#include "tron/ocp/dual_weights.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/solvers/admm.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/trajectory_result.hpp"

namespace tron::solvers {

/// Which solver minimises the augmented objective inside each outer iteration.
enum class AugmentedLagrangianInner {
  kTron,  ///< TRON: smoothed max-terms, theta updated every outer iteration (default)
  kIlqr,  ///< iLQR on the true non-smooth cost (active pieces) plus the augmented terms
  kAdmm,  ///< ADMM (L1 control costs only) run to its tolerances in every outer iteration
};

/// Options of the augmented Lagrangian solver. The defaults reach a violation <= 1e-8 and a
/// relative objective error <= 1e-6 on the convex linear problems of the tests.
struct AugmentedLagrangianOptions {
  AugmentedLagrangianInner method = AugmentedLagrangianInner::kTron;
  /// Outer iterations (each: one inner minimisation, theta, multiplier and penalty update). >= 1.
  int max_iterations = 300;
  /// Converged only when the maximum violation max(max(0, c), |h|) is at most this (> 0) ...
  double constraint_tolerance = 1e-8;
  /// ... and the stationarity measure is at most this (>= 0): TRON: max(inner gradient of the
  /// augmented objective, theta's complementarity sum_j theta_j (max g - g_j), max |lambda c|);
  /// iLQR / ADMM: the inner solve converged and max |lambda c| <= this.
  double stationarity_tolerance = 1e-8;
  /// Penalty mu: starts at penalty_initial (> 0), multiplied by penalty_increase (> 1) after an
  /// outer iteration whose violation exceeds violation_decrease (in (0, 1]) times the previous
  /// one, capped at penalty_max (>= penalty_initial).
  double penalty_initial = 1.0;
  double penalty_increase = 10.0;
  double penalty_max = 1e9;
  double violation_decrease = 0.25;
  /// Stop with kInfeasible when the penalty is at penalty_max and the violation has not fallen
  /// below (1 - 1e-3) times its best value for this many outer iterations (>= 1).
  int infeasible_patience = 10;
  /// Add the exact second derivatives sum_r multiplier_r hess c_r of nonlinear constraints to
  /// the inner Hessian; false (default) uses the Gauss-Newton part mu J'J only, which keeps the
  /// inner problems convex where the constraints are (as ALTRO does).
  bool constraint_hessians = false;

  /// TRON's schedule (method kTron; core/schedule.hpp) in absolute cost units: eta from 1,
  /// halved per outer iteration down to 1e-6; the inner gradient tolerance (kTron, kIlqr) from
  /// 1e-3, halved per outer iteration down to 1e-10.
  core::ScheduleOptions schedule{1.0, 0.5, 1e-6, 1e-3, 0.5, 1e-10, 0.0};
  /// TRON's initial duals (method kTron): empty = uniform, else as TronIlqrOptions.
  Eigen::VectorXd initial_theta;
  /// Inner iLQR iterations per outer iteration (kTron, kIlqr). >= 1.
  int max_inner_iterations = 50;
  /// Options of the inner iLQR (kTron, kIlqr; gradient tolerance, iterations, log and callback
  /// are set by the outer loop).
  IlqrOptions inner;
  /// Options of the inner ADMM (kAdmm; log and callback are not used).
  AdmmOptions admm;
  /// Wall-time budget in seconds (> 0).
  double time_limit_s = std::numeric_limits<double>::infinity();
  /// Iteration log (null = silent; not owned): one row per outer iteration with the `viol`
  /// column. verbosity >= 0 (0 = silent).
  std::ostream* log = nullptr;
  int verbosity = 1;
  /// Called after every outer iteration; returning false stops with kUserStop.
  core::IterationCallback callback;

  /// Empty when valid, else one line per broken rule naming field, value and rule.
  [[nodiscard]] std::string validate() const;
};

class AugmentedLagrangianWorkspace;

/// min J(u) subject to the constraints, by the augmented Lagrangian. The problem and the
/// constraints are referenced and must outlive the solver; control bounds set on the problem
/// (Problem::set_control_bounds) are kept by the inner solver's backward pass.
///
/// The result's `objective` is the problem's true non-smooth objective, `max_violation` the
/// final maximum violation (also in every history row). Status: kConverged (violation and
/// stationarity within tolerance), kInfeasible (the violation stalled at the largest penalty:
/// the constraints look impossible to meet; the iterate is the least violating found),
/// kMaxIterations / kTimeLimit (the message says whether the constraints were met), or the
/// inner solver's failure.
///
/// Example:
/// \code
///   tron::ocp::Constraints constraints;
///   constraints.add_terminal(tron::ocp::state_bounds(lo, hi));
///   tron::solvers::AugmentedLagrangian solver(problem, constraints);
///   tron::solvers::TrajectoryResult r = solver.solve(u0);
///   // r.status, r.objective, r.max_violation; solver.multipliers().at(t, i) ...
/// \endcode
class AugmentedLagrangian {
 public:
  using Options = AugmentedLagrangianOptions;

  /// Throws std::invalid_argument on invalid options, constraints that do not fit the problem
  /// (Constraints::validate), initial_theta of the wrong size, or (kAdmm) a problem ADMM
  /// cannot take.
  AugmentedLagrangian(const ocp::Problem& problem,
                      const ocp::Constraints& constraints,
                      Options options = {});
  ~AugmentedLagrangian();
  AugmentedLagrangian(AugmentedLagrangian&&) noexcept;
  AugmentedLagrangian& operator=(AugmentedLagrangian&&) noexcept;

  /// Solves from controls u0 (m x T); multipliers start at 0, the penalty at penalty_initial.
  /// Throws std::invalid_argument if u0 is mis-sized or not finite.
  TrajectoryResult solve(const ocp::ControlTrajectory& u0);

  /// Multipliers of the last solve (layout of ocp::ConstraintValues): lambda >= 0 for
  /// inequalities, nu for equalities; at the solution lambda_r c_r = 0.
  const ocp::ConstraintValues& multipliers() const;
  /// Constraint values c, h at the last iterate (same layout).
  const ocp::ConstraintValues& constraint_values() const;
  /// Penalty at the end of the last solve.
  double penalty() const;

  const ocp::Problem& problem() const { return *problem_; }
  const ocp::Constraints& constraints() const { return *constraints_; }
  const Options& options() const { return options_; }

 private:
  const ocp::Problem* problem_;
  const ocp::Constraints* constraints_;
  Options options_;
  std::unique_ptr<AugmentedLagrangianWorkspace> workspace_;
};

}  // namespace tron::solvers
