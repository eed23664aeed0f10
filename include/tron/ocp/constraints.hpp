// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Side constraints of a trajectory problem (paper section 7, "constraints"): inequalities
// c_t(x_t, u_t) <= 0 and equalities h_t(x_t, u_t) = 0, per stage (t = first_step..T-1) and at
// the terminal state (t = T, no control). Written once as templates on the scalar type with
// exact derivatives by automatic differentiation (ocp/autodiff_constraint.hpp), or analytic; plus linear constraints, state
// and control bounds, and the exact-penalty max-terms w max(0, c) that TRON handles natively.
// The augmented Lagrangian solver (solvers/augmented_lagrangian.hpp) enforces them.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "tron/ocp/cost.hpp"
#include "tron/ocp/detail/clone_vector.hpp"
#include "tron/ocp/problem.hpp"

namespace tron::ocp {

/// Whether every row of a constraint is c <= 0 or h = 0.
enum class ConstraintKind { kInequality, kEquality };

/// A vector constraint of `dim()` rows at one step: c(t, x, u) <= 0 (kInequality) or
/// h(t, x, u) = 0 (kEquality). At the terminal step u has size 0 and t = T.
/// Implementations must not allocate in values(), jacobians() or add_weighted_hessians().
class Constraint {
 public:
  virtual ~Constraint() = default;

  /// Number of rows p >= 1 (the same at every step).
  virtual int dim() const = 0;
  virtual ConstraintKind kind() const = 0;

  /// c (p) = the constraint values at (x, u).
  virtual void values(int t,
                      const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> c) const = 0;

  /// c (p) = values; cx (p x n) = dc/dx; cu (p x m, m = u.size(), 0 at the terminal step).
  virtual void jacobians(int t,
                         const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& u,
                         Eigen::Ref<Eigen::VectorXd> c,
                         Eigen::Ref<Eigen::MatrixXd> cx,
                         Eigen::Ref<Eigen::MatrixXd> cu) const = 0;

  /// Adds sum_r w_r hess c_r(x, u) into lxx (n x n), lux (m x n), luu (m x m).
  /// Default (affine rows): adds nothing.
  virtual void add_weighted_hessians(int t,
                                     const Eigen::Ref<const Eigen::VectorXd>& x,
                                     const Eigen::Ref<const Eigen::VectorXd>& u,
                                     const Eigen::Ref<const Eigen::VectorXd>& w,
                                     Eigen::Ref<Eigen::MatrixXd> lxx,
                                     Eigen::Ref<Eigen::MatrixXd> lux,
                                     Eigen::Ref<Eigen::MatrixXd> luu) const;

  /// True when every row is affine in (x, u). Default: false.
  virtual bool is_affine() const { return false; }

  /// Empty when the constraint accepts x of size `state_dim` and u of size `control_dim`
  /// (0 at the terminal step); else a one-line reason. Default: accepts everything.
  [[nodiscard]] virtual std::string validate(int state_dim, int control_dim) const;

  virtual std::unique_ptr<Constraint> clone() const = 0;
};

/// Affine rows `cx x + cu u + d0 <= d` written as c = cx x + cu u - d <= 0 (or = 0).
/// cx is p x (<= n) columns (0 columns: no dependence on x), cu is p x (<= m) columns (0 for a
/// terminal constraint), d has p entries. Missing columns are zero. No method allocates.
class LinearConstraint final : public Constraint {
 public:
  /// Throws std::invalid_argument naming the argument on mismatched rows, p = 0, or
  /// non-finite entries.
  LinearConstraint(Eigen::MatrixXd cx, Eigen::MatrixXd cu, Eigen::VectorXd d, ConstraintKind kind);

  int dim() const override { return static_cast<int>(d_.size()); }
  ConstraintKind kind() const override { return kind_; }
  void values(int t,
              const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& u,
              Eigen::Ref<Eigen::VectorXd> c) const override;
  void jacobians(int t,
                 const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u,
                 Eigen::Ref<Eigen::VectorXd> c,
                 Eigen::Ref<Eigen::MatrixXd> cx,
                 Eigen::Ref<Eigen::MatrixXd> cu) const override;
  bool is_affine() const override { return true; }
  [[nodiscard]] std::string validate(int state_dim, int control_dim) const override;
  std::unique_ptr<Constraint> clone() const override;

  const Eigen::MatrixXd& cx() const { return cx_; }
  const Eigen::MatrixXd& cu() const { return cu_; }
  const Eigen::VectorXd& d() const { return d_; }

