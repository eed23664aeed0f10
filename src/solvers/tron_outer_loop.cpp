// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// TRON-iLQR's outer loop (paper Algorithm 2) as named steps: row 0 at the initial guess; then
// per outer iteration the warm-started inner iLQR on the smoothed objective (line 5), the dual
// update theta <- softmax(log theta + g / eta) (line 6), the dual checks (stationarity and, on
// convex linear problems, the certified bound) where they can stop the solve, the stop tests
// and the schedule's next eta; finally the best iterate with its own checks.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "tron_ilqr_workspace.hpp"

namespace tron::solvers {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfinity = std::numeric_limits<double>::infinity();

class OuterLoop {
 public:
  OuterLoop(const ocp::Problem& problem, const TronIlqrOptions& options, bool certify,
            TronIlqrWorkspace& ws, TrajectoryResult& result)
      : problem_(problem),
        options_(options),
        certify_(certify),
        ws_(ws),
        result_(result),
        u_(result.u),
        x_(result.x),
        start_(Clock::now()),
        log_(options.verbosity > 0 ? options.log : nullptr,
             core::IterationLogColumns{certify, false, false}) {}

  void run(const ocp::ControlTrajectory& u0) {
    prepare(u0);
    if (initial_row()) {
      for (outer_ = 1; outer_ <= options_.max_iterations; ++outer_) {
        if (!iterate()) break;
      }
      if (outer_ > options_.max_iterations) outer_ = options_.max_iterations;
    }
    ws_.inner_log = nullptr;  // the log lives in this call only
    finish();
  }

 private:
  // Result storage (allocates only the first time a result is used), counters, the start.
  void prepare(const ocp::ControlTrajectory& u0) {
    const int T = problem_.horizon();
    const int n = problem_.state_dim();
    const int m = problem_.control_dim();
    ws_.u_previous = u0;  // u0 may alias the result
    if (x_.rows() != n || x_.cols() != T + 1) x_.resize(n, T + 1);
    if (u_.rows() != m || u_.cols() != T) u_.resize(m, T);
    result_.history.reserve(static_cast<std::size_t>(options_.max_iterations) + 1);
    result_.message.reserve(512);
    result_.certificate_note.reserve(128);
    result_.history.clear();
    result_.solver = "tron";
    result_.certificate_note.clear();
    result_.problem_size = problem_size(problem_);
    result_.lower_bound = result_.gap = result_.stationarity = result_.complementarity = kNaN;
    result_.max_violation = kNaN;
    result_.times = TimeBreakdown{};
    ws_.inner.reset_counters();
    ws_.inner.reset_regularization();
    ws_.reset_best();
    u_ = ws_.u_previous;
    problem_.project_controls(u_);  // control bounds: start inside the box
    x_.col(0) = problem_.x0();
    for (int t = 0; t < T; ++t) problem_.dynamics().step(t, x_.col(t), u_.col(t), x_.col(t + 1));
    J_ = x_.allFinite() ? ws_.truth.total(x_, u_) : kInfinity;
    result_.initial_objective = J_;
    // Verbosity 2: the inner runs print their rows into the same log.
    ws_.inner_log = options_.verbosity >= 2 && options_.log != nullptr ? &log_ : nullptr;
    ws_.schedule.restart();
    sigma_ = tron_cost_scale(options_, J_);
    eta_ = sigma_ * ws_.schedule.eta();
  }

  // Row 0: the initial guess and the bound of the initial duals. False: the solve ends here.
  bool initial_row() {
    if (!std::isfinite(J_)) {
      stop(core::Status::kNumericalError, "the rollout of the initial controls is not finite");
      return false;
    }
    core::IterationRecord r0;
    r0.iteration = 0;
    r0.objective = J_;
    // No stop is tested here, but the bound is kept.
    bool checked = certify_;
    if (certify_ && options_.skip_certificates) {
      checked = checks_can_stop(J_, ws_.dual_update.complementarity(x_, u_, ws_.duals));
    }
    if (checked) check_ = evaluate_checks(ws_.duals, x_, u_);
    set_row_bound(r0, J_, checked);
    ws_.offer(0, J_, x_, u_, check_, checked);
    r0.time_s = seconds_since(start_);
    result_.history.push_back(r0);
    log_.row(r0);
    if (options_.callback && !options_.callback(r0)) {
      stop(core::Status::kUserStop, "the callback stopped the solve at iteration 0");
      return false;
    }
    return true;
  }

