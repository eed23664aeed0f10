// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Constraint sets, linear constraints and bounds, the multiplier layout and exact penalties.
#include "tron/ocp/constraints.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "tron/core/assert.hpp"

namespace tron::ocp {

void Constraint::add_weighted_hessians(int,
                                       const Eigen::Ref<const Eigen::VectorXd>&,
                                       const Eigen::Ref<const Eigen::VectorXd>&,
                                       const Eigen::Ref<const Eigen::VectorXd>&,
                                       Eigen::Ref<Eigen::MatrixXd>,
                                       Eigen::Ref<Eigen::MatrixXd>,
                                       Eigen::Ref<Eigen::MatrixXd>) const {}

std::string Constraint::validate(int, int) const { return {}; }

// ---- LinearConstraint ------------------------------------------------------------------------

LinearConstraint::LinearConstraint(Eigen::MatrixXd cx,
                                   Eigen::MatrixXd cu,
                                   Eigen::VectorXd d,
                                   ConstraintKind kind)
    : cx_(std::move(cx)), cu_(std::move(cu)), d_(std::move(d)), kind_(kind) {
  const Eigen::Index p = d_.size();
  if (p < 1) throw std::invalid_argument("LinearConstraint: d is empty: need at least one row");
  if (cx_.size() == 0) cx_.resize(p, 0);
  if (cu_.size() == 0) cu_.resize(p, 0);
  if (cx_.rows() != p) {
    throw std::invalid_argument("LinearConstraint: cx has " + std::to_string(cx_.rows()) +
                                " rows, d has " + std::to_string(p));
  }
  if (cu_.rows() != p) {
    throw std::invalid_argument("LinearConstraint: cu has " + std::to_string(cu_.rows()) +
                                " rows, d has " + std::to_string(p));
  }
  if (!cx_.allFinite()) throw std::invalid_argument("LinearConstraint: cx has a non-finite entry");
  if (!cu_.allFinite()) throw std::invalid_argument("LinearConstraint: cu has a non-finite entry");
  if (!d_.allFinite()) throw std::invalid_argument("LinearConstraint: d has a non-finite entry");
}

void LinearConstraint::values(int,
                              const Eigen::Ref<const Eigen::VectorXd>& x,
                              const Eigen::Ref<const Eigen::VectorXd>& u,
                              Eigen::Ref<Eigen::VectorXd> c) const {
  TRON_ASSERT(c.size() == d_.size() && x.size() >= cx_.cols());
  c = -d_;
  if (cx_.cols() > 0) c.noalias() += cx_ * x.head(cx_.cols());
  if (cu_.cols() > 0 && u.size() >= cu_.cols()) c.noalias() += cu_ * u.head(cu_.cols());
}

void LinearConstraint::jacobians(int t,
                                 const Eigen::Ref<const Eigen::VectorXd>& x,
                                 const Eigen::Ref<const Eigen::VectorXd>& u,
                                 Eigen::Ref<Eigen::VectorXd> c,
                                 Eigen::Ref<Eigen::MatrixXd> cx,
                                 Eigen::Ref<Eigen::MatrixXd> cu) const {
  values(t, x, u, c);
  cx.setZero();
  cu.setZero();
  if (cx_.cols() > 0) cx.leftCols(cx_.cols()) = cx_;
  if (cu_.cols() > 0 && cu.cols() >= cu_.cols()) cu.leftCols(cu_.cols()) = cu_;
}

std::string LinearConstraint::validate(int state_dim, int control_dim) const {
  if (cx_.cols() > state_dim) {
    return "LinearConstraint: cx has " + std::to_string(cx_.cols()) +
           " columns, the state has " + std::to_string(state_dim);
  }
  if (cu_.cols() > control_dim) {
    if (control_dim == 0) {
      return "LinearConstraint: depends on u but is a terminal constraint (x_T only)";
    }
    return "LinearConstraint: cu has " + std::to_string(cu_.cols()) +
           " columns, the control has " + std::to_string(control_dim);
  }
  return {};
}

std::unique_ptr<Constraint> LinearConstraint::clone() const {
  return std::make_unique<LinearConstraint>(*this);
}

namespace {

// Rows +e_i' v <= hi_i and -e_i' v <= -lo_i for the finite bounds.
void bound_rows(const Eigen::Ref<const Eigen::VectorXd>& lo,
                const Eigen::Ref<const Eigen::VectorXd>& hi,
                const char* what,
                Eigen::MatrixXd* rows,
                Eigen::VectorXd* d) {
  if (lo.size() != hi.size() || lo.size() == 0) {
    throw std::invalid_argument(std::string(what) + ": lower bounds have " +
                                std::to_string(lo.size()) + " entries, upper bounds " +
                                std::to_string(hi.size()) + " (must be equal and >= 1)");
  }
  const Eigen::Index k = lo.size();
  int count = 0;
  for (Eigen::Index i = 0; i < k; ++i) {
    if (std::isnan(lo[i]) || std::isnan(hi[i])) {
      throw std::invalid_argument(std::string(what) + "[" + std::to_string(i) + "]: NaN bound");
    }
    if (lo[i] > hi[i]) {
      throw std::invalid_argument(std::string(what) + "[" + std::to_string(i) +
                                  "]: lower bound " + std::to_string(lo[i]) +
                                  " > upper bound " + std::to_string(hi[i]));
    }
    count += std::isfinite(hi[i]) ? 1 : 0;
    count += std::isfinite(lo[i]) ? 1 : 0;
  }
  if (count == 0) throw std::invalid_argument(std::string(what) + ": no finite bound");
  rows->setZero(count, k);
  d->resize(count);
  int r = 0;
  for (Eigen::Index i = 0; i < k; ++i) {
    if (std::isfinite(hi[i])) {
      (*rows)(r, i) = 1.0;
      (*d)[r++] = hi[i];
    }
    if (std::isfinite(lo[i])) {
      (*rows)(r, i) = -1.0;
      (*d)[r++] = -lo[i];
    }
  }
}

}  // namespace

std::unique_ptr<Constraint> state_bounds(const Eigen::Ref<const Eigen::VectorXd>& x_min,
                                         const Eigen::Ref<const Eigen::VectorXd>& x_max) {
  Eigen::MatrixXd rows;
  Eigen::VectorXd d;
  bound_rows(x_min, x_max, "state_bounds", &rows, &d);
  return std::make_unique<LinearConstraint>(std::move(rows), Eigen::MatrixXd(d.size(), 0), d,
                                            ConstraintKind::kInequality);
}

std::unique_ptr<Constraint> control_bounds(const Eigen::Ref<const Eigen::VectorXd>& u_min,
                                           const Eigen::Ref<const Eigen::VectorXd>& u_max) {
  Eigen::MatrixXd rows;
  Eigen::VectorXd d;
  bound_rows(u_min, u_max, "control_bounds", &rows, &d);
  return std::make_unique<LinearConstraint>(Eigen::MatrixXd(d.size(), 0), std::move(rows), d,
                                            ConstraintKind::kInequality);
}

// ---- Constraints -----------------------------------------------------------------------------

Constraints& Constraints::add_stage(std::unique_ptr<Constraint> constraint, int first_step) {
  if (!constraint) throw std::invalid_argument("Constraints::add_stage: null constraint");
  if (constraint->dim() < 1) throw std::invalid_argument("Constraints::add_stage: dim() < 1");
  if (first_step < 0) {
    throw std::invalid_argument("Constraints::add_stage: first_step = " +
                                std::to_string(first_step) + ": must be >= 0");
  }
  stage_.push_back(std::move(constraint));
  first_steps_.push_back(first_step);
  return *this;
}

Constraints& Constraints::add_terminal(std::unique_ptr<Constraint> constraint) {
  if (!constraint) throw std::invalid_argument("Constraints::add_terminal: null constraint");
  if (constraint->dim() < 1) throw std::invalid_argument("Constraints::add_terminal: dim() < 1");
  terminal_.push_back(std::move(constraint));
  return *this;
}

const Constraint& Constraints::at(int t, int horizon, int i) const {
  return t < horizon ? stage_[i] : terminal_[i];
}

bool Constraints::applies(int t, int horizon, int i) const {
  return t >= horizon || t >= first_steps_[i];
}

int Constraints::max_dim() const {
  int p = 0;
  for (const auto& c : stage_) p = std::max(p, c->dim());
  for (const auto& c : terminal_) p = std::max(p, c->dim());
  return p;
}

std::string Constraints::validate(const Problem& problem) const {
  std::string lines;
  auto add = [&lines](const std::string& line) {
    if (!lines.empty()) lines += '\n';
    lines += line;
  };
  for (int i = 0; i < num_stage(); ++i) {
    const std::string prefix = "stage[" + std::to_string(i) + "]: ";
    const std::string e = stage_[i].validate(problem.state_dim(), problem.control_dim());
    if (!e.empty()) add(prefix + e);
    if (first_steps_[i] >= problem.horizon()) {
      add(prefix + "first_step = " + std::to_string(first_steps_[i]) +
          ": must be < T = " + std::to_string(problem.horizon()));
    }
  }
  for (int i = 0; i < num_terminal(); ++i) {
    const std::string e = terminal_[i].validate(problem.state_dim(), 0);
    if (!e.empty()) add("terminal[" + std::to_string(i) + "]: " + e);
  }
  return lines;
}

double Constraints::max_violation(const StateTrajectory& x, const ControlTrajectory& u) const {
  const int T = static_cast<int>(u.cols());
  Eigen::VectorXd c(std::max(1, max_dim()));
  double worst = 0.0;
  for (int t = 0; t <= T; ++t) {
    for (int i = 0; i < num_at(t, T); ++i) {
      if (!applies(t, T, i)) continue;
      const Constraint& con = at(t, T, i);
      auto ci = c.head(con.dim());
      if (t < T) {
        con.values(t, x.col(t), u.col(t), ci);
      } else {
        con.values(t, x.col(t), u.col(0).head(0), ci);
      }
      for (Eigen::Index r = 0; r < ci.size(); ++r) {
        if (!std::isfinite(ci[r])) return std::numeric_limits<double>::infinity();
        const double v = con.kind() == ConstraintKind::kEquality ? std::abs(ci[r])
                                                                   : std::max(0.0, ci[r]);
        worst = std::max(worst, v);
      }
    }
  }
  return worst;
}

// ---- ConstraintValues ------------------------------------------------------------------------

ConstraintValues::ConstraintValues(const Constraints& constraints, int horizon)
    : horizon_(horizon) {
  for (int i = 0; i < constraints.num_stage(); ++i) {
    stage_offsets_.push_back(stage_block_);
    stage_dims_.push_back(constraints.stage(i).dim());
    stage_block_ += constraints.stage(i).dim();
  }
  int terminal_block = 0;
  for (int i = 0; i < constraints.num_terminal(); ++i) {
    terminal_offsets_.push_back(terminal_block);
    terminal_dims_.push_back(constraints.terminal(i).dim());
    terminal_block += constraints.terminal(i).dim();
  }
  values_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(stage_block_) * horizon + terminal_block);
}

