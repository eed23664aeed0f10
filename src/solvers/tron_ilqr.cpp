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

#include "dual_update.hpp"
#include "ilqr_workspace.hpp"
#include "option_rules.hpp"
#include "tron/core/iteration_log.hpp"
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

class TronIlqrWorkspace {
 public:
  TronIlqrWorkspace(const ocp::Problem& problem, const TronIlqrOptions& options)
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

  /// Keeps (x, u), its objective J and the current duals as the best iterate when J is the
  /// lowest true objective so far (up to rounding ties, where the later iterate wins).
  /// Verbosity 2: one indented line per accepted inner iLQR iteration (the start of a run,
  /// iteration 0, is the previous outer row's point and prints nothing).
  void log_inner_row(const core::IterationRecord& r) {
    if (inner_log == nullptr || r.iteration == 0) return;
    char text[160];
    std::snprintf(text, sizeof(text), "inner %3d smoothed %15.8e grad %8.2e step %8.2e mu %8.1e",
                  r.iteration, r.objective, r.stationarity, r.step_norm, inner.regularization());
    inner_log->line(text);
  }

  bool improves(double J) const {
    return std::isfinite(J) &&
           (best_iteration < 0 || J <= lowest + kObjectiveTie * std::abs(lowest));
  }

  /// `checked`: `check` was computed at (x, u) with the current duals (else it is stale).
  void offer(int iteration, double J, const ocp::StateTrajectory& x,
             const ocp::ControlTrajectory& u, const DualCheck& check, bool checked) {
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
};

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
  const Clock::time_point start = Clock::now();
  TronIlqrWorkspace& ws = *workspace_;
  const ocp::Problem& problem = *problem_;
  const int T = problem.horizon();
  const int n = problem.state_dim();
  const int m = problem.control_dim();
  const bool certify = certifies();
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  // The working iterate (u, x) lives in ws.u_previous's sibling buffers of the result; the
  // best iterate is copied into the result at the end. The duals and u0 are copied first, so
  // either may alias the result.
  if (&duals_in != &ws.duals) ws.duals = duals_in;
  ws.u_previous = u0;

  // Result storage (allocates only the first time a result is used).
  if (result.x.rows() != n || result.x.cols() != T + 1) result.x.resize(n, T + 1);
  if (result.u.rows() != m || result.u.cols() != T) result.u.resize(m, T);
  result.history.reserve(static_cast<std::size_t>(options_.max_iterations) + 1);
  result.message.reserve(512);
  result.certificate_note.reserve(128);
  result.history.clear();
  result.solver = "tron";
  result.certificate_note.clear();
  result.problem_size = problem_size(problem);
  result.lower_bound = result.gap = result.stationarity = result.complementarity = kNaN;
  result.max_violation = kNaN;
  result.times = TimeBreakdown{};

  ws.inner.reset_counters();
  ws.inner.reset_regularization();
  ws.best_iteration = -1;
  ws.best_objective = ws.lowest = std::numeric_limits<double>::infinity();
  ocp::ControlTrajectory& u = result.u;
  ocp::StateTrajectory& x = result.x;
  u = ws.u_previous;
  problem.project_controls(u);  // control bounds: start inside the box

