// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// to_problem: a linear-format spec as an ocp::Problem (LinearDynamics, QuadraticCost with
// scale 1, one 2-piece term per nonzero L1 weight, AffineMaxTerm per max_terms entry).
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>

#include "tron/io/linear_problem.hpp"
#include "tron/ocp/cost.hpp"
#include "tron/ocp/linear_dynamics.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/quadratic_cost.hpp"

namespace tron::io {
namespace {

Eigen::MatrixXd or_zero(const Eigen::MatrixXd& m, int rows, int cols) {
  return m.size() == 0 ? Eigen::MatrixXd::Zero(rows, cols) : m;
}

// A max-term of the format: column j of ax (n x K) / au (m x K) is piece j (absent = 0).
std::unique_ptr<ocp::MaxTerm> affine_term(const AffineMaxTermSpec& pieces, int n, int m) {
  const int k = static_cast<int>(pieces.size());
  Eigen::MatrixXd ax = Eigen::MatrixXd::Zero(n, k);
  Eigen::MatrixXd au = Eigen::MatrixXd::Zero(m, k);
  Eigen::VectorXd b(k);
  for (int j = 0; j < k; ++j) {
    if (pieces[j].ax.size() != 0) ax.col(j) = pieces[j].ax;
    if (pieces[j].au.size() != 0) au.col(j) = pieces[j].au;
    b(j) = pieces[j].b;
  }
  return std::make_unique<ocp::AffineMaxTerm>(std::move(ax), std::move(au), std::move(b));
}

void add_terms(ocp::Cost& cost, std::vector<std::unique_ptr<ocp::MaxTerm>> terms) {
  for (auto& term : terms) cost.add_max_term(std::move(term));
}

Eigen::VectorXd or_constant(const Eigen::VectorXd& v, int size, double value) {
  return v.size() == 0 ? Eigen::VectorXd::Constant(size, value) : v;
}

bool any_finite(const Eigen::VectorXd& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (std::isfinite(v(i))) return true;
  }
  return false;
}

}  // namespace

ocp::Constraints to_constraints(const LinearProblemSpec& spec, bool include_control_bounds) {
  if (std::string error = spec.validate(); !error.empty()) throw std::invalid_argument(error);
  const int n = spec.state_dim();
  const int m = spec.control_dim();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const LinearConstraintsSpec& k = spec.constraints;
  ocp::Constraints out;
  // Order (the order of the multipliers): control bounds (when included), linear rows (one
  // constraint of as many rows), state bounds on x_1..x_{T-1}, state bounds on x_T.
  const Eigen::VectorXd u_min = or_constant(k.u_min, m, -kInf);
  const Eigen::VectorXd u_max = or_constant(k.u_max, m, kInf);
  if (include_control_bounds && (any_finite(u_min) || any_finite(u_max))) {
    out.add_stage(ocp::control_bounds(u_min, u_max));
  }
  if (!k.linear.empty()) {
    const Eigen::Index rows = static_cast<Eigen::Index>(k.linear.size());
    Eigen::MatrixXd cx = Eigen::MatrixXd::Zero(rows, n);
    Eigen::MatrixXd cu = Eigen::MatrixXd::Zero(rows, m);
    Eigen::VectorXd d(rows);
    for (Eigen::Index r = 0; r < rows; ++r) {
      const LinearConstraintRow& row = k.linear[static_cast<std::size_t>(r)];
      if (row.cx.size() != 0) cx.row(r) = row.cx.transpose();
      if (row.cu.size() != 0) cu.row(r) = row.cu.transpose();
      d(r) = row.d;
    }
    out.add_stage(std::make_unique<ocp::LinearConstraint>(std::move(cx), std::move(cu),
                                                          std::move(d),
                                                          ocp::ConstraintKind::kInequality));
  }
  const Eigen::VectorXd x_min = or_constant(k.x_min, n, -kInf);
  const Eigen::VectorXd x_max = or_constant(k.x_max, n, kInf);
  if (any_finite(x_min) || any_finite(x_max)) {
    if (spec.horizon > 1) out.add_stage(ocp::state_bounds(x_min, x_max), 1);
    out.add_terminal(ocp::state_bounds(x_min, x_max));
  }
  return out;
}

ocp::Problem to_problem(const LinearProblemSpec& spec) {
  if (std::string error = spec.validate(); !error.empty()) throw std::invalid_argument(error);
  const int n = spec.state_dim();
  const int m = spec.control_dim();

  // Term order (the order of the duals in a result file): L1 on x (nonzero weights, by index),
  // L1 on u (likewise), then max_terms in file order. Each L1 term is max(w x_i, -w x_i).
  ocp::Cost stage;
  auto stage_quadratic = std::make_unique<ocp::QuadraticCost>(or_zero(spec.stage.Q, n, n),
                                                              or_zero(spec.stage.R, m, m));
  if (spec.stage.x_ref.size() != 0) stage_quadratic->set_state_reference(spec.stage.x_ref);
  if (spec.stage.u_ref.size() != 0) stage_quadratic->set_control_reference(spec.stage.u_ref);
  stage.set_smooth(std::move(stage_quadratic));
  if (spec.stage.l1_x.size() != 0) add_terms(stage, ocp::l1_states(spec.stage.l1_x));
  if (spec.stage.l1_u.size() != 0) add_terms(stage, ocp::l1_controls(spec.stage.l1_u));
  for (const AffineMaxTermSpec& term : spec.stage.max_terms) {
    stage.add_max_term(affine_term(term, n, m));
  }

  ocp::Cost terminal;
  auto terminal_quadratic = std::make_unique<ocp::QuadraticCost>(or_zero(spec.terminal.Q, n, n));
  if (spec.terminal.x_ref.size() != 0) terminal_quadratic->set_state_reference(spec.terminal.x_ref);
  terminal.set_smooth(std::move(terminal_quadratic));
  if (spec.terminal.l1_x.size() != 0) add_terms(terminal, ocp::l1_states(spec.terminal.l1_x));
  for (const AffineMaxTermSpec& term : spec.terminal.max_terms) {
    terminal.add_max_term(affine_term(term, n, 0));
  }

  ocp::Problem problem(spec.horizon, spec.x0,
                       std::make_unique<ocp::LinearDynamics>(spec.A, spec.B, spec.c),
                       std::move(stage), std::move(terminal));
  const LinearConstraintsSpec& k = spec.constraints;
  if (k.u_min.size() != 0 || k.u_max.size() != 0) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    problem.set_control_bounds(or_constant(k.u_min, m, -kInf), or_constant(k.u_max, m, kInf));
  }
  return problem;
}

}  // namespace tron::io