Eigen::Index ConstraintValues::offset(int t, int i) const {
  TRON_ASSERT(t >= 0 && t <= horizon_);
  if (t < horizon_) return static_cast<Eigen::Index>(t) * stage_block_ + stage_offsets_[i];
  return static_cast<Eigen::Index>(horizon_) * stage_block_ + terminal_offsets_[i];
}

Eigen::Ref<Eigen::VectorXd> ConstraintValues::at(int t, int i) {
  return values_.segment(offset(t, i), t < horizon_ ? stage_dims_[i] : terminal_dims_[i]);
}

Eigen::Ref<const Eigen::VectorXd> ConstraintValues::at(int t, int i) const {
  return values_.segment(offset(t, i), t < horizon_ ? stage_dims_[i] : terminal_dims_[i]);
}

// ---- exact penalties -------------------------------------------------------------------------

namespace {

// weight max(0, c_r) or weight |h_r| as a 2-piece max-term over a clone of the constraint.
// The constraint's Jacobians need p x n scratch: kept here (not shared between threads).
class ConstraintPenaltyTerm final : public MaxTerm {
 public:
  ConstraintPenaltyTerm(const Constraint& constraint, int row, double weight, int first_step)
      : constraint_(constraint.clone()),
        row_(row),
        weight_(weight),
        first_step_(first_step),
        equality_(constraint.kind() == ConstraintKind::kEquality),
        c_(constraint.dim()),
        w_(Eigen::VectorXd::Zero(constraint.dim())) {}