 private:
  Eigen::MatrixXd cx_, cu_;
  Eigen::VectorXd d_;
  ConstraintKind kind_;
};

/// x_min <= x <= x_max as a LinearConstraint with one row per finite bound (entries may be
/// -inf / +inf: no row). Throws std::invalid_argument when sizes differ, an entry is NaN, a
/// lower bound exceeds its upper bound, or no bound is finite.
std::unique_ptr<Constraint> state_bounds(const Eigen::Ref<const Eigen::VectorXd>& x_min,
                                         const Eigen::Ref<const Eigen::VectorXd>& x_max);

/// u_min <= u <= u_max as a LinearConstraint on the controls (as state_bounds; the state size
/// is taken from the problem, the rows have no x part). Prefer Problem::set_control_bounds
/// when the solver handles bounds in its backward pass; this form suits any solver.
std::unique_ptr<Constraint> control_bounds(const Eigen::Ref<const Eigen::VectorXd>& u_min,
                                           const Eigen::Ref<const Eigen::VectorXd>& u_max);

/// The side constraints of a problem: stage constraints, each applied at t = first_step..T-1
/// to (x_t, u_t), and terminal constraints at t = T on x_T. A value type (deep copies).
///
/// Example (the unicycle must reach the goal exactly and stay out of a disc):
/// \code
///   tron::ocp::Constraints constraints;
///   constraints.add_terminal(tron::ocp::make_autodiff_equality<3, 0, 2>(
///       [](const auto& x, const auto&, auto& h) { h << x[0] - 1.0, x[1] - 1.0; }));
///   constraints.add_stage(tron::ocp::make_autodiff_inequality<3, 0, 1>(
///       [](const auto& x, const auto&, auto& c) {
///         using std::sqrt;
///         c[0] = 0.3 - sqrt((x[0] - 0.5) * (x[0] - 0.5) + (x[1] - 0.5) * (x[1] - 0.5));
///       }), 1);  // on x_1 .. x_{T-1}: x_0 is fixed
/// \endcode
class Constraints {
 public:
  Constraints() = default;
  Constraints(const Constraints&) = default;
  Constraints& operator=(const Constraints&) = default;
  Constraints(Constraints&&) noexcept = default;
  Constraints& operator=(Constraints&&) noexcept = default;

  /// Adds a stage constraint applied at t = first_step..T-1 (first_step >= 0; 1 skips the fixed
  /// x_0, as state bounds should). Throws std::invalid_argument on null, dim() < 1 or
  /// first_step < 0.
  Constraints& add_stage(std::unique_ptr<Constraint> constraint, int first_step = 0);
  /// Adds a terminal constraint on x_T (u has size 0 there).
  Constraints& add_terminal(std::unique_ptr<Constraint> constraint);

  int num_stage() const { return stage_.size(); }
  int num_terminal() const { return terminal_.size(); }
  const Constraint& stage(int i) const { return stage_[i]; }
  int stage_first_step(int i) const { return first_steps_[i]; }
  const Constraint& terminal(int i) const { return terminal_[i]; }
  bool empty() const { return stage_.empty() && terminal_.empty(); }

  /// Number of constraints at step t (stage constraints for t < T, terminal ones for t = T).
  int num_at(int t, int horizon) const { return t < horizon ? num_stage() : num_terminal(); }
  /// Constraint i of step t and whether it applies there (stage first_step).
  const Constraint& at(int t, int horizon, int i) const;
  bool applies(int t, int horizon, int i) const;
  /// Largest dim() over every constraint (0 when empty).
  int max_dim() const;

  /// Empty when every constraint accepts the problem's sizes and first steps are < T; else
  /// one line per problem, prefixed `stage[i]: ` or `terminal[i]: `.
  [[nodiscard]] std::string validate(const Problem& problem) const;

  /// max over every step and row of max(0, c) (inequalities) and |h| (equalities) at (x, u)
  /// (x: n x (T+1), u: m x T); 0 when there is no constraint, +inf when a value is not finite.
  /// Allocates scratch of size max_dim().
  double max_violation(const StateTrajectory& x, const ControlTrajectory& u) const;

 private:
  detail::CloneVector<Constraint> stage_;
  std::vector<int> first_steps_;  ///< of stage_[i]
  detail::CloneVector<Constraint> terminal_;
};

/// One value per (step, constraint, row) of a Constraints set for a horizon T: the layout of
/// multipliers, penalties and constraint values. Stage blocks t = 0..T-1 (every stage
/// constraint, also at steps where it does not apply: those entries stay 0), then the terminal.
class ConstraintValues {
 public:
  ConstraintValues() = default;
  ConstraintValues(const Constraints& constraints, int horizon);

  int horizon() const { return horizon_; }
  /// The rows of constraint i at step t, writable.
  Eigen::Ref<Eigen::VectorXd> at(int t, int i);
  Eigen::Ref<const Eigen::VectorXd> at(int t, int i) const;
  const Eigen::VectorXd& flat() const { return values_; }
  Eigen::VectorXd& flat() { return values_; }

 private:
  Eigen::Index offset(int t, int i) const;
  int horizon_ = 0;
  int stage_block_ = 0;
  std::vector<int> stage_offsets_, stage_dims_, terminal_offsets_, terminal_dims_;
  Eigen::VectorXd values_;
};

/// Exact penalty of one row of a constraint as a max-term: weight * max(0, c_row) for an
/// inequality (pieces (0, w c)), weight * |h_row| for an equality (pieces (w h, -w h)); zero
/// before `first_step`. For weight above the row's optimal multiplier, the minimisers of the
/// penalised problem satisfy the constraint exactly (Han & Mangasarian); TRON handles the term
/// like any other max-term. Throws std::invalid_argument for a bad row or weight < 0.
std::unique_ptr<MaxTerm> exact_penalty(const Constraint& constraint,
                                       int row,
                                       double weight,
                                       int first_step = 0);

/// Adds exact_penalty(c, r, weight) for every row of every constraint: stage constraints to
/// `stage`, terminal ones to `terminal`.
void add_exact_penalties(const Constraints& constraints, double weight, Cost& stage, Cost& terminal);

}  // namespace tron::ocp
