// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Quadratic tracking cost (DESIGN.md section 4, no factor 1/2 unless a scale says so):
//   f_t(x, u) = s * [ (x - xr_t)'Q(x - xr_t) + (u - ur_t)'R(u - ur_t)
//                     + 2 (u - ur_t)'N(x - xr_t) + q'x + r'u ],
// with constant or per-step references xr_t, ur_t (a reference trajectory: a time-varying cost).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "tron/ocp/cost.hpp"

namespace tron::ocp {

/// A quadratic smooth cost with analytic derivatives; convex (is_convex_quadratic()) when its
/// Hessian 2 s [[Q, N'], [N, R]] is positive semi-definite.
///
/// The default scale s = 1 matches the linear problem format (no 1/2); set_scale(0.5) gives
/// the "1/2 x'Qx" convention of the paper's needle and satellite tasks. Q, R and N are
/// symmetrised ((Q + Q')/2; the value is unchanged). Every setter validates its argument and
/// throws std::invalid_argument naming it; sizes against the problem are checked by validate()
/// when the Problem is built.
///
/// Example (terminal cost 1/2 (x - g)'Q(x - g) and a stage cost tracking a reference):
/// \code
///   auto terminal = std::make_unique<QuadraticCost>(100.0 * Eigen::MatrixXd::Identity(6, 6));
///   terminal->set_state_reference(goal).set_scale(0.5);
///   auto stage = std::make_unique<QuadraticCost>(Q, R);
///   stage->set_state_reference(x_refs);   // n x T: column t is the reference at step t
/// \endcode
/// value(), add_derivatives() and write_derivatives() allocate nothing (O(n^2 + m^2 + nm)
/// flops).
class QuadraticCost final : public SmoothCost {
 public:
  /// How Q and R are applied (detected at construction): skipped, diagonal or dense.
  enum class Structure { kZero, kDiagonal, kDense };

  /// A stage cost with state weight Q (n x n) and control weight R (m x m).
  QuadraticCost(Eigen::MatrixXd Q, Eigen::MatrixXd R);
  /// A terminal cost (no control part): state weight Q (n x n).
  explicit QuadraticCost(Eigen::MatrixXd Q);

  /// State reference: n x 1 (constant) or n x K with column t used at step t (K must exceed
  /// every step the cost is evaluated at: >= T for a stage cost, >= T+1 for a terminal one, so
  /// one n x (T+1) trajectory serves both). Default: 0.
  QuadraticCost& set_state_reference(Eigen::MatrixXd x_ref);
  /// Control reference: m x 1 or m x K, as set_state_reference. Default: 0.
  QuadraticCost& set_control_reference(Eigen::MatrixXd u_ref);
  /// Cross weight N (m x n) of the term 2 (u - ur)'N(x - xr). Default: none.
  QuadraticCost& set_cross(Eigen::MatrixXd N);
  /// Linear terms q'x (q: n) + r'u (r: m; empty for a terminal cost). Default: none.
  QuadraticCost& set_linear(Eigen::VectorXd q, Eigen::VectorXd r = Eigen::VectorXd());
  /// Overall factor s >= 0 (finite). Default 1; 0.5 for the 1/2 convention.
  QuadraticCost& set_scale(double scale);

  double value(int t,
               const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& u) const override;

  double add_derivatives(int t,
                         const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& u,
                         Eigen::Ref<Eigen::VectorXd> lx,
                         Eigen::Ref<Eigen::VectorXd> lu,
                         Eigen::Ref<Eigen::MatrixXd> lxx,
                         Eigen::Ref<Eigen::MatrixXd> lux,
                         Eigen::Ref<Eigen::MatrixXd> luu) const override;

