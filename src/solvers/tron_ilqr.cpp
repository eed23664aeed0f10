// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// TRON-iLQR (paper Algorithm 2): warm-started iLQR on the smoothed objective, dual update
// theta <- softmax(log theta + g / eta), eta schedule, stationarity and (convex linear
// problems) the certified gap after every outer iteration.
#include "tron/solvers/tron_ilqr.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "option_rules.hpp"
#include "tron_ilqr_workspace.hpp"
#include "tron/solvers/active_piece_objective.hpp"
#include "tron/solvers/lq_certificate.hpp"
#include "tron/solvers/smoothed_objective.hpp"

namespace tron::solvers {

std::string validate_ilqr_options(const IlqrOptions& o, const std::string& prefix);

std::string TronIlqrOptions::validate() const {
  detail::OptionRules rules("TronIlqrOptions::");
  rules.require(max_iterations >= 1, "max_iterations", max_iterations, "must be >= 1");
  rules.append(schedule.validate("TronIlqrOptions::schedule."));
  rules.require(detail::finite_nonnegative(cost_scale), "cost_scale", cost_scale,
                "must be finite and >= 0");
  detail::require_initial_theta(rules, initial_theta);
  rules.require(max_inner_iterations >= 1, "max_inner_iterations", max_inner_iterations,
                "must be >= 1");
  rules.require(detail::finite_nonnegative(stationarity_tolerance), "stationarity_tolerance",
                stationarity_tolerance, "must be finite and >= 0");
  rules.require(detail::finite_nonnegative(gap_tolerance), "gap_tolerance", gap_tolerance,
                "must be finite and >= 0");
  rules.require(time_limit_s > 0.0, "time_limit_s", time_limit_s, "must be > 0");
  rules.require(verbosity >= 0, "verbosity", verbosity, "must be >= 0");
  rules.require(second_order_from_iteration >= 1, "second_order_from_iteration",
                second_order_from_iteration, "must be >= 1");
  rules.append(validate_ilqr_options(inner, "TronIlqrOptions::inner."));
  return rules.lines();
}

namespace {

IlqrOptions inner_options(const TronIlqrOptions& options) {
  IlqrOptions inner = options.inner;
  inner.log = nullptr;
  inner.callback = nullptr;
  inner.max_iterations = options.max_inner_iterations;
  inner.time_limit_s = options.time_limit_s;
  return inner;
}

void check_duals(const ocp::Problem& problem, const ocp::DualWeights& duals,
                 const ocp::DualWeights& layout) {
  if (duals.horizon() != problem.horizon() ||
      duals.num_stage_terms() != problem.stage_cost().num_max_terms() ||
      duals.num_terminal_terms() != problem.terminal_cost().num_max_terms() ||
      duals.flat().size() != layout.flat().size()) {
    throw std::invalid_argument("TronIlqr::solve: duals are not sized for the problem");
  }
  if (!duals.flat().allFinite()) {
    throw std::invalid_argument("TronIlqr::solve: duals are not finite");
  }
}

// The smallest automatic cost scale: keeps eta and the tolerances positive when the objective
// is exactly 0.
constexpr double kSmallestCostScale = 1e-30;

// Objectives within this relative distance of the best are ties (rounding of the sum over the
// horizon); the later iterate of a tie is kept (its duals are further along).
constexpr double kObjectiveTie = 1e-12;

}  // namespace

double tron_cost_scale(const TronIlqrOptions& options, double best_objective) {
  if (options.cost_scale > 0.0) return options.cost_scale;
  const double a = std::abs(best_objective);
  if (!std::isfinite(a)) return 1.0;
  return std::clamp(a, kSmallestCostScale, 1.0);
}

double tron_relative_gap(double objective, double lower_bound, double cost_scale) {
  const double difference = objective - lower_bound;
  const double denominator = std::max(std::abs(objective), cost_scale);
  if (!(difference > 0.0)) return std::isnan(difference) ? difference : 0.0;
  return difference / denominator;
}

TronIlqrWorkspace::TronIlqrWorkspace(const ocp::Problem& problem, const TronIlqrOptions& options)
    : initial_duals(problem),
      duals(problem),
      smoothed(problem, duals, options.schedule.eta_initial),
      inner(problem, smoothed, inner_options(options)),
      truth(problem),
      certificate(problem),
      dual_update(problem, smoothed.term_table()),
      schedule(options.schedule),
      u_previous(problem.control_dim(), problem.horizon()),
      best_u(problem.control_dim(), problem.horizon()),
      best_x(problem.state_dim(), problem.horizon() + 1),
      best_duals(problem) {
  inner_row = [this](const core::IterationRecord& r) {
    log_inner_row(r);
    return true;
  };
  if (options.initial_theta.size() > 0) {
    try {
      initial_duals.set_all(options.initial_theta);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(
          std::string("TronIlqrOptions::initial_theta: does not fit the problem's max-terms (") +
          e.what() + ")");
    }
  }
}

// Verbosity 2: one indented line per accepted inner iLQR iteration (the start of a run,
// iteration 0, is the previous outer row's point and prints nothing).
void TronIlqrWorkspace::log_inner_row(const core::IterationRecord& r) {
  if (inner_log == nullptr || r.iteration == 0) return;
  char text[160];
  std::snprintf(text, sizeof(text), "inner %3d smoothed %15.8e grad %8.2e step %8.2e mu %8.1e",
                r.iteration, r.objective, r.stationarity, r.step_norm, inner.regularization());
  inner_log->line(text);
}

bool TronIlqrWorkspace::improves(double J) const {
  return std::isfinite(J) &&
         (best_iteration < 0 || J <= lowest + kObjectiveTie * std::abs(lowest));
}

void TronIlqrWorkspace::offer(int iteration, double J, const ocp::StateTrajectory& x,
                              const ocp::ControlTrajectory& u, const DualCheck& check,
                              bool checked) {
  if (!improves(J)) return;
  lowest = best_iteration >= 0 ? std::min(lowest, J) : J;
  best_iteration = iteration;
  best_objective = J;
  best_u = u;
  best_x = x;
  best_duals = duals;
  best_check = check;
  best_checked = checked;
}

void TronIlqrWorkspace::reset_best() {
  best_iteration = -1;
  best_objective = lowest = std::numeric_limits<double>::infinity();
}

TronIlqr::TronIlqr(const ocp::Problem& problem, Options options)
    : problem_(&problem), options_(std::move(options)) {
  const Clock::time_point start = Clock::now();
  const std::string errors = options_.validate();
  if (!errors.empty()) throw std::invalid_argument(errors);
  workspace_ = std::make_unique<TronIlqrWorkspace>(problem, options_);
  workspace_->setup_time_s = seconds_since(start);
}

TronIlqr::~TronIlqr() = default;
TronIlqr::TronIlqr(TronIlqr&&) noexcept = default;
TronIlqr& TronIlqr::operator=(TronIlqr&&) noexcept = default;

const ocp::DualWeights& TronIlqr::initial_duals() const { return workspace_->initial_duals; }

bool TronIlqr::certifies() const { return options_.certify && workspace_->certificate.can_bound(); }

TrajectoryResult TronIlqr::solve(const ocp::ControlTrajectory& u0) {
  TrajectoryResult result;
  solve(u0, workspace_->initial_duals, result);
  return result;
}

TrajectoryResult TronIlqr::solve(const ocp::ControlTrajectory& u0, const ocp::DualWeights& duals) {
  TrajectoryResult result;
  solve(u0, duals, result);
  return result;
}

void TronIlqr::solve(const ocp::ControlTrajectory& u0, TrajectoryResult& result) {
  solve(u0, workspace_->initial_duals, result);
}

void TronIlqr::solve(const ocp::ControlTrajectory& u0,
                     const ocp::DualWeights& duals_in,
                     TrajectoryResult& result) {
  problem_->check_controls(u0);
  check_duals(*problem_, duals_in, workspace_->initial_duals);
  // The duals are copied first, so they may alias the result.
  if (&duals_in != &workspace_->duals) workspace_->duals = duals_in;
  run_tron_outer_loop(*problem_, options_, certifies(), *workspace_, u0, result);
}

}  // namespace tron::solvers
