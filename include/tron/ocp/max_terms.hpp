// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Max-terms with affine pieces, g_j(x, u) = ax_j'x + au_j'u + b_j, and the ready-made terms
// built from them: |u_i|, |x_i|, L1 norms as sums of such terms, hinges max(0, h); and the
// hinge of a disc obstacle's penetration, with analytic derivatives.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "tron/ocp/cost.hpp"

namespace tron::ocp {

/// max_j (ax_j'x + au_j'u + b_j), j = 1..K, K >= 2: a max of affine pieces (is_affine()).
///
/// `ax` is (rows <= n) x K with column j = ax_j, `au` is (rows <= m) x K, `b` has K entries.
/// Rows beyond those given are zero: `ax` with 0 rows means no dependence on x, and a term
/// whose `au` has 0 rows may be used as a terminal term. Sizes against the problem are checked
/// by validate() when the Problem is built. No method allocates.
class AffineMaxTerm final : public MaxTerm {
 public:
  /// Throws std::invalid_argument naming the field when K < 2, the column counts differ from
  /// b's size (an empty matrix stands for 0 x K) or an entry is not finite.
  AffineMaxTerm(Eigen::MatrixXd ax, Eigen::MatrixXd au, Eigen::VectorXd b);

  int num_pieces() const override { return static_cast<int>(b_.size()); }

  void values(int t,
              const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& u,
              Eigen::Ref<Eigen::VectorXd> g) const override;

  void jacobians(int t,
                 const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u,
                 Eigen::Ref<Eigen::VectorXd> g,
                 Eigen::Ref<Eigen::MatrixXd> gx,
                 Eigen::Ref<Eigen::MatrixXd> gu) const override;

  bool is_affine() const override { return true; }

  /// True for w |u_i| written as max(w u_i, -w u_i), w > 0: K = 2, b = 0, ax = 0, and au has
  /// one non-zero row i with au(i, 0) = -au(i, 1) > 0.
  bool is_control_l1(int* control_index, double* weight) const override;

  [[nodiscard]] std::string validate(int state_dim, int control_dim, int last_step) const override;

  std::unique_ptr<MaxTerm> clone() const override;

  const Eigen::MatrixXd& ax() const { return ax_; }
  const Eigen::MatrixXd& au() const { return au_; }
  const Eigen::VectorXd& b() const { return b_; }

 private:
  Eigen::MatrixXd ax_;
  Eigen::MatrixXd au_;
  Eigen::VectorXd b_;
};

/// weight * |u_index| = max(weight u_i, -weight u_i); is_control_l1() reports it.
/// Throws std::invalid_argument for index < 0 or weight < 0 / non-finite.
std::unique_ptr<MaxTerm> abs_control(int index, double weight = 1.0);

/// weight * |x_index| = max(weight x_i, -weight x_i); valid in stage and terminal costs.
std::unique_ptr<MaxTerm> abs_state(int index, double weight = 1.0);

/// sum_i weights_i |u_i| as one abs_control term per non-zero weight (zero weights add no
/// term). Throws std::invalid_argument naming the entry for a negative or non-finite weight.
std::vector<std::unique_ptr<MaxTerm>> l1_controls(const Eigen::Ref<const Eigen::VectorXd>& weights);

/// sum_i weights_i |x_i|, as l1_controls.
std::vector<std::unique_ptr<MaxTerm>> l1_states(const Eigen::Ref<const Eigen::VectorXd>& weights);

/// weight * max(0, h) with the affine h(x, u) = ax'x + au'u + b (ax: <= n entries, au: <= m
/// entries, missing entries zero; au empty for a terminal term). weight >= 0. Pieces: (0, h).
/// For a hinge on a nonlinear h (e.g. an obstacle's signed distance) use AutoDiffMaxTerm.
std::unique_ptr<MaxTerm> hinge(const Eigen::Ref<const Eigen::VectorXd>& ax,
                               const Eigen::Ref<const Eigen::VectorXd>& au,
                               double b,
                               double weight = 1.0);

/// weight * max(0, radius - |p - centre|) with p = (x_ix, x_iy): how deep the point p (e.g. a
/// round robot's centre) is inside the disc of `radius` around `centre` (an obstacle inflated by
/// the robot's radius), hinged, i.e. the hinge of minus the signed distance of p to the disc.
/// Pieces (0, weight (radius - |p - centre|)), with exact Jacobians and piece Hessians
/// (-weight (I - n n') / |p - centre|, n the unit vector from the centre: the piece is concave).
/// At p = centre, where the distance is not differentiable, the gradient and Hessian are taken
/// as zero. Depends on x only (valid in stage and terminal costs); no method allocates.
/// An analytic alternative to the same term through AutoDiffMaxTerm, about ten times cheaper.
class DiscHinge final : public MaxTerm {
 public:
  /// Throws std::invalid_argument naming the field when ix or iy < 0, ix == iy, the centre is
  /// not finite, radius < 0 or weight < 0 (or either not finite).
  DiscHinge(int ix, int iy, const Eigen::Vector2d& centre, double radius, double weight = 1.0);

  int num_pieces() const override { return 2; }

  void values(int t,
              const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& u,
              Eigen::Ref<Eigen::VectorXd> g) const override;

  void jacobians(int t,
                 const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u,
                 Eigen::Ref<Eigen::VectorXd> g,
                 Eigen::Ref<Eigen::MatrixXd> gx,
                 Eigen::Ref<Eigen::MatrixXd> gu) const override;

  void add_weighted_hessians(int t,
                             const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>& u,
                             const Eigen::Ref<const Eigen::VectorXd>& w,
                             Eigen::Ref<Eigen::MatrixXd> lxx,
                             Eigen::Ref<Eigen::MatrixXd> lux,
                             Eigen::Ref<Eigen::MatrixXd> luu) const override;

  /// Rejects a state of size <= max(ix, iy).
  [[nodiscard]] std::string validate(int state_dim, int control_dim, int last_step) const override;

  std::unique_ptr<MaxTerm> clone() const override;

  /// |p - centre| - radius: the signed distance of p to the disc (negative inside).
  double clearance(const Eigen::Ref<const Eigen::VectorXd>& x) const;

  int ix() const { return ix_; }
  int iy() const { return iy_; }
  const Eigen::Vector2d& centre() const { return centre_; }
  double radius() const { return radius_; }
  double weight() const { return weight_; }

 private:
  int ix_, iy_;
  Eigen::Vector2d centre_;
  double radius_;
  double weight_;
};

/// std::make_unique<DiscHinge>(ix, iy, centre, radius, weight).
std::unique_ptr<MaxTerm> disc_hinge(int ix, int iy, const Eigen::Vector2d& centre, double radius,
                                    double weight = 1.0);

}  // namespace tron::ocp