  // Row 0: the initial guess (and the bound of the initial duals).
  x.col(0) = problem.x0();
  for (int t = 0; t < T; ++t) problem.dynamics().step(t, x.col(t), u.col(t), x.col(t + 1));
  double J = x.allFinite() ? ws.truth.total(x, u) : std::numeric_limits<double>::infinity();
  result.initial_objective = J;
  core::IterationLog log(options_.verbosity > 0 ? options_.log : nullptr,
                         core::IterationLogColumns{certify, false, false});
  // Verbosity 2: the inner runs print their rows into the same log.
  ws.inner_log = options_.verbosity >= 2 && options_.log != nullptr ? &log : nullptr;
  double best_bound = -std::numeric_limits<double>::infinity();
  bool bound_ever_trivial = false;
  int certificates = 0;
  // The dual checks (stationarity and, when certifying, the bound) at (x, u) with the current
  // duals; keeps the best bound.
  auto evaluate_checks = [&](const ocp::DualWeights& duals, const ocp::StateTrajectory& xs,
                             const ocp::ControlTrajectory& us) {
    const Clock::time_point check_start = Clock::now();
    const DualCheck c = ws.certificate.evaluate(duals, xs, us, certify);
    result.times.certificate_s += seconds_since(check_start);
    if (certify) {
      ++certificates;
      if (c.lower_bound > best_bound) best_bound = c.lower_bound;
      if (!c.strictly_convex) bound_ever_trivial = true;
    }
    return c;
  };
  // Whether the checks at an iterate of objective J_now and complementarity C (of the current
  // duals) can stop the solve; TronIlqrOptions::skip_certificates skips them otherwise. The
  // bound of these duals is at most J_now - C (weak duality: J - LB = C + L(u) - min L), so the
  // gap of the best iterate stays above the tolerance whatever the bound when even that
  // ceiling leaves it above; the stationarity measure is at least C. The margins keep rounding
  // (of C, J and the bound) on the side of computing.
  auto checks_can_stop = [&](double J_now, double C) {
    if (!options_.skip_certificates) return true;
    if (!std::isfinite(J_now)) return false;  // nothing to certify; the solve stops
    if (!std::isfinite(C)) return true;
    const double J_best = ws.improves(J_now) ? J_now : ws.best_objective;
    const double scale = tron_cost_scale(options_, J_best);
    if (certify && options_.gap_tolerance > 0.0) {
      const double ceiling =
          J_now - C * (1.0 - 1e-6) + 1e-9 * std::max(std::abs(J_now), scale);
      if (tron_relative_gap(J_best, std::max(best_bound, ceiling), scale) <=
          options_.gap_tolerance) {
        return true;
      }
    }
    const bool certified = certify && std::isfinite(best_bound);
    return !certified && options_.stationarity_tolerance > 0.0 &&
           C <= options_.stationarity_tolerance * scale * (1.0 + 1e-6);
  };
  // The bound and gap a history row shows: the best bound so far (before the first one: the
  // trivial bound -inf, with the gap not shown).
  auto set_row_bound = [&](core::IterationRecord& row, double objective, double scale) {
    if (!certify) return;
    row.lower_bound = best_bound;
    if (certificates > 0) row.gap = tron_relative_gap(objective, best_bound, scale);
  };

  core::Status status = core::Status::kMaxIterations;
  char reason[240] = {0};
  int outer = 0;
  int inner_total = 0;
  // eta and the tolerances are in units of the cost scale sigma (tron_cost_scale()).
  core::Schedule& schedule = ws.schedule;
  schedule.restart();
  double sigma = tron_cost_scale(options_, J);
  double eta = sigma * schedule.eta();
  double last_gradient = kNaN;
  DualCheck check;