  // Outer iteration outer_. False: the solve ends (status_ and reason_ set, or the budget).
  bool iterate() {
    if (seconds_since(start_) >= options_.time_limit_s) {
      stop(core::Status::kTimeLimit, "time limit %.3g s reached after %d iterations",
           options_.time_limit_s, outer_ - 1);
      --outer_;
      return false;
    }
    ws_.u_previous = u_;
    if (!minimize_smoothed()) return false;
    const double complementarity = update_duals();
    J_ = ws_.truth.total(x_, u_);
    // Stationarity with the new duals (= the weights at the inner solution) and, on convex
    // linear problems, the lower bound they certify: when they can stop.
    const bool checked = checks_can_stop(J_, complementarity);
    if (checked) {
      check_ = evaluate_checks(ws_.duals, x_, u_);
    } else {
      check_ = DualCheck{};
      check_.complementarity = complementarity;
    }
    ws_.offer(outer_, J_, x_, u_, check_, checked);
    sigma_ = tron_cost_scale(options_, ws_.best_objective);
    const core::IterationRecord r = record(checked);
    if (!std::isfinite(J_)) {
      stop(core::Status::kNumericalError,
           "the objective is not finite at iteration %d; returning the best finite iterate",
           outer_);
      return false;
    }
    if (options_.callback && !options_.callback(r)) {
      stop(core::Status::kUserStop, "the callback stopped the solve at iteration %d", outer_);
      return false;
    }
    if (checked && converged(r)) return false;
    if (outer_ == options_.max_iterations) return false;
    ws_.schedule.advance();
    eta_ = sigma_ * ws_.schedule.eta();
    return true;
  }

  // Algorithm 2, line 5: the smoothed objective minimised by iLQR, warm-started at u_. False on
  // non-finite values.
  bool minimize_smoothed() {
    ws_.smoothed.set_eta(eta_);
    if (options_.inner.second_order_dynamics) {
      ws_.inner.set_second_order_dynamics(outer_ >= options_.second_order_from_iteration);
    }
    const double tolerance = sigma_ * ws_.schedule.inner_tolerance();
    core::Status inner_status = core::Status::kNotRun;
    inner_iterations_ =
        ws_.inner_log != nullptr
            ? ws_.inner.minimize(u_, x_, tolerance, options_.max_inner_iterations, &last_gradient_,
                                 &inner_status, ws_.inner_row)
            : ws_.inner.minimize(u_, x_, tolerance, options_.max_inner_iterations, &last_gradient_,
                                 &inner_status);
    inner_total_ += inner_iterations_;
    if (inner_status == core::Status::kNumericalError) {
      stop(core::Status::kNumericalError,
           "the inner iLQR met non-finite values at outer iteration %d; returning the best "
           "finite iterate",
           outer_);
      return false;
    }
    return true;
  }

  // Algorithm 2, line 6; returns the complementarity of the new duals.
  double update_duals() {
    const Clock::time_point dual_start = Clock::now();
    const double complementarity = ws_.dual_update.update(x_, u_, eta_, ws_.duals);
    result_.times.dual_update_s += seconds_since(dual_start);
    return complementarity;
  }

  // The history row and log line of outer iteration outer_.
  core::IterationRecord record(bool checked) {
    core::IterationRecord r;
    r.iteration = outer_;
    r.objective = J_;
    r.eta = eta_;
    r.stationarity = last_gradient_;
    r.inner_iterations = inner_iterations_;
    r.step_norm = (u_ - ws_.u_previous).cwiseAbs().maxCoeff();
    r.time_s = seconds_since(start_);
    set_row_bound(r, ws_.best_objective, checked);
    if (result_.history.size() < result_.history.capacity()) result_.history.push_back(r);
    log_.row(r);
    return r;
  }

