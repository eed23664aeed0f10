// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// A stage or terminal cost l_t(x, u) = f_t(x, u) + sum_i max_j g_tij(x, u) (paper eq. 14):
// a smooth part and any number of max-terms, each with K >= 2 smooth pieces. The terminal cost
// uses the same interfaces with a control of size 0.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "tron/ocp/detail/clone_vector.hpp"

namespace tron::ocp {

/// The smooth part f_t(x, u) of a cost, with gradient and Hessian.
/// Implementations must not allocate in value() or add_derivatives().
class SmoothCost {
 public:
  virtual ~SmoothCost() = default;

  /// f_t(x, u). For the terminal cost u has size 0 and t = T.
  virtual double value(int t,
                       const Eigen::Ref<const Eigen::VectorXd>& x,
                       const Eigen::Ref<const Eigen::VectorXd>& u) const = 0;

  /// Adds the derivatives of f_t at (x, u): lx (n) += df/dx, lu (m) += df/du,
  /// lxx (n x n), lux (m x n), luu (m x m) += second derivatives. Returns f_t(x, u).
  virtual double add_derivatives(int t,
                                 const Eigen::Ref<const Eigen::VectorXd>& x,
                                 const Eigen::Ref<const Eigen::VectorXd>& u,
                                 Eigen::Ref<Eigen::VectorXd> lx,
                                 Eigen::Ref<Eigen::VectorXd> lu,
                                 Eigen::Ref<Eigen::MatrixXd> lxx,
                                 Eigen::Ref<Eigen::MatrixXd> lux,
                                 Eigen::Ref<Eigen::MatrixXd> luu) const = 0;

  /// True when f_t is a convex quadratic in (x, u) (its Hessian is constant and PSD), so the
  /// certificate of TRON-iLQR is exact. Default: false.
  virtual bool is_convex_quadratic() const { return false; }

  /// Empty when this cost can be evaluated on x of size `state_dim` and u of size
  /// `control_dim` (0 for a terminal cost) at every step t = 0..last_step; else a one-line
  /// reason naming the offending field. Called once by the Problem constructor, never in a loop.
  /// Default: accepts everything.
  [[nodiscard]] virtual std::string validate(int state_dim, int control_dim, int last_step) const;

  virtual std::unique_ptr<SmoothCost> clone() const = 0;
};

/// One max-term max_j g_j(x, u), j = 1..K, K >= 2, of a stage or terminal cost.
/// Implementations must not allocate in any method.
class MaxTerm {
 public:
  virtual ~MaxTerm() = default;

  /// Number of pieces K >= 2 (the same at every time step).
  virtual int num_pieces() const = 0;

  /// g (K) = piece values g_j(x, u).
  virtual void values(int t,
                      const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u,
                      Eigen::Ref<Eigen::VectorXd> g) const = 0;

  /// g (K) = piece values; gx (n x K) column j = dg_j/dx; gu (m x K) column j = dg_j/du.
  virtual void jacobians(int t,
                         const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& u,
                         Eigen::Ref<Eigen::VectorXd> g,
                         Eigen::Ref<Eigen::MatrixXd> gx,
                         Eigen::Ref<Eigen::MatrixXd> gu) const = 0;

  /// Adds sum_j w_j hess g_j(x, u) into lxx (n x n), lux (m x n), luu (m x m).
  /// Default (affine pieces): adds nothing.
  virtual void add_weighted_hessians(int t,
                                     const Eigen::Ref<const Eigen::VectorXd>& x,
                                     const Eigen::Ref<const Eigen::VectorXd>& u,
                                     const Eigen::Ref<const Eigen::VectorXd>& w,
                                     Eigen::Ref<Eigen::MatrixXd> lxx,
                                     Eigen::Ref<Eigen::MatrixXd> lux,
                                     Eigen::Ref<Eigen::MatrixXd> luu) const;

  /// True when every piece is affine in (x, u) (zero Hessians). Default: false.
  virtual bool is_affine() const { return false; }

  /// True when the term is c * |a' (x,u) + b| style "L1" on a single control component with
  /// pieces (+s, -s): lets ADMM recognise L1 terms. Returns the control index and weight.
  virtual bool is_control_l1(int* control_index, double* weight) const;

  /// As SmoothCost::validate: empty when the pieces accept x of size `state_dim` and u of size
  /// `control_dim` (0 for a terminal term: a piece depending on u is rejected) at every step
  /// t = 0..last_step. Default: accepts everything.
  [[nodiscard]] virtual std::string validate(int state_dim, int control_dim, int last_step) const;

  virtual std::unique_ptr<MaxTerm> clone() const = 0;
};

/// A cost: optional smooth part (null = 0) plus max-terms. A value type (deep copies).
class Cost {
 public:
  Cost() = default;
  Cost(const Cost& other);
  Cost& operator=(const Cost& other);
  Cost(Cost&&) noexcept = default;
  Cost& operator=(Cost&&) noexcept = default;

  /// Sets the smooth part (replaces any previous one).
  Cost& set_smooth(std::unique_ptr<SmoothCost> smooth);
  /// Appends a max-term; throws std::invalid_argument when it has fewer than 2 pieces.
  Cost& add_max_term(std::unique_ptr<MaxTerm> term);
  /// Appends every term of `terms` (e.g. from ocp::l1_controls()), as add_max_term.
  Cost& add_max_terms(std::vector<std::unique_ptr<MaxTerm>> terms);

  /// The true non-smooth value f_t(x, u) + sum_i max_j g_ij(x, u). `pieces` is scratch of size
  /// >= max_pieces() (no allocation here). For the terminal cost pass u of size 0.
  double value(int t,
               const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& u,
               Eigen::Ref<Eigen::VectorXd> pieces) const;

  /// Empty when the smooth part and every max-term accept the sizes (see
  /// SmoothCost::validate); else one line per problem, each prefixed by `name` and the part
  /// (`stage_cost.max_term[2]: ...`).
  [[nodiscard]] std::string validate(const std::string& name,
                                     int state_dim,
                                     int control_dim,
                                     int last_step) const;

  const SmoothCost* smooth() const { return smooth_.get(); }
  int num_max_terms() const { return max_terms_.size(); }
  const MaxTerm& max_term(int i) const { return max_terms_[i]; }
  /// Total number of pieces over all max-terms.
  int num_pieces() const;
  /// Largest K over the max-terms (0 when there are none).
  int max_pieces() const;

 private:
  std::unique_ptr<SmoothCost> smooth_;
  detail::CloneVector<MaxTerm> max_terms_;
};

}  // namespace tron::ocp
