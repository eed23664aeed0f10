// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// ADMM for L1 control costs (Le Cleac'h & Manchester 2019): iLQR primal steps on the augmented
// objective, soft-threshold z steps, scaled dual steps.
#include "tron/solvers/admm.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "tron/core/iteration_log.hpp"

namespace tron::solvers {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// f(x, u) + (rho/2) sum_{split i} (u_i - z_ti + w_ti)^2 over the problem's smooth parts; the
// terminal stage is the smooth terminal cost alone.
class AugmentedObjective final : public StageObjective {
 public:
  AugmentedObjective(const ocp::Problem& problem, const Eigen::VectorXd& l1_weight)
      : problem_(problem),
        l1_weight_(l1_weight),
        z_(problem.control_dim(), problem.horizon()),
        w_(problem.control_dim(), problem.horizon()) {
    z_.setZero();
    w_.setZero();
  }

  double value(int t,
               const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& u) override {
    const bool terminal = t >= problem_.horizon();
    const ocp::SmoothCost* smooth =
        terminal ? problem_.terminal_cost().smooth() : problem_.stage_cost().smooth();
    double s = smooth != nullptr ? smooth->value(t, x, u) : 0.0;
    if (!terminal) s += penalty(t, u);
    return s;
  }

  double derivatives(int t,
                     const Eigen::Ref<const Eigen::VectorXd>& x,
                     const Eigen::Ref<const Eigen::VectorXd>& u,
                     Eigen::Ref<Eigen::VectorXd> lx,
                     Eigen::Ref<Eigen::VectorXd> lu,
                     Eigen::Ref<Eigen::MatrixXd> lxx,
                     Eigen::Ref<Eigen::MatrixXd> lux,
                     Eigen::Ref<Eigen::MatrixXd> luu) override {
    lx.setZero();
    lu.setZero();
    lxx.setZero();
    lux.setZero();
    luu.setZero();
    const bool terminal = t >= problem_.horizon();
    const ocp::SmoothCost* smooth =
        terminal ? problem_.terminal_cost().smooth() : problem_.stage_cost().smooth();
    double s = smooth != nullptr ? smooth->add_derivatives(t, x, u, lx, lu, lxx, lux, luu) : 0.0;
    if (terminal) return s;
    for (Eigen::Index i = 0; i < l1_weight_.size(); ++i) {
      if (l1_weight_(i) <= 0.0) continue;
      lu(i) += rho_ * (u(i) - z_(i, t) + w_(i, t));
      luu(i, i) += rho_;
    }
    return s + penalty(t, u);
  }

  double penalty(int t, const Eigen::Ref<const Eigen::VectorXd>& u) const {
    double p = 0.0;
    for (Eigen::Index i = 0; i < l1_weight_.size(); ++i) {
      if (l1_weight_(i) <= 0.0) continue;
      const double r = u(i) - z_(i, t) + w_(i, t);
      p += r * r;
    }
    return 0.5 * rho_ * p;
  }

  double rho_ = 1.0;
  const ocp::Problem& problem_;
  const Eigen::VectorXd& l1_weight_;
  Eigen::MatrixXd z_;
  Eigen::MatrixXd w_;
};

// Sums the L1 weights of the stage max-terms per control component; throws on anything ADMM
// cannot split.
Eigen::VectorXd collect_l1_weights(const ocp::Problem& problem) {
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(problem.control_dim());
  const ocp::Cost& stage = problem.stage_cost();
  for (int i = 0; i < stage.num_max_terms(); ++i) {
    int index = -1;
    double c = 0.0;
    if (!stage.max_term(i).is_control_l1(&index, &c) || index < 0 ||
        index >= problem.control_dim() || !(c >= 0.0) || !std::isfinite(c)) {
      throw std::invalid_argument("Admm: stage max-term " + std::to_string(i) +
                                  " is not an L1 term c|u_i| on a control component; ADMM "
                                  "splits L1 control costs only (use TronIlqr)");
    }
    weight(index) += c;
  }
  if (problem.terminal_cost().num_max_terms() > 0) {
    throw std::invalid_argument(
        "Admm: the terminal cost has max-terms; ADMM splits stage L1 control costs only "
        "(use TronIlqr)");
  }
  return weight;
}

}  // namespace

