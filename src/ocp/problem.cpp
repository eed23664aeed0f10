// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Problem: validation at construction, rollout and the true non-smooth objective.
#include "tron/ocp/problem.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace tron::ocp {
namespace {

// A vector of runtime size that lives on the stack when it is small (the usual case: states
// and piece counts of trajectory problems are tiny) and on the heap otherwise. Created once
// per call, outside any loop over time steps, so loops never allocate.
class ScratchVector {
 public:
  static constexpr Eigen::Index kStackCapacity = 64;

  explicit ScratchVector(Eigen::Index size)
      : heap_(size > kStackCapacity ? size : 0),
        data_(size > kStackCapacity ? heap_.data() : stack_.data()),
        size_(size) {}
  ScratchVector(const ScratchVector&) = delete;
  ScratchVector& operator=(const ScratchVector&) = delete;

  Eigen::Map<Eigen::VectorXd> map() { return Eigen::Map<Eigen::VectorXd>(data_, size_); }

 private:
  std::array<double, kStackCapacity> stack_;
  Eigen::VectorXd heap_;
  double* data_;
  Eigen::Index size_;
};

std::string first_non_finite(const Eigen::Ref<const Eigen::VectorXd>& v, const char* name) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      return std::string("Problem: ") + name + "(" + std::to_string(i) + ") = " +
             std::to_string(v[i]) + ": must be finite";
    }
  }
  return {};
}

const Eigen::Map<const Eigen::VectorXd> kNoControl(nullptr, 0);

}  // namespace

Problem::Problem(int horizon,
                 Eigen::VectorXd x0,
                 std::unique_ptr<Dynamics> dynamics,
                 Cost stage_cost,
                 Cost terminal_cost)
    : horizon_(horizon),
      x0_(std::move(x0)),
      dynamics_(std::move(dynamics)),
      stage_cost_(std::move(stage_cost)),
      terminal_cost_(std::move(terminal_cost)) {
  if (horizon_ < 1) {
    throw std::invalid_argument("Problem: horizon = " + std::to_string(horizon_) +
                                ": must be >= 1");
  }
  if (!dynamics_) throw std::invalid_argument("Problem: dynamics is null");
  const int n = dynamics_->state_dim();
  const int m = dynamics_->control_dim();
  if (n < 1) {
    throw std::invalid_argument("Problem: dynamics state_dim = " + std::to_string(n) +
                                ": must be >= 1");
  }
  if (m < 1) {
    throw std::invalid_argument("Problem: dynamics control_dim = " + std::to_string(m) +
                                ": must be >= 1");
  }
  if (x0_.size() != n) {
    throw std::invalid_argument("Problem: x0 has size " + std::to_string(x0_.size()) +
                                ", the dynamics' state_dim is " + std::to_string(n));
  }
  if (std::string why = first_non_finite(x0_, "x0"); !why.empty()) {
    throw std::invalid_argument(why);
  }
  std::string why = stage_cost_.validate("stage_cost", n, m, horizon_ - 1);
  const std::string terminal_why = terminal_cost_.validate("terminal_cost", n, 0, horizon_);
  if (!terminal_why.empty()) why += (why.empty() ? "" : "\n") + terminal_why;
  if (!why.empty()) throw std::invalid_argument("Problem: " + why);
  clear_control_bounds();
}

Problem::Problem(const Problem& other)
    : horizon_(other.horizon_),
      x0_(other.x0_),
      dynamics_(other.dynamics_->clone()),
      stage_cost_(other.stage_cost_),
      terminal_cost_(other.terminal_cost_),
      u_min_(other.u_min_),
      u_max_(other.u_max_),
      has_control_bounds_(other.has_control_bounds_) {}

Problem& Problem::operator=(const Problem& other) {
  if (this == &other) return *this;
  Problem copy(other);
  *this = std::move(copy);
  return *this;
}