  if (!std::isfinite(J)) {
    status = core::Status::kNumericalError;
    std::snprintf(reason, sizeof(reason), "the rollout of the initial controls is not finite");
  } else {
    core::IterationRecord r0;
    r0.iteration = 0;
    r0.objective = J;
    // Row 0: the initial duals' checks (no stop is tested here, but the bound is kept).
    bool checked0 = certify;
    if (certify && options_.skip_certificates) {
      checked0 = checks_can_stop(J, ws.dual_update.complementarity(x, u, ws.duals));
    }
    if (checked0) check = evaluate_checks(ws.duals, x, u);
    set_row_bound(r0, J, sigma);
    ws.offer(0, J, x, u, check, checked0);
    r0.time_s = seconds_since(start);
    result.history.push_back(r0);
    log.row(r0);
    if (options_.callback && !options_.callback(r0)) {
      status = core::Status::kUserStop;
      std::snprintf(reason, sizeof(reason), "the callback stopped the solve at iteration 0");
    } else {
      for (outer = 1; outer <= options_.max_iterations; ++outer) {
        if (seconds_since(start) >= options_.time_limit_s) {
          status = core::Status::kTimeLimit;
          std::snprintf(reason, sizeof(reason), "time limit %.3g s reached after %d iterations",
                        options_.time_limit_s, outer - 1);
          --outer;
          break;
        }
        ws.u_previous = u;
        // 1. Minimise the smoothed objective, warm-started (Algorithm 2, line 5).
        ws.smoothed.set_eta(eta);
        if (options_.inner.second_order_dynamics) {
          ws.inner.set_second_order_dynamics(outer >= options_.second_order_from_iteration);
        }
        core::Status inner_status = core::Status::kNotRun;
        const int inner_iterations =
            ws.inner_log != nullptr
                ? ws.inner.minimize(u, x, sigma * schedule.inner_tolerance(),
                                    options_.max_inner_iterations, &last_gradient, &inner_status,
                                    ws.inner_row)
                : ws.inner.minimize(u, x, sigma * schedule.inner_tolerance(),
                                    options_.max_inner_iterations,
                                    &last_gradient, &inner_status);
        inner_total += inner_iterations;
        if (inner_status == core::Status::kNumericalError) {
          status = core::Status::kNumericalError;
          std::snprintf(reason, sizeof(reason),
                        "the inner iLQR met non-finite values at outer iteration %d; returning the "
                        "best finite iterate",
                        outer);
          break;
        }
        // 2. Dual update (line 6), with the complementarity of the new duals.
        const Clock::time_point dual_start = Clock::now();
        const double complementarity = ws.dual_update.update(x, u, eta, ws.duals);
        result.times.dual_update_s += seconds_since(dual_start);
        J = ws.truth.total(x, u);
        // 3. Stationarity with the new duals (= the weights at the inner solution) and, on
        //    convex linear problems, the lower bound they certify: when they can stop.
        const bool checked = checks_can_stop(J, complementarity);
        if (checked) {
          check = evaluate_checks(ws.duals, x, u);
        } else {
          check = DualCheck{};
          check.complementarity = complementarity;
        }
        ws.offer(outer, J, x, u, check, checked);
        sigma = tron_cost_scale(options_, ws.best_objective);
        const double stationarity = std::max(check.gradient_norm, check.complementarity);

        core::IterationRecord r;
        r.iteration = outer;
        r.objective = J;
        r.eta = eta;
        r.stationarity = last_gradient;
        r.inner_iterations = inner_iterations;
        r.step_norm = (u - ws.u_previous).cwiseAbs().maxCoeff();
        r.time_s = seconds_since(start);
        set_row_bound(r, ws.best_objective, sigma);
        if (result.history.size() < result.history.capacity()) result.history.push_back(r);
        log.row(r);
        if (!std::isfinite(J)) {
          status = core::Status::kNumericalError;
          std::snprintf(reason, sizeof(reason),
                        "the objective is not finite at iteration %d; returning the best finite "
                        "iterate",
                        outer);
          break;
        }
        if (options_.callback && !options_.callback(r)) {
          status = core::Status::kUserStop;
          std::snprintf(reason, sizeof(reason), "the callback stopped the solve at iteration %d",
                        outer);
          break;
        }
        // A stop needs checks computed at this iteration.
        if (checked && certify && options_.gap_tolerance > 0.0 &&
            r.gap <= options_.gap_tolerance) {
          status = core::Status::kConverged;
          std::snprintf(reason, sizeof(reason),
                        "certified relative gap %.3e <= %.1e (lower bound %.12e)", r.gap,
                        options_.gap_tolerance, best_bound);
          break;
        }
        // With a finite certificate the gap decides; otherwise the stationarity measure does.
        const bool certified = certify && std::isfinite(best_bound);
        if (checked && !certified && options_.stationarity_tolerance > 0.0 &&
            stationarity <= options_.stationarity_tolerance * sigma) {
          status = core::Status::kConverged;
          std::snprintf(reason, sizeof(reason),
                        "stationarity %.3e <= %.1e (gradient %.3e, complementarity %.3e)",
                        stationarity, options_.stationarity_tolerance * sigma,
                        check.gradient_norm, check.complementarity);
          break;
        }
        if (outer == options_.max_iterations) break;
        schedule.advance();
        eta = sigma * schedule.eta();
      }
      if (outer > options_.max_iterations) outer = options_.max_iterations;
    }
  }