std::string AdmmOptions::validate() const {
  std::ostringstream out;
  auto rule = [&out](const char* field, double value, const char* text) {
    out << "AdmmOptions::" << field << " = " << value << ": " << text << '\n';
  };
  if (max_iterations < 1) rule("max_iterations", max_iterations, "must be >= 1");
  if (!(rho > 0.0) || !std::isfinite(rho)) rule("rho", rho, "must be finite and > 0");
  if (max_inner_iterations < 1) rule("max_inner_iterations", max_inner_iterations, "must be >= 1");
  if (!(inner_tolerance >= 0.0)) rule("inner_tolerance", inner_tolerance, "must be >= 0");
  if (!(primal_tolerance >= 0.0)) rule("primal_tolerance", primal_tolerance, "must be >= 0");
  if (!(dual_tolerance >= 0.0)) rule("dual_tolerance", dual_tolerance, "must be >= 0");
  if (!(rho_balance > 1.0)) rule("rho_balance", rho_balance, "must be > 1");
  if (!(rho_factor > 1.0)) rule("rho_factor", rho_factor, "must be > 1");
  if (!(time_limit_s > 0.0)) rule("time_limit_s", time_limit_s, "must be > 0");
  if (verbosity < 0) rule("verbosity", verbosity, "must be >= 0");
  std::string inner_text = inner.validate();
  if (!inner_text.empty()) out << "AdmmOptions::inner: " << inner_text;
  std::string text = out.str();
  if (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

class AdmmWorkspace {
 public:
  AdmmWorkspace(const ocp::Problem& problem, const AdmmOptions& options)
      : l1_weight(collect_l1_weights(problem)),
        objective(problem, l1_weight),
        ilqr(problem, objective, inner_options(options)),
        u(problem.control_dim(), problem.horizon()),
        x(problem.state_dim(), problem.horizon() + 1),
        u_prev(problem.control_dim(), problem.horizon()),
        z_prev(problem.control_dim(), problem.horizon()),
        u_best(problem.control_dim(), problem.horizon()),
        x_best(problem.state_dim(), problem.horizon() + 1),
        pieces(std::max(problem.stage_cost().max_pieces(), 1)),
        no_control(0) {}

  static IlqrOptions inner_options(const AdmmOptions& options) {
    IlqrOptions inner = options.inner;
    inner.log = nullptr;
    inner.callback = nullptr;
    inner.max_iterations = std::max(inner.max_iterations, options.max_inner_iterations);
    return inner;
  }

  // True non-smooth objective of (x, u) (x the rollout of u); allocation-free.
  double true_objective(const ocp::Problem& problem) {
    const ocp::Cost& stage = problem.stage_cost();
    const ocp::Cost& terminal = problem.terminal_cost();
    double total = 0.0;
    for (int t = 0; t < problem.horizon(); ++t) {
      if (stage.smooth() != nullptr) total += stage.smooth()->value(t, x.col(t), u.col(t));
      for (int i = 0; i < stage.num_max_terms(); ++i) {
        auto g = pieces.head(stage.max_term(i).num_pieces());
        stage.max_term(i).values(t, x.col(t), u.col(t), g);
        total += g.maxCoeff();
      }
    }
    if (terminal.smooth() != nullptr) {
      total += terminal.smooth()->value(problem.horizon(), x.col(problem.horizon()), no_control);
    }
    return total;
  }

  Eigen::VectorXd l1_weight;
  AugmentedObjective objective;
  Ilqr ilqr;
  Eigen::MatrixXd u, x, u_prev, z_prev, u_best, x_best;
  Eigen::VectorXd pieces;
  Eigen::VectorXd no_control;
};

Admm::Admm(const ocp::Problem& problem, Options options)
    : problem_(&problem), options_(std::move(options)) {
  const std::string errors = options_.validate();
  if (!errors.empty()) throw std::invalid_argument(errors);
  workspace_ = std::make_unique<AdmmWorkspace>(problem, options_);
}

Admm::~Admm() = default;
Admm::Admm(Admm&&) noexcept = default;
Admm& Admm::operator=(Admm&&) noexcept = default;

const Eigen::VectorXd& Admm::l1_weights() const { return workspace_->l1_weight; }

TrajectoryResult Admm::solve(const ocp::ControlTrajectory& u0) {
  problem_->check_controls(u0);
  const auto start = Clock::now();
  AdmmWorkspace& ws = *workspace_;
  AugmentedObjective& aug = ws.objective;
  const ocp::Problem& problem = *problem_;
  const int horizon = problem.horizon();
  const int m = problem.control_dim();
  const Eigen::VectorXd& lo = problem.control_min();
  const Eigen::VectorXd& hi = problem.control_max();

  TrajectoryResult result;
  result.solver = "admm";
  result.history.clear();
  result.history.reserve(static_cast<std::size_t>(options_.max_iterations) + 1);
  core::IterationLogColumns columns;
  columns.rho = true;
  core::IterationLog log(options_.verbosity > 0 ? options_.log : nullptr, columns);

  ws.u = u0;
  problem.project_controls(ws.u);  // control bounds: start inside the box
  aug.rho_ = options_.rho;
  aug.z_ = ws.u;
  aug.w_.setZero();
  bool finite = problem.rollout(ws.u, ws.x);
  double objective = finite ? ws.true_objective(problem)
                            : std::numeric_limits<double>::infinity();
  result.initial_objective = objective;
  double best = objective;
  ws.u_best = ws.u;
  ws.x_best = ws.x;

  core::IterationRecord record;
  record.iteration = 0;
  record.objective = objective;
  record.rho = aug.rho_;
  record.time_s = seconds_since(start);
  result.history.push_back(record);
  log.row(record);

  core::Status status = core::Status::kMaxIterations;
  double primal = std::numeric_limits<double>::quiet_NaN();
  double dual = std::numeric_limits<double>::quiet_NaN();
  int iteration = 0;
  if (!finite) status = core::Status::kNumericalError;
  while (finite && iteration < options_.max_iterations) {
    ++iteration;
    ws.u_prev = ws.u;
    double gradient_norm = 0.0;
    core::Status inner_status = core::Status::kNotRun;
    const int inner = ws.ilqr.minimize(ws.u, ws.x, options_.inner_tolerance,
                                       options_.max_inner_iterations, &gradient_norm,
                                       &inner_status);
    result.inner_iterations += inner;

    const auto dual_start = Clock::now();
    ws.z_prev = aug.z_;
    primal = 0.0;
    dual = 0.0;
    for (int t = 0; t < horizon; ++t) {
      for (int i = 0; i < m; ++i) {
        const double c = ws.l1_weight(i);
        if (c <= 0.0) continue;
        // The prox of c|z| + (indicator of [u_min, u_max]) (one-dimensional and convex: the
        // clipped soft threshold). The primal iLQR step keeps u in the box as well.
        const double z = std::min(
            std::max(soft_threshold(ws.u(i, t) + aug.w_(i, t), c / aug.rho_), lo(i)), hi(i));
        aug.z_(i, t) = z;
        aug.w_(i, t) += ws.u(i, t) - z;
        primal = std::max(primal, std::abs(ws.u(i, t) - z));
        dual = std::max(dual, aug.rho_ * std::abs(z - ws.z_prev(i, t)));
      }
    }
    result.times.dual_update_s += seconds_since(dual_start);

    objective = ws.true_objective(problem);
    finite = std::isfinite(objective) && ws.u.allFinite();
    record = core::IterationRecord{};
    record.iteration = iteration;
    record.objective = objective;
    record.stationarity = primal;
    record.inner_iterations = inner;
    record.step_norm = (ws.u - ws.u_prev).lpNorm<Eigen::Infinity>();
    record.rho = aug.rho_;
    record.time_s = seconds_since(start);
    result.history.push_back(record);
    log.row(record);

    if (!finite || inner_status == core::Status::kNumericalError) {
      status = core::Status::kNumericalError;
      break;
    }
    if (objective <= best) {
      best = objective;
      ws.u_best = ws.u;
      ws.x_best = ws.x;
    }
    if (options_.callback && !options_.callback(record)) {
      status = core::Status::kUserStop;
      break;
    }
    if (primal <= options_.primal_tolerance && dual <= options_.dual_tolerance) {
      status = core::Status::kConverged;
      break;
    }
    if (record.time_s >= options_.time_limit_s) {
      status = core::Status::kTimeLimit;
      break;
    }
    if (options_.adaptive_rho) {
      // Scaled dual w = y / rho: rescale when rho changes so that y is kept.
      if (primal > options_.rho_balance * dual) {
        aug.rho_ *= options_.rho_factor;
        aug.w_ /= options_.rho_factor;
      } else if (dual > options_.rho_balance * primal) {
        aug.rho_ /= options_.rho_factor;
        aug.w_ *= options_.rho_factor;
      }
    }
  }

  if (status == core::Status::kNumericalError) {
    ws.u = ws.u_best;
    ws.x = ws.x_best;
    objective = best;
  }
  result.status = status;
  result.iterations = iteration;
  result.objective = objective;
  result.stationarity = primal;
  result.u = ws.u;
  result.x = ws.x;
  result.time_s = seconds_since(start);
  char text[256];
  switch (status) {
    case core::Status::kConverged:
      std::snprintf(text, sizeof(text),
                    "primal residual %.2e <= %.2e and dual residual %.2e <= %.2e after %d "
                    "iterations",
                    primal, options_.primal_tolerance, dual, options_.dual_tolerance, iteration);
      break;
    case core::Status::kMaxIterations:
      std::snprintf(text, sizeof(text),
                    "%d iterations done; primal residual %.2e, dual residual %.2e", iteration,
                    primal, dual);
      break;
    case core::Status::kNumericalError:
      std::snprintf(text, sizeof(text),
                    "non-finite value at iteration %d; returning the best finite iterate",
                    iteration);
      break;
    case core::Status::kUserStop:
      std::snprintf(text, sizeof(text), "stopped by the callback at iteration %d", iteration);
      break;
    case core::Status::kTimeLimit:
      std::snprintf(text, sizeof(text), "time limit %.3g s reached at iteration %d",
                    options_.time_limit_s, iteration);
      break;
    default:
      std::snprintf(text, sizeof(text), "stopped at iteration %d", iteration);
      break;
  }
  result.message = text;
  return result;
}

}  // namespace tron::solvers
