// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The structured non-smooth objective of the paper's problem (B),
//   F(y) = f(y) + sum_{i=1}^M max_{j=1..K_i} g_ij(y),
// with f and every piece g_ij smooth (any M >= 0 terms, any K_i >= 2 pieces), and its smoothed
// counterpart L_eta(y, theta) = f(y) + sum_i eta log sum_j theta_ij exp(g_ij(y) / eta)
// (paper eq. 6), which TRON minimises by Newton's method between dual updates (eq. 5).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "tron/core/smooth_function.hpp"

namespace tron::core {

/// F(y) = f(y) + sum_i max_j g_ij(y) on R^n. Owns its functions; move-only.
///
/// Duals of all terms are stored flat: term i occupies entries
/// [piece_offset(i), piece_offset(i) + num_pieces(i)) of a vector of size total_pieces().
///
/// Example (lasso, f = |Xw - y|^2 / N, rho |w|_1 as max(rho w_i, -rho w_i)):
/// \code
///   tron::core::StructuredObjective F(n);
///   F.set_smooth(std::make_unique<tron::core::QuadraticFunction>(2 * A, -2 * b, c));
///   F.add_l1(Eigen::VectorXd::Constant(n, rho));
///   double value = F.value(w);
/// \endcode
class StructuredObjective {
 public:
  /// An objective of `dimension` >= 1 variables with f = 0 and no max-terms yet.
  /// Throws std::invalid_argument when dimension < 1.
  explicit StructuredObjective(int dimension);

  StructuredObjective(StructuredObjective&&) noexcept;
  StructuredObjective& operator=(StructuredObjective&&) noexcept;
  ~StructuredObjective();

  /// Sets the smooth part f (replacing the previous one). Throws std::invalid_argument for a
  /// null f or one of the wrong dimension.
  StructuredObjective& set_smooth(std::unique_ptr<SmoothFunction> f);

  /// Appends the term max_j pieces[j](y); returns its index i. Throws std::invalid_argument for
  /// fewer than 2 pieces, a null piece or one of the wrong dimension.
  int add_max_term(std::vector<std::unique_ptr<SmoothFunction>> pieces);

  /// Appends max_j (A.row(j) y + b_j) (A is K x n, b has K entries); returns its index.
  /// Throws std::invalid_argument for K < 2, mismatched sizes or non-finite entries.
  int add_affine_max_term(const Eigen::Ref<const Eigen::MatrixXd>& A,
                          const Eigen::Ref<const Eigen::VectorXd>& b);

  /// Appends sum_i weights_i |y_i| as the n terms max(weights_i y_i, -weights_i y_i), the
  /// paper's way of writing an L1 norm. Throws for a size mismatch or a negative or non-finite
  /// weight. Returns the index of the first term added.
  int add_l1(const Eigen::Ref<const Eigen::VectorXd>& weights);

  int dimension() const { return dimension_; }
  int num_terms() const { return static_cast<int>(terms_.size()); }
  int num_pieces(int term) const { return static_cast<int>(terms_[term].size()); }
  int piece_offset(int term) const { return offsets_[term]; }
  int total_pieces() const { return total_pieces_; }
  int max_pieces() const { return max_pieces_; }

  /// The smooth part, or null when f = 0.
  const SmoothFunction* smooth() const { return smooth_.get(); }
  const SmoothFunction& piece(int term, int j) const { return *terms_[term][j]; }

  /// The true non-smooth value F(y). Throws std::invalid_argument when y has the wrong size.
  /// Allocates nothing.
  double value(const Eigen::Ref<const Eigen::VectorXd>& y) const;

  /// F(y) with the derivatives of its active pieces: *gradient = grad f + sum_i grad g_{i,a_i}
  /// (a subgradient of F; a_i = the first maximising piece of term i) and *hessian likewise,
  /// as the subgradient and non-smooth Newton baselines use. Null outputs are skipped;
  /// `gradient_scratch` (n) and `hessian_scratch` (n x n) are caller-owned buffers.
  /// No size checks, no allocation.
  double evaluate_active(const Eigen::Ref<const Eigen::VectorXd>& y,
                         Eigen::VectorXd* gradient,
                         Eigen::MatrixXd* hessian,
                         Eigen::VectorXd& gradient_scratch,
                         Eigen::MatrixXd& hessian_scratch) const;

  /// max_j g_ij(y) and the index of the first maximising piece (no size check; no allocation).
  double max_term_value(int term, const Eigen::Ref<const Eigen::VectorXd>& y, int* argmax) const;