  ws.inner_log = nullptr;  // the log lives in this call only

  // The returned (best) iterate always has its own checks: computed now if they were skipped.
  const bool have_best = ws.best_iteration >= 0;
  if (have_best && !ws.best_checked) {
    ws.best_check = evaluate_checks(ws.best_duals, ws.best_x, ws.best_u);
    ws.best_checked = true;
  }
  if (status == core::Status::kMaxIterations && std::isfinite(J)) {
    const DualCheck& c = have_best ? ws.best_check : check;
    std::snprintf(reason, sizeof(reason), "%d outer iterations done; stationarity %.3e, gap %.3e",
                  outer, std::max(c.gradient_norm, c.complementarity),
                  certify ? tron_relative_gap(ws.best_objective, best_bound, sigma) : kNaN);
  }

  // Return the best iterate (the lowest true objective met; the initial guess when nothing
  // improved on it). Without a finite one (the initial rollout overflowed) u0 and its rollout
  // stay, with objective +inf.
  if (have_best && ws.best_iteration != outer) {
    u = ws.best_u;
    x = ws.best_x;
  }
  const DualCheck& final_check = have_best ? ws.best_check : check;
  const IlqrCounters& counters = ws.inner.counters();
  result.status = status;
  result.message.assign(reason);
  if (have_best && ws.best_iteration != outer) {
    char note[96];
    std::snprintf(note, sizeof(note), "; returning iteration %d, the lowest objective",
                  ws.best_iteration);
    result.message.append(note);
  }
  result.iterations = outer;
  result.best_iteration = have_best ? ws.best_iteration : 0;
  result.inner_iterations = inner_total;
  result.line_search_steps = counters.line_search_steps;
  result.rejected_steps = counters.rejected_steps;
  result.certificates = certificates;
  result.times.derivatives_s = counters.times.derivatives_s;
  result.times.backward_pass_s = counters.times.backward_pass_s;
  result.times.line_search_s = counters.times.line_search_s;
  result.objective = have_best ? ws.best_objective : J;
  result.duals = have_best ? ws.best_duals : ws.duals;
  result.final_eta = eta;
  result.cost_scale = sigma;
  result.stationarity = std::max(final_check.gradient_norm, final_check.complementarity);
  result.complementarity = final_check.complementarity;
  if (certify) {
    result.lower_bound = best_bound;
    result.gap = tron_relative_gap(result.objective, best_bound, sigma);
    if (bound_ever_trivial && !std::isfinite(best_bound)) {
      result.certificate_note.assign(
          "no finite bound: the Lagrangian's LQ problem is not strictly convex in u (some Quu "
          "of its Riccati pass is singular); lower_bound = -inf");
    }
  } else if (options_.certify) {
    result.certificate_note.assign(
        problem.is_convex_linear()
            ? "not certified: control bounds with an infinite side (the box bound needs every "
              "u_min, u_max finite)"
            : "not certified: the problem is not convex linear (linear dynamics, convex quadratic "
              "smooth parts, affine pieces)");
  }
  result.setup_time_s = ws.setup_time_s;
  result.time_s = seconds_since(start);
}

}  // namespace tron::solvers
