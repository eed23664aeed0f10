// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The augmented Lagrangian outer loop. The augmented terms enter as the smooth part of a copy
// of the problem (AugmentedCost below: the original smooth part plus the terms, reading the
// multipliers and penalty from the workspace), so every inner solver runs unchanged on it:
// TRON's smoothed objective (SmoothedObjective over the copy, duals updated here), iLQR on
// the active pieces, or ADMM. The true objective is always that of the original problem.
#include "tron/solvers/augmented_lagrangian.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "dual_update.hpp"
#include "ilqr_workspace.hpp"
#include "option_rules.hpp"
#include "tron/core/iteration_log.hpp"
#include "tron/solvers/active_piece_objective.hpp"
#include "tron/solvers/smoothed_objective.hpp"

namespace tron::solvers {

std::string validate_ilqr_options(const IlqrOptions& o, const std::string& prefix);

std::string AugmentedLagrangianOptions::validate() const {
  detail::OptionRules rules("AugmentedLagrangianOptions::");
  rules.require(max_iterations >= 1, "max_iterations", max_iterations, "must be >= 1");
  rules.require(std::isfinite(constraint_tolerance) && constraint_tolerance > 0.0,
                "constraint_tolerance", constraint_tolerance, "must be finite and > 0");
  rules.require(detail::finite_nonnegative(stationarity_tolerance), "stationarity_tolerance",
                stationarity_tolerance, "must be finite and >= 0");
  rules.require(std::isfinite(penalty_initial) && penalty_initial > 0.0, "penalty_initial",
                penalty_initial, "must be finite and > 0");
  rules.require(std::isfinite(penalty_increase) && penalty_increase > 1.0, "penalty_increase",
                penalty_increase, "must be finite and > 1");
  rules.require(std::isfinite(penalty_max) && penalty_max >= penalty_initial, "penalty_max",
                penalty_max, "must be finite and >= penalty_initial");
  rules.require(violation_decrease > 0.0 && violation_decrease <= 1.0, "violation_decrease",
                violation_decrease, "must lie in (0, 1]");
  rules.require(infeasible_patience >= 1, "infeasible_patience", infeasible_patience,
                "must be >= 1");
  rules.append(schedule.validate("AugmentedLagrangianOptions::schedule."));
  detail::require_initial_theta(rules, initial_theta);
  rules.require(max_inner_iterations >= 1, "max_inner_iterations", max_inner_iterations,
                "must be >= 1");
  rules.require(time_limit_s > 0.0, "time_limit_s", time_limit_s, "must be > 0");
  rules.require(verbosity >= 0, "verbosity", verbosity, "must be >= 0");
  rules.append(validate_ilqr_options(inner, "AugmentedLagrangianOptions::inner."));
  if (method == AugmentedLagrangianInner::kAdmm) {
    std::string admm_lines = admm.validate();
    if (!admm_lines.empty()) rules.append("AugmentedLagrangianOptions::admm: " + admm_lines);
  }
  return rules.lines();
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// What the augmented terms read: multipliers, penalty and scratch (owned by the workspace).
struct AugmentedState {
  const ocp::Constraints* constraints = nullptr;
  int horizon = 0;
  ocp::ConstraintValues multipliers;
  double penalty = 1.0;
  bool hessians = false;
  Eigen::VectorXd c, w;    // max_dim
  Eigen::MatrixXd cx, cu;  // max_dim x n, max_dim x m
};

// The smooth part of the augmented copy: the original smooth part (may be null) plus
// sum over applicable constraints and rows of the augmented terms at step t.
class AugmentedCost final : public ocp::SmoothCost {
 public:
  AugmentedCost(const ocp::SmoothCost* base, AugmentedState* state)
      : base_(base != nullptr ? base->clone() : nullptr), state_(state) {}
  AugmentedCost(const AugmentedCost& o)
      : ocp::SmoothCost(o), base_(o.base_ ? o.base_->clone() : nullptr), state_(o.state_) {}

  double value(int t,
               const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& u) const override {
    double total = base_ ? base_->value(t, x, u) : 0.0;
    AugmentedState& s = *state_;
    const ocp::Constraints& cs = *s.constraints;
    const double mu = s.penalty;
    for (int i = 0; i < cs.num_at(t, s.horizon); ++i) {
      if (!cs.applies(t, s.horizon, i)) continue;
      const ocp::Constraint& con = cs.at(t, s.horizon, i);
      auto c = s.c.head(con.dim());
      con.values(t, x, u, c);
      const auto lambda = s.multipliers.at(t, i);
      if (con.kind() == ocp::ConstraintKind::kEquality) {
        total += lambda.dot(c) + 0.5 * mu * c.squaredNorm();
      } else {
        for (Eigen::Index r = 0; r < c.size(); ++r) {
          const double shifted = std::max(0.0, lambda[r] + mu * c[r]);
          total += (shifted * shifted - lambda[r] * lambda[r]) / (2.0 * mu);
        }
      }
    }
    return total;
  }

  double add_derivatives(int t,
                         const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& u,
                         Eigen::Ref<Eigen::VectorXd> lx,
                         Eigen::Ref<Eigen::VectorXd> lu,
                         Eigen::Ref<Eigen::MatrixXd> lxx,
                         Eigen::Ref<Eigen::MatrixXd> lux,
                         Eigen::Ref<Eigen::MatrixXd> luu) const override {
    double total = base_ ? base_->add_derivatives(t, x, u, lx, lu, lxx, lux, luu) : 0.0;
    AugmentedState& s = *state_;
    const ocp::Constraints& cs = *s.constraints;
    const double mu = s.penalty;
    const Eigen::Index n = x.size();
    const Eigen::Index m = u.size();
    for (int i = 0; i < cs.num_at(t, s.horizon); ++i) {
      if (!cs.applies(t, s.horizon, i)) continue;
      const ocp::Constraint& con = cs.at(t, s.horizon, i);
      const int p = con.dim();
      auto c = s.c.head(p);
      auto w = s.w.head(p);
      auto cx = s.cx.topLeftCorner(p, n);
      auto cu = s.cu.topLeftCorner(p, m);
      con.jacobians(t, x, u, c, cx, cu);
      const auto lambda = s.multipliers.at(t, i);
      const bool equality = con.kind() == ocp::ConstraintKind::kEquality;
      for (int r = 0; r < p; ++r) {
        double weight;  // the multiplier estimate lambda + mu c (clipped at 0 for c <= 0)
        if (equality) {
          weight = lambda[r] + mu * c[r];
          total += lambda[r] * c[r] + 0.5 * mu * c[r] * c[r];
        } else {
          const double shifted = lambda[r] + mu * c[r];
          weight = std::max(0.0, shifted);
          total += (weight * weight - lambda[r] * lambda[r]) / (2.0 * mu);
          if (shifted <= 0.0) {
            w[r] = 0.0;
            continue;
          }
        }
        w[r] = weight;
        lx.noalias() += weight * cx.row(r).transpose();
        lxx.noalias() += mu * cx.row(r).transpose() * cx.row(r);
        if (m > 0) {
          lu.noalias() += weight * cu.row(r).transpose();
          lux.noalias() += mu * cu.row(r).transpose() * cx.row(r);
          luu.noalias() += mu * cu.row(r).transpose() * cu.row(r);
        }
      }
      if (s.hessians && !con.is_affine()) con.add_weighted_hessians(t, x, u, w, lxx, lux, luu);
    }
    return total;
  }

  std::unique_ptr<ocp::SmoothCost> clone() const override {
    return std::make_unique<AugmentedCost>(*this);
  }

 private:
  std::unique_ptr<ocp::SmoothCost> base_;
  AugmentedState* state_;
};

ocp::Cost augmented_cost(const ocp::Cost& cost, AugmentedState* state) {
  ocp::Cost out;
  out.set_smooth(std::make_unique<AugmentedCost>(cost.smooth(), state));
  for (int i = 0; i < cost.num_max_terms(); ++i) out.add_max_term(cost.max_term(i).clone());
  return out;
}

ocp::Problem augmented_problem(const ocp::Problem& problem, AugmentedState* state) {
  ocp::Problem copy(problem.horizon(), problem.x0(), problem.dynamics().clone(),
                    augmented_cost(problem.stage_cost(), state),
                    augmented_cost(problem.terminal_cost(), state));
  // The inner solvers keep the control bounds in their backward pass.
  if (problem.has_control_bounds()) {
    copy.set_control_bounds(problem.control_min(), problem.control_max());
  }
  return copy;
}

IlqrOptions inner_ilqr_options(const AugmentedLagrangianOptions& options) {
  IlqrOptions inner = options.inner;
  inner.log = nullptr;
  inner.callback = nullptr;
  inner.max_iterations = options.max_inner_iterations;
  inner.time_limit_s = options.time_limit_s;
  return inner;
}

AdmmOptions inner_admm_options(const AugmentedLagrangianOptions& options) {
  AdmmOptions admm = options.admm;
  admm.log = nullptr;
  admm.callback = nullptr;
  admm.time_limit_s = std::min(admm.time_limit_s, options.time_limit_s);
  return admm;
}

const char* solver_name(AugmentedLagrangianInner method) {
  switch (method) {
    case AugmentedLagrangianInner::kTron: return "tron-al";
    case AugmentedLagrangianInner::kIlqr: return "ilqr-al";
    case AugmentedLagrangianInner::kAdmm: return "admm-al";
  }
  return "al";
}

}  // namespace

class AugmentedLagrangianWorkspace {
 public:
  AugmentedLagrangianWorkspace(const ocp::Problem& problem,
                               const ocp::Constraints& constraints,
                               const AugmentedLagrangianOptions& options)
      : state(make_state(problem, constraints)),
        augmented(augmented_problem(problem, state.get())),
        initial_duals(augmented),
        duals(augmented),
        smoothed(augmented, duals, options.schedule.eta_initial),
        dual_update(augmented, smoothed.term_table()),
        truth(problem),
        values(constraints, problem.horizon()),
        best_u(problem.control_dim(), problem.horizon()),
        best_x(problem.state_dim(), problem.horizon() + 1),
        u_previous(problem.control_dim(), problem.horizon()) {
    if (options.initial_theta.size() > 0) {
      try {
        initial_duals.set_all(options.initial_theta);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(
            std::string("AugmentedLagrangianOptions::initial_theta: does not fit the problem's "
                        "max-terms (") + e.what() + ")");
      }
    }
    switch (options.method) {
      case AugmentedLagrangianInner::kTron:
        inner = std::make_unique<Ilqr>(augmented, smoothed, inner_ilqr_options(options));
        break;
      case AugmentedLagrangianInner::kIlqr:
        inner = std::make_unique<Ilqr>(augmented, inner_ilqr_options(options));
        break;
      case AugmentedLagrangianInner::kAdmm:
        admm = std::make_unique<Admm>(augmented, inner_admm_options(options));
        admm_result.history.reserve(static_cast<std::size_t>(options.admm.max_iterations) + 1);
        break;
    }
  }