  /// Throws std::invalid_argument naming `what` when y has the wrong size or is not finite.
  void check_point(const Eigen::Ref<const Eigen::VectorXd>& y, const char* what) const;

 private:
  int dimension_;
  std::unique_ptr<SmoothFunction> smooth_;
  std::vector<std::vector<std::unique_ptr<SmoothFunction>>> terms_;
  std::vector<int> offsets_;
  int total_pieces_ = 0;
  int max_pieces_ = 0;
};

/// The smoothed objective L_eta(y, theta) (paper eq. 6) of a StructuredObjective, as a
/// SmoothFunction for Newton's method, with every buffer preallocated.
///
/// Value f + sum_i smooth_max(g_i, log_theta_i, eta); gradient grad f + sum_i G_i lambda_i;
/// Hessian hess f + sum_i [sum_j lambda_ij hess g_ij + (1/eta) sum_j lambda_ij (G_ij - gbar_i)
/// (G_ij - gbar_i)'] (see smoothing.hpp). Not thread-safe (mutable scratch). The objective and
/// the log-weights passed to set_duals must outlive their use here.
class SmoothedObjective final : public SmoothFunction {
 public:
  explicit SmoothedObjective(const StructuredObjective& objective);

  /// Selects eta (> 0) and the flat log-weights (size total_pieces()) used by evaluate().
  /// Keeps a pointer to `log_theta` (not owned; it must outlive the evaluations).
  /// Throws std::invalid_argument on a bad eta or size.
  void set_duals(double eta, const Eigen::VectorXd& log_theta);

  int dimension() const override { return objective_->dimension(); }
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& y,
                  Eigen::VectorXd* gradient,
                  Eigen::MatrixXd* hessian) const override;

  /// The softmax weights lambda_i = softmax(log theta_i + g_i(y) / eta) of every term at y,
  /// flat (size total_pieces()): the dual update of eq. 5 when written back to log form.
  void weights_at(const Eigen::Ref<const Eigen::VectorXd>& y, Eigen::Ref<Eigen::VectorXd> lambda)
      const;

  /// Dual update (eq. 5) in place on `log_theta` (flat, size total_pieces()) at y for `eta`.
  void dual_update(const Eigen::Ref<const Eigen::VectorXd>& y,
                   double eta,
                   Eigen::Ref<Eigen::VectorXd> log_theta) const;

  /// Stationarity measure of the non-smooth problem at y for the multipliers theta =
  /// exp(log_theta): max(|grad f + sum_i G_i theta_i|_inf, sum_i sum_j theta_ij (max_l g_il -
  /// g_ij)). The first part is the residual of 0 in df + sum_i conv{grad g_ij}, the second the
  /// complementarity: the weight on inactive pieces, equal to F(y) minus the Lagrangian
  /// f(y) + sum_i theta_i'g_i(y), so on convex problems both bound the objective gap together.
  /// Zero exactly at a stationary point with its multipliers. Writes the residual's inf-norm
  /// into *gradient_norm if non-null.
  double stationarity(const Eigen::Ref<const Eigen::VectorXd>& y,
                      const Eigen::Ref<const Eigen::VectorXd>& log_theta,
                      double* gradient_norm = nullptr) const;

 private:
  // hessian += the smoothing curvature of one term, restricted to G's non-zero rows.
  void add_sparse_curvature(const Eigen::Ref<const Eigen::VectorXd>& lambda,
                            const Eigen::Ref<const Eigen::MatrixXd>& G,
                            Eigen::MatrixXd& hessian) const;

  const StructuredObjective* objective_;
  double eta_ = 1.0;
  const Eigen::VectorXd* log_theta_ = nullptr;
  // Scratch, sized in the constructor.
  mutable Eigen::VectorXd g_;        // piece values of one term (max_pieces)
  mutable Eigen::VectorXd lambda_;   // weights of one term
  mutable Eigen::MatrixXd G_;        // piece gradients of one term, n x max_pieces
  mutable Eigen::MatrixXd centred_;  // n x max_pieces
  mutable Eigen::VectorXd grad_;     // one gradient, n
  mutable Eigen::VectorXd residual_; // stationarity residual, n
  mutable Eigen::MatrixXd hess_;     // one Hessian, n x n
  mutable Eigen::MatrixXd G_rows_;   // G's non-zero rows, n x max_pieces
  mutable Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1> rows_;  // their indices, n
};

}  // namespace tron::core