void Problem::set_x0(const Eigen::Ref<const Eigen::VectorXd>& x0) {
  if (x0.size() != state_dim()) {
    throw std::invalid_argument("Problem::set_x0: x0 has size " + std::to_string(x0.size()) +
                                ", the dynamics' state_dim is " + std::to_string(state_dim()));
  }
  if (std::string why = first_non_finite(x0, "x0"); !why.empty()) {
    throw std::invalid_argument(why);
  }
  x0_ = x0;
}

bool Problem::rollout(const ControlTrajectory& u, StateTrajectory& x) const {
  const int n = state_dim();
  if (u.rows() != control_dim() || u.cols() != horizon_) check_controls(u);
  if (x.rows() != n || x.cols() != horizon_ + 1) x.resize(n, horizon_ + 1);
  x.col(0) = x0_;
  for (int t = 0; t < horizon_; ++t) {
    dynamics_->step(t, x.col(t), u.col(t), x.col(t + 1));
    if (!x.col(t + 1).allFinite()) return false;
  }
  return true;
}

double Problem::objective(const StateTrajectory& x, const ControlTrajectory& u) const {
  if (x.rows() != state_dim() || x.cols() != horizon_ + 1) {
    throw std::invalid_argument("Problem::objective: states x must be " +
                                std::to_string(state_dim()) + " x " +
                                std::to_string(horizon_ + 1) + ", got " +
                                std::to_string(x.rows()) + " x " + std::to_string(x.cols()));
  }
  if (u.rows() != control_dim() || u.cols() != horizon_) check_controls(u);
  ScratchVector pieces(std::max(stage_cost_.max_pieces(), terminal_cost_.max_pieces()));
  Eigen::Map<Eigen::VectorXd> g = pieces.map();
  double total = 0.0;
  for (int t = 0; t < horizon_; ++t) total += stage_cost_.value(t, x.col(t), u.col(t), g);
  total += terminal_cost_.value(horizon_, x.col(horizon_), kNoControl, g);
  return total;
}

double Problem::objective(const ControlTrajectory& u) const {
  if (u.rows() != control_dim() || u.cols() != horizon_) check_controls(u);
  const int n = state_dim();
  ScratchVector pieces(std::max(stage_cost_.max_pieces(), terminal_cost_.max_pieces()));
  ScratchVector state_a(n), state_b(n);
  Eigen::Map<Eigen::VectorXd> g = pieces.map();
  Eigen::Map<Eigen::VectorXd> x = state_a.map();
  Eigen::Map<Eigen::VectorXd> x_next = state_b.map();
  x = x0_;
  double total = 0.0;
  for (int t = 0; t < horizon_; ++t) {
    total += stage_cost_.value(t, x, u.col(t), g);
    dynamics_->step(t, x, u.col(t), x_next);
    if (!x_next.allFinite()) return std::numeric_limits<double>::infinity();
    x.swap(x_next);
  }
  total += terminal_cost_.value(horizon_, x, kNoControl, g);
  return std::isfinite(total) ? total : std::numeric_limits<double>::infinity();
}

bool Problem::is_convex_linear() const {
  if (!dynamics_->is_linear()) return false;
  for (const Cost* cost : {&stage_cost_, &terminal_cost_}) {
    if (cost->smooth() && !cost->smooth()->is_convex_quadratic()) return false;
    for (int i = 0; i < cost->num_max_terms(); ++i) {
      if (!cost->max_term(i).is_affine()) return false;
    }
  }
  return true;
}

void Problem::check_controls(const ControlTrajectory& u) const {
  if (u.rows() != control_dim() || u.cols() != horizon_) {
    throw std::invalid_argument("Problem: controls u must be control_dim x horizon = " +
                                std::to_string(control_dim()) + " x " + std::to_string(horizon_) +
                                ", got " + std::to_string(u.rows()) + " x " +
                                std::to_string(u.cols()));
  }
  for (Eigen::Index t = 0; t < u.cols(); ++t) {
    for (Eigen::Index i = 0; i < u.rows(); ++i) {
      if (!std::isfinite(u(i, t))) {
        throw std::invalid_argument("Problem: controls u(" + std::to_string(i) + ", " +
                                    std::to_string(t) + ") = " + std::to_string(u(i, t)) +
                                    ": must be finite");
      }
    }
  }
}

