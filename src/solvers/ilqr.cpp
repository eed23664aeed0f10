// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// iLQR: options, construction (all allocation happens here), solve() and minimize().
#include "tron/solvers/ilqr.hpp"

#include <cstdio>
#include <stdexcept>

#include "ilqr_workspace.hpp"
#include "option_rules.hpp"
#include "tron/core/assert.hpp"
#include "tron/core/iteration_log.hpp"
#include "tron/solvers/active_piece_objective.hpp"

namespace tron::solvers {

std::string validate_ilqr_options(const IlqrOptions& o, const std::string& prefix) {
  detail::OptionRules rules(prefix);
  rules.require(o.max_iterations >= 1, "max_iterations", o.max_iterations, "must be >= 1");
  rules.require(detail::finite_nonnegative(o.gradient_tolerance), "gradient_tolerance",
                o.gradient_tolerance, "must be finite and >= 0");
  rules.require(detail::finite_nonnegative(o.relative_decrease_tolerance),
                "relative_decrease_tolerance", o.relative_decrease_tolerance,
                "must be finite and >= 0");
  rules.require(o.time_limit_s > 0.0, "time_limit_s", o.time_limit_s, "must be > 0");
  rules.require(std::isfinite(o.regularization_min) && o.regularization_min > 0.0,
                "regularization_min", o.regularization_min, "must be finite and > 0");
  rules.require(std::isfinite(o.regularization_max) && o.regularization_max > o.regularization_min,
                "regularization_max", o.regularization_max,
                "must be finite and > regularization_min");
  rules.require(o.regularization_initial >= 0.0 && o.regularization_initial <= o.regularization_max,
                "regularization_initial", o.regularization_initial,
                "must lie in [0, regularization_max]");
  rules.require(std::isfinite(o.regularization_increase) && o.regularization_increase > 1.0,
                "regularization_increase", o.regularization_increase, "must be finite and > 1");
  rules.require(detail::in_open_unit(o.regularization_decrease), "regularization_decrease",
                o.regularization_decrease, "must lie in (0, 1)");
  rules.require(detail::in_open_unit(o.armijo), "armijo", o.armijo, "must lie in (0, 1)");
  rules.require(detail::in_open_unit(o.backtrack), "backtrack", o.backtrack, "must lie in (0, 1)");
  rules.require(o.max_line_search_steps >= 1, "max_line_search_steps", o.max_line_search_steps,
                "must be >= 1");
  rules.require(o.verbosity >= 0, "verbosity", o.verbosity, "must be >= 0");
  return rules.lines();
}

std::string IlqrOptions::validate() const { return validate_ilqr_options(*this, "IlqrOptions::"); }

namespace {

void throw_if_invalid(const IlqrOptions& options) {
  const std::string errors = options.validate();
  if (!errors.empty()) throw std::invalid_argument(errors);
}

}  // namespace

std::unique_ptr<IlqrWorkspace> make_ilqr_workspace(const ocp::Problem& problem,
                                                   const IlqrOptions& options) {
  // Fixed-size code for the sizes of the paper's tasks (satellite and needle 6x3, robot 3x2)
  // and a few small ones; everything else runs the same code with dynamic sizes.
  const int n = problem.state_dim(), m = problem.control_dim();
  if (n == 6 && m == 3) return std::make_unique<IlqrWorkspaceT<6, 3>>(problem, options);
  if (n == 3 && m == 2) return std::make_unique<IlqrWorkspaceT<3, 2>>(problem, options);
  if (n == 4 && m == 2) return std::make_unique<IlqrWorkspaceT<4, 2>>(problem, options);
  if (n == 2 && m == 1) return std::make_unique<IlqrWorkspaceT<2, 1>>(problem, options);
  return std::make_unique<IlqrWorkspaceT<Eigen::Dynamic, Eigen::Dynamic>>(problem, options);
}

namespace {
// Whether the backward pass adds the dynamics' curvature (DDP): refused when asked for on
// dynamics without second derivatives; linear dynamics have no curvature to add.
bool use_second_order(const ocp::Dynamics& dynamics, bool requested) {
  if (requested && !dynamics.is_linear() && !dynamics.has_second_order()) {
    throw std::invalid_argument(
        "IlqrOptions::second_order_dynamics is true but the problem's dynamics provide no second "
        "derivatives (Dynamics::has_second_order() is false)");
  }
  return requested && !dynamics.is_linear();
}

std::unique_ptr<IlqrWorkspace> make_workspace(const ocp::Problem& problem,
                                              const IlqrOptions& options) {
  std::unique_ptr<IlqrWorkspace> workspace = make_ilqr_workspace(problem, options);
  workspace->second_order = use_second_order(problem.dynamics(), options.second_order_dynamics);
  return workspace;
}
}  // namespace

Ilqr::Ilqr(const ocp::Problem& problem, Options options)
    : problem_(&problem), options_(std::move(options)) {
  const Clock::time_point start = Clock::now();
  throw_if_invalid(options_);
  own_objective_ = std::make_unique<ActivePieceObjective>(problem);
  objective_ = own_objective_.get();
  workspace_ = make_workspace(problem, options_);
  workspace_->mu = options_.regularization_initial;
  workspace_->setup_time_s = seconds_since(start);
}

Ilqr::Ilqr(const ocp::Problem& problem, StageObjective& objective, Options options)
    : problem_(&problem), options_(std::move(options)), objective_(&objective) {
  const Clock::time_point start = Clock::now();
  throw_if_invalid(options_);
  workspace_ = make_workspace(problem, options_);
  workspace_->true_objective = std::make_unique<ActivePieceObjective>(problem);
  workspace_->mu = options_.regularization_initial;
  workspace_->setup_time_s = seconds_since(start);
}

Ilqr::~Ilqr() = default;
Ilqr::Ilqr(Ilqr&&) noexcept = default;
Ilqr& Ilqr::operator=(Ilqr&&) noexcept = default;

void Ilqr::set_objective(StageObjective& objective) {
  objective_ = &objective;
  if (!workspace_->true_objective && objective_ != own_objective_.get()) {
    workspace_->true_objective = std::make_unique<ActivePieceObjective>(*problem_);
  }
}

void Ilqr::set_second_order_dynamics(bool on) {
  workspace_->second_order = use_second_order(problem_->dynamics(), on);
}

double Ilqr::last_objective() const { return workspace_->last_objective; }
double Ilqr::regularization() const { return workspace_->mu; }
void Ilqr::reset_regularization() { workspace_->mu = options_.regularization_initial; }
const IlqrCounters& Ilqr::counters() const { return workspace_->counters; }
void Ilqr::reset_counters() { workspace_->counters = IlqrCounters{}; }

void Ilqr::prepare_result(TrajectoryResult& result) const {
  const int T = problem_->horizon();
  result.x.resize(problem_->state_dim(), T + 1);
  result.u.resize(problem_->control_dim(), T);
  result.history.reserve(static_cast<std::size_t>(options_.max_iterations) + 1);
  result.message.reserve(256);
  result.solver = "ilqr";
}

TrajectoryResult Ilqr::solve(const ocp::ControlTrajectory& u0) {
  TrajectoryResult result;
  solve(u0, result);
  return result;
}

void Ilqr::solve(const ocp::ControlTrajectory& u0, TrajectoryResult& result) {
  problem_->check_controls(u0);
  const Clock::time_point start = Clock::now();
  const int T = problem_->horizon();
  if (result.x.rows() != problem_->state_dim() || result.x.cols() != T + 1 ||
      result.u.rows() != problem_->control_dim() || result.u.cols() != T ||
      result.history.capacity() < static_cast<std::size_t>(options_.max_iterations) + 1) {
    prepare_result(result);
  }
  result.solver = "ilqr";
  result.problem_size = problem_size(*problem_);
  result.history.clear();
  result.u = u0;
  result.lower_bound = result.gap = result.stationarity = result.max_violation =
      std::numeric_limits<double>::quiet_NaN();
  reset_counters();
  workspace_->mu = options_.regularization_initial;

  core::IterationLog log(options_.verbosity > 0 ? options_.log : nullptr);
  IlqrRecorder recorder;
  recorder.true_objective = objective_ == own_objective_.get() ? nullptr
                                                               : workspace_->true_objective.get();
  recorder.log = &log;
  recorder.callback = &options_.callback;
  recorder.history = &result.history;
  recorder.start = start;
  const IlqrRun run = workspace_->run(*objective_, result.u, result.x, options_.gradient_tolerance,
                                      options_.max_iterations, options_.time_limit_s, &recorder);

  ActivePieceObjective* truth = recorder.true_objective != nullptr ? recorder.true_objective
                                                                   : static_cast<ActivePieceObjective*>(own_objective_.get());
  result.status = run.status;
  result.iterations = run.iterations;
  result.inner_iterations = run.iterations;
  result.line_search_steps = workspace_->counters.line_search_steps;
  result.rejected_steps = workspace_->counters.rejected_steps;
  result.times = workspace_->counters.times;
  result.objective = result.x.allFinite() ? truth->total(result.x, result.u)
                                          : std::numeric_limits<double>::infinity();
  result.initial_objective = result.history.empty() ? result.objective
                                                    : result.history.front().objective;
  result.stationarity = run.gradient_norm;
  result.setup_time_s = workspace_->setup_time_s;
  result.time_s = seconds_since(start);
  result.message.assign(run.reason);
}

int Ilqr::minimize(ocp::ControlTrajectory& u,
                   ocp::StateTrajectory& x,
                   double gradient_tolerance,
                   int max_iterations,
                   double* gradient_norm,
                   core::Status* status) {
  TRON_ASSERT(u.rows() == problem_->control_dim() && u.cols() == problem_->horizon());
  const IlqrRun run = workspace_->run(*objective_, u, x, gradient_tolerance, max_iterations,
                                      options_.time_limit_s, nullptr);
  if (gradient_norm != nullptr) *gradient_norm = run.gradient_norm;
  if (status != nullptr) *status = run.status;
  return run.iterations;
}

int Ilqr::minimize(ocp::ControlTrajectory& u,
                   ocp::StateTrajectory& x,
                   double gradient_tolerance,
                   int max_iterations,
                   double* gradient_norm,
                   core::Status* status,
                   const core::IterationCallback& each_iteration) {
  TRON_ASSERT(u.rows() == problem_->control_dim() && u.cols() == problem_->horizon());
  IlqrRecorder recorder;  // rows of the minimised objective, to the callback only
  recorder.callback = &each_iteration;
  recorder.start = Clock::now();
  const IlqrRun run = workspace_->run(*objective_, u, x, gradient_tolerance, max_iterations,
                                      options_.time_limit_s, &recorder);
  if (gradient_norm != nullptr) *gradient_norm = run.gradient_norm;
  if (status != nullptr) *status = run.status;
  return run.iterations;
}

}  // namespace tron::solvers