  static std::unique_ptr<AugmentedState> make_state(const ocp::Problem& problem,
                                                    const ocp::Constraints& constraints) {
    auto s = std::make_unique<AugmentedState>();
    s->constraints = &constraints;
    s->horizon = problem.horizon();
    s->multipliers = ocp::ConstraintValues(constraints, problem.horizon());
    const int p = std::max(1, constraints.max_dim());
    s->c.resize(p);
    s->w.resize(p);
    s->cx.resize(p, problem.state_dim());
    s->cu.resize(p, problem.control_dim());
    return s;
  }

  std::unique_ptr<AugmentedState> state;
  ocp::Problem augmented;
  ocp::DualWeights initial_duals;
  ocp::DualWeights duals;
  SmoothedObjective smoothed;
  detail::DualUpdate dual_update;
  ActivePieceObjective truth;
  std::unique_ptr<Ilqr> inner;
  std::unique_ptr<Admm> admm;
  TrajectoryResult admm_result;
  ocp::ConstraintValues values;
  ocp::ControlTrajectory best_u;
  ocp::StateTrajectory best_x;
  ocp::ControlTrajectory u_previous;
  double setup_time_s = 0.0;
};

AugmentedLagrangian::AugmentedLagrangian(const ocp::Problem& problem,
                                         const ocp::Constraints& constraints,
                                         Options options)
    : problem_(&problem), constraints_(&constraints), options_(std::move(options)) {
  const Clock::time_point start = Clock::now();
  const std::string errors = options_.validate();
  if (!errors.empty()) throw std::invalid_argument(errors);
  const std::string constraint_errors = constraints.validate(problem);
  if (!constraint_errors.empty()) {
    throw std::invalid_argument("AugmentedLagrangian: constraints do not fit the problem: " +
                                constraint_errors);
  }
  workspace_ = std::make_unique<AugmentedLagrangianWorkspace>(problem, constraints, options_);
  workspace_->setup_time_s = seconds_since(start);
}

AugmentedLagrangian::~AugmentedLagrangian() = default;
AugmentedLagrangian::AugmentedLagrangian(AugmentedLagrangian&&) noexcept = default;
AugmentedLagrangian& AugmentedLagrangian::operator=(AugmentedLagrangian&&) noexcept = default;

const ocp::ConstraintValues& AugmentedLagrangian::multipliers() const {
  return workspace_->state->multipliers;
}
const ocp::ConstraintValues& AugmentedLagrangian::constraint_values() const {
  return workspace_->values;
}
double AugmentedLagrangian::penalty() const { return workspace_->state->penalty; }

namespace {

// Constraint values at (x, u) into `values`; returns the maximum violation (+inf if not finite).
double evaluate_constraints(const ocp::Constraints& cs,
                            const ocp::StateTrajectory& x,
                            const ocp::ControlTrajectory& u,
                            ocp::ConstraintValues& values) {
  const int T = static_cast<int>(u.cols());
  double worst = 0.0;
  for (int t = 0; t <= T; ++t) {
    for (int i = 0; i < cs.num_at(t, T); ++i) {
      auto c = values.at(t, i);
      if (!cs.applies(t, T, i)) {
        c.setZero();
        continue;
      }
      const ocp::Constraint& con = cs.at(t, T, i);
      if (t < T) {
        con.values(t, x.col(t), u.col(t), c);
      } else {
        con.values(t, x.col(t), u.col(0).head(0), c);
      }
      if (!c.allFinite()) return std::numeric_limits<double>::infinity();
      const double v = con.kind() == ocp::ConstraintKind::kEquality
                           ? c.cwiseAbs().maxCoeff()
                           : std::max(0.0, c.maxCoeff());
      worst = std::max(worst, v);
    }
  }
  return worst;
}

// lambda <- max(0, lambda + mu c), nu <- nu + mu h; returns max |lambda c| after the update
// (the complementarity of the inequalities; equalities contribute nothing).
double update_multipliers(const ocp::Constraints& cs,
                          const ocp::ConstraintValues& values,
                          double mu,
                          ocp::ConstraintValues& multipliers) {
  const int T = values.horizon();
  double complementarity = 0.0;
  for (int t = 0; t <= T; ++t) {
    for (int i = 0; i < cs.num_at(t, T); ++i) {
      if (!cs.applies(t, T, i)) continue;
      auto lambda = multipliers.at(t, i);
      const auto c = values.at(t, i);
      if (cs.at(t, T, i).kind() == ocp::ConstraintKind::kEquality) {
        lambda.noalias() += mu * c;
      } else {
        for (Eigen::Index r = 0; r < c.size(); ++r) {
          lambda[r] = std::max(0.0, lambda[r] + mu * c[r]);
          complementarity = std::max(complementarity, std::abs(lambda[r] * c[r]));
        }
      }
    }
  }
  return complementarity;
}

}  // namespace

TrajectoryResult AugmentedLagrangian::solve(const ocp::ControlTrajectory& u0) {
  problem_->check_controls(u0);
  const Clock::time_point start = Clock::now();
  AugmentedLagrangianWorkspace& ws = *workspace_;
  AugmentedState& state = *ws.state;
  const ocp::Problem& problem = *problem_;
  const ocp::Constraints& cs = *constraints_;
  const Options& o = options_;
  const int T = problem.horizon();
  const bool tron = o.method == AugmentedLagrangianInner::kTron;

  TrajectoryResult result;
  result.solver = solver_name(o.method);
  result.problem_size = problem_size(problem);
  result.history.reserve(static_cast<std::size_t>(o.max_iterations) + 1);
  result.u = u0;
  ocp::ControlTrajectory& u = result.u;
  ocp::StateTrajectory& x = result.x;
  x.resize(problem.state_dim(), T + 1);

  state.multipliers.flat().setZero();
  state.penalty = o.penalty_initial;
  state.hessians = o.constraint_hessians;
  ws.duals = ws.initial_duals;
  if (ws.inner) {
    ws.inner->reset_counters();
    ws.inner->reset_regularization();
  }

  core::IterationLog log(o.verbosity > 0 ? o.log : nullptr,
                         core::IterationLogColumns{false, true, true});
  core::Status status = core::Status::kMaxIterations;
  char reason[320] = {0};
  int outer = 0;
  int inner_total = 0;
  int line_search_steps = 0, rejected_steps = 0;
  core::Schedule schedule(o.schedule);
  double stationarity = kNaN;
  double theta_complementarity = 0.0;
  double constraint_complementarity = 0.0;

  const bool rolled = problem.rollout(u, x);
  double J = rolled ? ws.truth.total(x, u) : std::numeric_limits<double>::infinity();
  double violation = rolled ? evaluate_constraints(cs, x, u, ws.values)
                            : std::numeric_limits<double>::infinity();
  result.initial_objective = J;
  // The least violating iterate is what kInfeasible and kNumericalError return.
  double best_violation = violation;
  ws.best_u = u;
  ws.best_x = x;
  double stall_reference = violation;
  int stalled = 0;

  if (!std::isfinite(J) || !std::isfinite(violation)) {
    status = core::Status::kNumericalError;
    std::snprintf(reason, sizeof(reason), "the rollout of the initial controls is not finite");
  } else {
    core::IterationRecord r0;
    r0.objective = J;
    r0.max_violation = violation;
    r0.time_s = seconds_since(start);
    result.history.push_back(r0);
    log.row(r0);
    if (o.callback && !o.callback(r0)) {
      status = core::Status::kUserStop;
      std::snprintf(reason, sizeof(reason), "the callback stopped the solve at iteration 0");
    }
    for (outer = 1; status == core::Status::kMaxIterations && outer <= o.max_iterations;
         ++outer) {
      if (seconds_since(start) >= o.time_limit_s) {
        status = core::Status::kTimeLimit;
        std::snprintf(reason, sizeof(reason),
                      "time limit %.3g s reached after %d iterations; max violation %.3e (%s)",
                      o.time_limit_s, outer - 1, violation,
                      violation <= o.constraint_tolerance ? "constraints met"
                                                          : "constraints NOT met");
        --outer;
        break;
      }
      ws.u_previous = u;
      // 1. Minimise the augmented objective, warm-started.
      core::Status inner_status = core::Status::kNotRun;
      double inner_gradient = kNaN;
      int inner_iterations = 0;
      if (ws.admm) {
        ws.admm_result = ws.admm->solve(u);
        u = ws.admm_result.u;
        x = ws.admm_result.x;
        inner_status = ws.admm_result.status;
        inner_gradient = ws.admm_result.stationarity;
        inner_iterations = ws.admm_result.inner_iterations;
        line_search_steps += ws.admm_result.line_search_steps;
        rejected_steps += ws.admm_result.rejected_steps;
      } else {
        if (tron) ws.smoothed.set_eta(schedule.eta());
        inner_iterations = ws.inner->minimize(u, x, schedule.inner_tolerance(),
                                              o.max_inner_iterations, &inner_gradient,
                                              &inner_status);
      }
      inner_total += inner_iterations;
      if (inner_status == core::Status::kNumericalError || !x.allFinite()) {
        status = core::Status::kNumericalError;
        std::snprintf(reason, sizeof(reason),
                      "the inner solver met non-finite values at outer iteration %d; returning "
                      "the least violating iterate",
                      outer);
        u = ws.best_u;
        x = ws.best_x;
        break;
      }
      // 2. TRON's dual update theta <- softmax(log theta + g / eta), and its complementarity.
      const Clock::time_point dual_start = Clock::now();
      if (tron) theta_complementarity = ws.dual_update.update(x, u, schedule.eta(), ws.duals);
      // 3. Multipliers and penalty.
      const double previous_violation = violation;
      violation = evaluate_constraints(cs, x, u, ws.values);
      constraint_complementarity = update_multipliers(cs, ws.values, state.penalty,
                                                      state.multipliers);
      if (violation > o.constraint_tolerance &&
          violation > o.violation_decrease * previous_violation) {
        state.penalty = std::min(o.penalty_max, state.penalty * o.penalty_increase);
      }
      result.times.dual_update_s += seconds_since(dual_start);
      J = ws.truth.total(x, u);
      // TRON: the non-smooth stationarity of the Lagrangian (the inner gradient is that of the
      // Lagrangian with the updated multipliers) and both complementarities. iLQR / ADMM: the
      // inner solver's own test decides, with the constraints' complementarity.
      const double measure =
          tron ? std::max({inner_gradient, theta_complementarity, constraint_complementarity})
               : constraint_complementarity;
      stationarity = tron ? measure : inner_gradient;

      core::IterationRecord r;
      r.iteration = outer;
      r.objective = J;
      r.eta = tron ? schedule.eta() : kNaN;
      r.stationarity = stationarity;
      r.inner_iterations = inner_iterations;
      r.step_norm = (u - ws.u_previous).cwiseAbs().maxCoeff();
      r.time_s = seconds_since(start);
      r.rho = state.penalty;
      r.max_violation = violation;
      if (result.history.size() < result.history.capacity()) result.history.push_back(r);
      log.row(r);

      if (!std::isfinite(J) || !std::isfinite(violation)) {
        status = core::Status::kNumericalError;
        std::snprintf(reason, sizeof(reason),
                      "objective or constraints not finite at iteration %d", outer);
        u = ws.best_u;
        x = ws.best_x;
        break;
      }
      if (violation < best_violation) {
        best_violation = violation;
        ws.best_u = u;
        ws.best_x = x;
      }
      if (o.callback && !o.callback(r)) {
        status = core::Status::kUserStop;
        std::snprintf(reason, sizeof(reason), "the callback stopped the solve at iteration %d",
                      outer);
        break;
      }
      // iLQR on the active pieces may stop at a kink (no descent step): as converged as it gets.
      const bool inner_ok = tron || inner_status == core::Status::kConverged ||
                            (o.method == AugmentedLagrangianInner::kIlqr &&
                             inner_status == core::Status::kLineSearchFailed);
      if (violation <= o.constraint_tolerance && inner_ok &&
          measure <= o.stationarity_tolerance) {
        status = core::Status::kConverged;
        std::snprintf(reason, sizeof(reason),
                      "max violation %.3e <= %.1e and %s %.3e <= %.1e (penalty %.1e)",
                      violation, o.constraint_tolerance,
                      tron ? "stationarity" : "inner solver converged, complementarity", measure,
                      o.stationarity_tolerance, state.penalty);
        break;
      }
      // Infeasibility: at the largest penalty the violation no longer falls, and no iterate
      // ever met the constraints.
      if (state.penalty >= o.penalty_max && best_violation > o.constraint_tolerance) {
        if (violation < (1.0 - 1e-3) * stall_reference) {
          stall_reference = violation;
          stalled = 0;
        } else if (++stalled >= o.infeasible_patience) {
          status = core::Status::kInfeasible;
          std::snprintf(reason, sizeof(reason),
                        "the constraints cannot be met: the max violation stays at %.3e "
                        "(tolerance %.1e) with the penalty at its maximum %.1e for %d "
                        "iterations; returning the least violating iterate",
                        best_violation, o.constraint_tolerance, o.penalty_max, stalled);
          u = ws.best_u;
          x = ws.best_x;
          violation = best_violation;
          break;
        }
      } else {
        stall_reference = violation;
        stalled = 0;
      }
      if (outer == o.max_iterations) break;
      schedule.advance();
    }
    if (outer > o.max_iterations) outer = o.max_iterations;
    if (status == core::Status::kMaxIterations) {
      std::snprintf(reason, sizeof(reason),
                    "%d outer iterations done; max violation %.3e (%s, tolerance %.1e), "
                    "stationarity %.3e",
                    outer, violation,
                    violation <= o.constraint_tolerance ? "constraints met" : "constraints NOT met",
                    o.constraint_tolerance, stationarity);
    }
  }

  if (ws.inner) {
    const IlqrCounters& counters = ws.inner->counters();
    line_search_steps = counters.line_search_steps;
    rejected_steps = counters.rejected_steps;
    result.times.derivatives_s = counters.times.derivatives_s;
    result.times.backward_pass_s = counters.times.backward_pass_s;
    result.times.line_search_s = counters.times.line_search_s;
  }
  result.status = status;
  result.message.assign(reason);
  result.iterations = outer;
  result.inner_iterations = inner_total;
  result.line_search_steps = line_search_steps;
  result.rejected_steps = rejected_steps;
  result.objective = x.allFinite() ? ws.truth.total(x, u) : std::numeric_limits<double>::infinity();
  result.max_violation = x.allFinite() ? evaluate_constraints(cs, x, u, ws.values)
                                       : std::numeric_limits<double>::infinity();
  result.stationarity = stationarity;
  if (tron) {
    result.duals = ws.duals;
    result.final_eta = schedule.eta();
    result.complementarity = theta_complementarity;
  }
  result.setup_time_s = ws.setup_time_s;
  result.time_s = seconds_since(start);
  return result;
}

}  // namespace tron::solvers