  // The stop tests on checks computed at this iteration: the certified gap where a finite
  // certificate exists, else the stationarity measure.
  bool converged(const core::IterationRecord& r) {
    if (certify_ && options_.gap_tolerance > 0.0 && r.gap <= options_.gap_tolerance) {
      stop(core::Status::kConverged, "certified relative gap %.3e <= %.1e (lower bound %.12e)",
           r.gap, options_.gap_tolerance, best_bound_);
      return true;
    }
    const bool certified = certify_ && std::isfinite(best_bound_);
    const double stationarity = std::max(check_.gradient_norm, check_.complementarity);
    if (!certified && options_.stationarity_tolerance > 0.0 &&
        stationarity <= options_.stationarity_tolerance * sigma_) {
      stop(core::Status::kConverged,
           "stationarity %.3e <= %.1e (gradient %.3e, complementarity %.3e)", stationarity,
           options_.stationarity_tolerance * sigma_, check_.gradient_norm,
           check_.complementarity);
      return true;
    }
    return false;
  }

  // The dual checks (stationarity and, when certifying, the bound) at (x, u) with `duals`;
  // keeps the best bound.
  DualCheck evaluate_checks(const ocp::DualWeights& duals, const ocp::StateTrajectory& x,
                            const ocp::ControlTrajectory& u) {
    const Clock::time_point check_start = Clock::now();
    const DualCheck c = ws_.certificate.evaluate(duals, x, u, certify_);
    result_.times.certificate_s += seconds_since(check_start);
    if (certify_) {
      ++certificates_;
      if (c.lower_bound > best_bound_) best_bound_ = c.lower_bound;
      if (!c.strictly_convex) bound_ever_trivial_ = true;
    }
    return c;
  }

  // Whether the checks at an iterate of objective J_now and complementarity C (of the current
  // duals) can stop the solve; TronIlqrOptions::skip_certificates skips them otherwise. The
  // bound of these duals is at most J_now - C (weak duality: J - LB = C + L(u) - min L), so the
  // gap of the best iterate stays above the tolerance whatever the bound when even that
  // ceiling leaves it above; the stationarity measure is at least C. The margins keep rounding
  // (of C, J and the bound) on the side of computing.
  bool checks_can_stop(double J_now, double C) const {
    if (!options_.skip_certificates) return true;
    if (!std::isfinite(J_now)) return false;  // nothing to certify; the solve stops
    if (!std::isfinite(C)) return true;
    const double J_best = ws_.improves(J_now) ? J_now : ws_.best_objective;
    const double scale = tron_cost_scale(options_, J_best);
    if (certify_ && options_.gap_tolerance > 0.0) {
      const double ceiling = J_now - C * (1.0 - 1e-6) + 1e-9 * std::max(std::abs(J_now), scale);
      if (tron_relative_gap(J_best, std::max(best_bound_, ceiling), scale) <=
          options_.gap_tolerance) {
        return true;
      }
    }
    const bool certified = certify_ && std::isfinite(best_bound_);
    return !certified && options_.stationarity_tolerance > 0.0 &&
           C <= options_.stationarity_tolerance * scale * (1.0 + 1e-6);
  }

  // The bound a history row shows is the best so far; its gap is shown only on rows whose
  // checks were computed (the current certificate), never a stale one.
  void set_row_bound(core::IterationRecord& row, double objective, bool checked) const {
    if (!certify_) return;
    row.lower_bound = best_bound_;
    if (checked && certificates_ > 0) {
      row.gap = tron_relative_gap(objective, best_bound_, sigma_);
    }
  }

  template <typename... Args>
  void stop(core::Status status, const char* format, Args... args) {
    status_ = status;
    std::snprintf(reason_, sizeof(reason_), format, args...);
  }
  void stop(core::Status status, const char* text) {
    status_ = status;
    std::snprintf(reason_, sizeof(reason_), "%s", text);
  }