  ConstraintPenaltyTerm(const ConstraintPenaltyTerm& o)
      : MaxTerm(o),
        constraint_(o.constraint_->clone()),
        row_(o.row_),
        weight_(o.weight_),
        first_step_(o.first_step_),
        equality_(o.equality_),
        c_(o.c_),
        cx_(o.cx_),
        cu_(o.cu_),
        w_(o.w_) {}

  int num_pieces() const override { return 2; }

  void values(int t,
              const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& u,
              Eigen::Ref<Eigen::VectorXd> g) const override {
    if (t < first_step_) {
      g.setZero();
      return;
    }
    constraint_->values(t, x, u, c_);
    set_pieces(c_[row_], g);
  }

  void jacobians(int t,
                 const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u,
                 Eigen::Ref<Eigen::VectorXd> g,
                 Eigen::Ref<Eigen::MatrixXd> gx,
                 Eigen::Ref<Eigen::MatrixXd> gu) const override {
    gx.setZero();
    gu.setZero();
    if (t < first_step_) {
      g.setZero();
      return;
    }
    size_scratch(x.size(), u.size());
    auto cu = cu_.leftCols(u.size());
    constraint_->jacobians(t, x, u, c_, cx_, cu);
    set_pieces(c_[row_], g);
    if (equality_) {
      gx.col(0) = weight_ * cx_.row(row_).transpose();
      gx.col(1) = -weight_ * cx_.row(row_).transpose();
      if (u.size() > 0) {
        gu.col(0) = weight_ * cu.row(row_).transpose();
        gu.col(1) = -weight_ * cu.row(row_).transpose();
      }
    } else {
      gx.col(1) = weight_ * cx_.row(row_).transpose();
      if (u.size() > 0) gu.col(1) = weight_ * cu.row(row_).transpose();
    }
  }