  /// add_derivatives for blocks that hold nothing yet: lx, lu are overwritten with the gradient
  /// and, with `hessians`, lxx, lux, luu with the Hessian blocks 2 s Q, 2 s N, 2 s R, which are
  /// constant and so copied from a cache kept here (set_cross and set_scale renew it), not
  /// zeroed and re-added; without `hessians` lxx, lux, luu are left as they are. A cost without
  /// R (m = 0) accepts a control of any size m_t, giving lu = 0 (and lux, luu = 0). Returns
  /// f_t(x, u). The solvers' objectives call this at every step of every iteration
  /// (solvers::SmoothedObjective); it sums each (M d)_j in index order, so its last bits may
  /// differ from add_derivatives' for a dense Q, R or N.
  double write_derivatives(int t,
                           const Eigen::Ref<const Eigen::VectorXd>& x,
                           const Eigen::Ref<const Eigen::VectorXd>& u,
                           Eigen::Ref<Eigen::VectorXd> lx,
                           Eigen::Ref<Eigen::VectorXd> lu,
                           Eigen::Ref<Eigen::MatrixXd> lxx,
                           Eigen::Ref<Eigen::MatrixXd> lux,
                           Eigen::Ref<Eigen::MatrixXd> luu,
                           bool hessians) const;

  /// write_derivatives for a caller that holds the blocks as Refs already (an objective's own
  /// parameters): the same results, without copying the Refs into the call.
  double write_derivatives_to(int t,
                              const Eigen::Ref<const Eigen::VectorXd>& x,
                              const Eigen::Ref<const Eigen::VectorXd>& u,
                              Eigen::Ref<Eigen::VectorXd>& lx,
                              Eigen::Ref<Eigen::VectorXd>& lu,
                              Eigen::Ref<Eigen::MatrixXd>& lxx,
                              Eigen::Ref<Eigen::MatrixXd>& lux,
                              Eigen::Ref<Eigen::MatrixXd>& luu,
                              bool hessians) const;

  bool is_convex_quadratic() const override { return convex_; }

  [[nodiscard]] std::string validate(int state_dim, int control_dim, int last_step) const override;

  std::unique_ptr<SmoothCost> clone() const override;

  int state_dim() const { return static_cast<int>(Q_.rows()); }
  /// m, 0 for a terminal cost.
  int control_dim() const { return static_cast<int>(R_.rows()); }
  const Eigen::MatrixXd& Q() const { return Q_; }
  const Eigen::MatrixXd& R() const { return R_; }
  /// m x n; zero when no cross term was set.
  const Eigen::MatrixXd& N() const { return N_; }
  /// n x 1 or n x K.
  const Eigen::MatrixXd& state_reference() const { return x_ref_; }
  /// m x 1 or m x K.
  const Eigen::MatrixXd& control_reference() const { return u_ref_; }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& r() const { return r_; }
  double scale() const { return scale_; }

 private:
  // The Hessian cache and the convexity flag, after a change of Q, R, N or the scale.
  void update_curvature();
  // The body of add_derivatives (kWrite false; `hessians` is then true) and write_derivatives
  // (their own parameters by reference: no copies of the Refs).
  template <bool kWrite>
  double derivatives(int t,
                     const Eigen::Ref<const Eigen::VectorXd>& x,
                     const Eigen::Ref<const Eigen::VectorXd>& u,
                     Eigen::Ref<Eigen::VectorXd>& lx,
                     Eigen::Ref<Eigen::VectorXd>& lu,
                     Eigen::Ref<Eigen::MatrixXd>& lxx,
                     Eigen::Ref<Eigen::MatrixXd>& lux,
                     Eigen::Ref<Eigen::MatrixXd>& luu,
                     bool hessians) const;

  Eigen::MatrixXd Q_, R_, N_;
  Eigen::MatrixXd hxx_, hux_, huu_;  // 2 s Q, 2 s N, 2 s R (zero where Q, N or R is zero)
  Eigen::MatrixXd x_ref_, u_ref_;
  Eigen::VectorXd q_, r_;
  double scale_ = 1.0;
  Structure q_structure_ = Structure::kDense;
  Structure r_structure_ = Structure::kDense;
  bool has_cross_ = false;
  bool has_linear_ = false;
  bool convex_ = false;
};

}  // namespace tron::ocp