void Problem::set_control_bounds(const Eigen::VectorXd& u_min, const Eigen::VectorXd& u_max) {
  const int m = control_dim();
  const auto size_error = [m](const char* name, Eigen::Index size) {
    return std::invalid_argument(std::string("Problem::set_control_bounds: ") + name +
                                 " has size " + std::to_string(size) +
                                 ", the dynamics' control_dim is " + std::to_string(m));
  };
  if (u_min.size() != m) throw size_error("u_min", u_min.size());
  if (u_max.size() != m) throw size_error("u_max", u_max.size());
  const auto value_error = [](const char* name, Eigen::Index i, double v, const char* why) {
    return std::invalid_argument(std::string("Problem::set_control_bounds: ") + name + "(" +
                                 std::to_string(i) + ") = " + std::to_string(v) + ": " + why);
  };
  const double inf = std::numeric_limits<double>::infinity();
  bool any_finite = false;
  for (int i = 0; i < m; ++i) {
    if (std::isnan(u_min[i])) throw value_error("u_min", i, u_min[i], "must not be NaN");
    if (std::isnan(u_max[i])) throw value_error("u_max", i, u_max[i], "must not be NaN");
    if (u_min[i] == inf) throw value_error("u_min", i, u_min[i], "must be < +inf");
    if (u_max[i] == -inf) throw value_error("u_max", i, u_max[i], "must be > -inf");
    if (u_min[i] > u_max[i]) {
      throw std::invalid_argument(
          "Problem::set_control_bounds: u_min(" + std::to_string(i) + ") = " +
          std::to_string(u_min[i]) + " > u_max(" + std::to_string(i) + ") = " +
          std::to_string(u_max[i]) + ": the box is empty (infeasible control bounds)");
    }
    any_finite = any_finite || std::isfinite(u_min[i]) || std::isfinite(u_max[i]);
  }
  u_min_ = u_min;
  u_max_ = u_max;
  has_control_bounds_ = any_finite;
}

void Problem::clear_control_bounds() {
  const double inf = std::numeric_limits<double>::infinity();
  u_min_ = Eigen::VectorXd::Constant(control_dim(), -inf);
  u_max_ = Eigen::VectorXd::Constant(control_dim(), inf);
  has_control_bounds_ = false;
}

bool Problem::controls_within_bounds(const ControlTrajectory& u, double tol) const {
  return control_bound_violation(u) <= tol;
}

double Problem::control_bound_violation(const ControlTrajectory& u) const {
  if (u.rows() != control_dim() || u.cols() != horizon_) check_controls(u);
  if (!has_control_bounds_) return 0.0;
  double worst = 0.0;
  for (Eigen::Index t = 0; t < u.cols(); ++t) {
    for (Eigen::Index i = 0; i < u.rows(); ++i) {
      const double v = u(i, t);
      if (std::isnan(v)) return std::numeric_limits<double>::infinity();
      worst = std::max({worst, u_min_[i] - v, v - u_max_[i]});
    }
  }
  return worst;
}

int Problem::project_controls(ControlTrajectory& u) const {
  if (u.rows() != control_dim() || u.cols() != horizon_) check_controls(u);
  if (!has_control_bounds_) return 0;
  int moved = 0;
  for (Eigen::Index t = 0; t < u.cols(); ++t) {
    for (Eigen::Index i = 0; i < u.rows(); ++i) {
      const double v = std::min(std::max(u(i, t), u_min_[i]), u_max_[i]);
      if (v != u(i, t)) {
        u(i, t) = v;
        ++moved;
      }
    }
  }
  return moved;
}

}  // namespace tron::ocp