  void add_weighted_hessians(int t,
                             const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>& u,
                             const Eigen::Ref<const Eigen::VectorXd>& w,
                             Eigen::Ref<Eigen::MatrixXd> lxx,
                             Eigen::Ref<Eigen::MatrixXd> lux,
                             Eigen::Ref<Eigen::MatrixXd> luu) const override {
    if (t < first_step_ || constraint_->is_affine()) return;
    w_.setZero();
    w_[row_] = weight_ * (equality_ ? w[0] - w[1] : w[1]);
    constraint_->add_weighted_hessians(t, x, u, w_, lxx, lux, luu);
  }

  bool is_affine() const override { return constraint_->is_affine(); }

  // Called once by the Problem constructor: also sizes the Jacobian scratch.
  [[nodiscard]] std::string validate(int state_dim, int control_dim, int) const override {
    size_scratch(state_dim, control_dim);
    return constraint_->validate(state_dim, control_dim);
  }

  std::unique_ptr<MaxTerm> clone() const override {
    return std::make_unique<ConstraintPenaltyTerm>(*this);
  }

 private:
  void set_pieces(double value, Eigen::Ref<Eigen::VectorXd> g) const {
    if (equality_) {
      g[0] = weight_ * value;
      g[1] = -weight_ * value;
    } else {
      g[0] = 0.0;
      g[1] = weight_ * value;
    }
  }
  // Sized on first use for the problem's n and m (then never again).
  void size_scratch(Eigen::Index n, Eigen::Index m) const {
    const Eigen::Index p = c_.size();
    if (cx_.rows() != p || cx_.cols() != n) cx_.resize(p, n);
    if (cu_.rows() != p || cu_.cols() < m) cu_.resize(p, m);
  }

  std::unique_ptr<Constraint> constraint_;
  int row_;
  double weight_;
  int first_step_;
  bool equality_;
  mutable Eigen::VectorXd c_;
  mutable Eigen::MatrixXd cx_, cu_;
  mutable Eigen::VectorXd w_;
};

}  // namespace

std::unique_ptr<MaxTerm> exact_penalty(const Constraint& constraint,
                                       int row,
                                       double weight,
                                       int first_step) {
  if (row < 0 || row >= constraint.dim()) {
    throw std::invalid_argument("exact_penalty: row = " + std::to_string(row) +
                                ": must lie in [0, " + std::to_string(constraint.dim()) + ")");
  }
  if (!std::isfinite(weight) || weight < 0.0) {
    throw std::invalid_argument("exact_penalty: weight = " + std::to_string(weight) +
                                ": must be finite and >= 0");
  }
  if (first_step < 0) throw std::invalid_argument("exact_penalty: first_step must be >= 0");
  return std::make_unique<ConstraintPenaltyTerm>(constraint, row, weight, first_step);
}

void add_exact_penalties(const Constraints& constraints, double weight, Cost& stage, Cost& terminal) {
  for (int i = 0; i < constraints.num_stage(); ++i) {
    for (int r = 0; r < constraints.stage(i).dim(); ++r) {
      stage.add_max_term(exact_penalty(constraints.stage(i), r, weight,
                                       constraints.stage_first_step(i)));
    }
  }
  for (int i = 0; i < constraints.num_terminal(); ++i) {
    for (int r = 0; r < constraints.terminal(i).dim(); ++r) {
      terminal.add_max_term(exact_penalty(constraints.terminal(i), r, weight));
    }
  }
}

}  // namespace tron::ocp