  // The best iterate with its own checks, the counters and the message.
  void finish() {
    const bool have_best = ws_.best_iteration >= 0;
    if (have_best && !ws_.best_checked) {
      ws_.best_check = evaluate_checks(ws_.best_duals, ws_.best_x, ws_.best_u);
      ws_.best_checked = true;
    }
    if (status_ == core::Status::kMaxIterations && std::isfinite(J_)) {
      const DualCheck& c = have_best ? ws_.best_check : check_;
      stop(core::Status::kMaxIterations, "%d outer iterations done; stationarity %.3e, gap %.3e",
           outer_, std::max(c.gradient_norm, c.complementarity),
           certify_ ? tron_relative_gap(ws_.best_objective, best_bound_, sigma_) : kNaN);
    }
    // The best iterate (the lowest true objective met; the initial guess when nothing improved
    // on it). Without a finite one (the initial rollout overflowed) u0 and its rollout stay,
    // with objective +inf.
    if (have_best && ws_.best_iteration != outer_) {
      u_ = ws_.best_u;
      x_ = ws_.best_x;
    }
    result_.status = status_;
    result_.message.assign(reason_);
    if (have_best && ws_.best_iteration != outer_) {
      char note[96];
      std::snprintf(note, sizeof(note), "; returning iteration %d, the lowest objective",
                    ws_.best_iteration);
      result_.message.append(note);
    }
    copy_counters(have_best);
    set_certificate(have_best);
    result_.setup_time_s = ws_.setup_time_s;
    result_.time_s = seconds_since(start_);
  }

  void copy_counters(bool have_best) {
    const IlqrCounters& counters = ws_.inner.counters();
    result_.iterations = outer_;
    result_.best_iteration = have_best ? ws_.best_iteration : 0;
    result_.inner_iterations = inner_total_;
    result_.line_search_steps = counters.line_search_steps;
    result_.rejected_steps = counters.rejected_steps;
    result_.certificates = certificates_;
    result_.times.derivatives_s = counters.times.derivatives_s;
    result_.times.backward_pass_s = counters.times.backward_pass_s;
    result_.times.line_search_s = counters.times.line_search_s;
    result_.objective = have_best ? ws_.best_objective : J_;
    result_.duals = have_best ? ws_.best_duals : ws_.duals;
    result_.final_eta = eta_;
    result_.cost_scale = sigma_;
  }

  void set_certificate(bool have_best) {
    const DualCheck& final_check = have_best ? ws_.best_check : check_;
    result_.stationarity = std::max(final_check.gradient_norm, final_check.complementarity);
    result_.complementarity = final_check.complementarity;
    if (certify_) {
      result_.lower_bound = best_bound_;
      result_.gap = tron_relative_gap(result_.objective, best_bound_, sigma_);
      if (bound_ever_trivial_ && !std::isfinite(best_bound_)) {
        result_.certificate_note.assign(
            "no finite bound: the Lagrangian's LQ problem is not strictly convex in u (some Quu "
            "of its Riccati pass is singular); lower_bound = -inf");
      }
    } else if (options_.certify) {
      result_.certificate_note.assign(
          problem_.is_convex_linear()
              ? "not certified: control bounds with an infinite side (the box bound needs every "
                "u_min, u_max finite)"
              : "not certified: the problem is not convex linear (linear dynamics, convex "
                "quadratic smooth parts, affine pieces)");
    }
  }

  const ocp::Problem& problem_;
  const TronIlqrOptions& options_;
  const bool certify_;
  TronIlqrWorkspace& ws_;
  TrajectoryResult& result_;
  ocp::ControlTrajectory& u_;  // the working iterate lives in the result
  ocp::StateTrajectory& x_;
  const Clock::time_point start_;
  core::IterationLog log_;
  core::Status status_ = core::Status::kMaxIterations;
  char reason_[240] = {0};
  int outer_ = 0;
  int inner_iterations_ = 0;
  int inner_total_ = 0;
  int certificates_ = 0;
  double J_ = kInfinity;
  double sigma_ = 1.0;  // the cost scale (tron_cost_scale())
  double eta_ = kNaN;
  double last_gradient_ = kNaN;
  double best_bound_ = -kInfinity;
  bool bound_ever_trivial_ = false;
  DualCheck check_;
};

}  // namespace

void run_tron_outer_loop(const ocp::Problem& problem, const TronIlqrOptions& options,
                         bool certify, TronIlqrWorkspace& ws, const ocp::ControlTrajectory& u0,
                         TrajectoryResult& result) {
  OuterLoop(problem, options, certify, ws, result).run(u0);
}

}  // namespace tron::solvers
