// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The structured objective f + sum_i max_j g_ij and its smoothed form L_eta (paper eq. 6).
#include "tron/core/structured_objective.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "tron/core/smoothing.hpp"

namespace tron::core {

StructuredObjective::StructuredObjective(int dimension) : dimension_(dimension) {
  if (dimension < 1) {
    throw std::invalid_argument("StructuredObjective: dimension = " + std::to_string(dimension) +
                                ": must be >= 1");
  }
}

StructuredObjective::StructuredObjective(StructuredObjective&&) noexcept = default;
StructuredObjective& StructuredObjective::operator=(StructuredObjective&&) noexcept = default;
StructuredObjective::~StructuredObjective() = default;

StructuredObjective& StructuredObjective::set_smooth(std::unique_ptr<SmoothFunction> f) {
  if (!f) throw std::invalid_argument("StructuredObjective::set_smooth: f is null");
  if (f->dimension() != dimension_) {
    throw std::invalid_argument("StructuredObjective::set_smooth: f has dimension " +
                                std::to_string(f->dimension()) + ", the objective " +
                                std::to_string(dimension_));
  }
  smooth_ = std::move(f);
  return *this;
}

int StructuredObjective::add_max_term(std::vector<std::unique_ptr<SmoothFunction>> pieces) {
  const std::string where = "StructuredObjective::add_max_term (term " +
                            std::to_string(terms_.size()) + ")";
  if (pieces.size() < 2) {
    throw std::invalid_argument(where + ": a max-term needs at least 2 pieces, got " +
                                std::to_string(pieces.size()));
  }
  for (std::size_t j = 0; j < pieces.size(); ++j) {
    if (!pieces[j]) throw std::invalid_argument(where + ": piece " + std::to_string(j) + " is null");
    if (pieces[j]->dimension() != dimension_) {
      throw std::invalid_argument(where + ": piece " + std::to_string(j) + " has dimension " +
                                  std::to_string(pieces[j]->dimension()) + ", the objective " +
                                  std::to_string(dimension_));
    }
  }
  offsets_.push_back(total_pieces_);
  total_pieces_ += static_cast<int>(pieces.size());
  max_pieces_ = std::max(max_pieces_, static_cast<int>(pieces.size()));
  terms_.push_back(std::move(pieces));
  return static_cast<int>(terms_.size()) - 1;
}

int StructuredObjective::add_affine_max_term(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                             const Eigen::Ref<const Eigen::VectorXd>& b) {
  const std::string where = "StructuredObjective::add_affine_max_term";
  if (A.cols() != dimension_ || A.rows() != b.size()) {
    throw std::invalid_argument(where + ": A is " + std::to_string(A.rows()) + "x" +
                                std::to_string(A.cols()) + " and b has " +
                                std::to_string(b.size()) + " entries; expected K x " +
                                std::to_string(dimension_) + " and K");
  }
  if (!A.allFinite() || !b.allFinite()) {
    throw std::invalid_argument(where + ": A and b must be finite");
  }
  std::vector<std::unique_ptr<SmoothFunction>> pieces;
  for (Eigen::Index j = 0; j < A.rows(); ++j) {
    pieces.push_back(std::make_unique<AffineFunction>(A.row(j).transpose(), b[j]));
  }
  return add_max_term(std::move(pieces));
}

int StructuredObjective::add_l1(const Eigen::Ref<const Eigen::VectorXd>& weights) {
  if (weights.size() != dimension_) {
    throw std::invalid_argument("StructuredObjective::add_l1: weights has " +
                                std::to_string(weights.size()) + " entries, expected " +
                                std::to_string(dimension_));
  }
  for (Eigen::Index i = 0; i < weights.size(); ++i) {
    if (!std::isfinite(weights[i]) || weights[i] < 0.0) {
      throw std::invalid_argument("StructuredObjective::add_l1: weights[" + std::to_string(i) +
                                  "] = " + std::to_string(weights[i]) +
                                  ": must be finite and >= 0");
    }
  }
  const int first = num_terms();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2, dimension_);
  const Eigen::Vector2d b = Eigen::Vector2d::Zero();
  for (Eigen::Index i = 0; i < weights.size(); ++i) {
    A.setZero();
    A(0, i) = weights[i];
    A(1, i) = -weights[i];
    add_affine_max_term(A, b);
  }
  return first;
}

void StructuredObjective::check_point(const Eigen::Ref<const Eigen::VectorXd>& y,
                                      const char* what) const {
  if (y.size() != dimension_) {
    throw std::invalid_argument(std::string(what) + " has " + std::to_string(y.size()) +
                                " entries, expected " + std::to_string(dimension_));
  }
  if (!y.allFinite()) throw std::invalid_argument(std::string(what) + " must be finite");
}

double StructuredObjective::max_term_value(int term,
                                           const Eigen::Ref<const Eigen::VectorXd>& y,
                                           int* argmax) const {
  const auto& pieces = terms_[term];
  double best = pieces[0]->value(y);
  int best_j = 0;
  for (int j = 1; j < static_cast<int>(pieces.size()); ++j) {
    const double v = pieces[j]->value(y);
    if (v > best || std::isnan(v)) {
      best = v;
      best_j = j;
      if (std::isnan(v)) break;
    }
  }
  if (argmax != nullptr) *argmax = best_j;
  return best;
}

double StructuredObjective::value(const Eigen::Ref<const Eigen::VectorXd>& y) const {
  if (y.size() != dimension_) {
    throw std::invalid_argument("StructuredObjective::value: y has " + std::to_string(y.size()) +
                                " entries, expected " + std::to_string(dimension_));
  }
  double total = smooth_ ? smooth_->value(y) : 0.0;
  for (int i = 0; i < num_terms(); ++i) total += max_term_value(i, y, nullptr);
  return total;
}

double StructuredObjective::evaluate_active(const Eigen::Ref<const Eigen::VectorXd>& y,
                                            Eigen::VectorXd* gradient,
                                            Eigen::MatrixXd* hessian,
                                            Eigen::VectorXd& gradient_scratch,
                                            Eigen::MatrixXd& hessian_scratch) const {
  double total = 0.0;
  if (smooth_) {
    total = smooth_->evaluate(y, gradient, hessian);
  } else {
    if (gradient != nullptr) gradient->setZero();
    if (hessian != nullptr) hessian->setZero();
  }
  for (int i = 0; i < num_terms(); ++i) {
    int active = 0;
    total += max_term_value(i, y, &active);
    const SmoothFunction& piece = *terms_[i][active];
    if (gradient == nullptr && hessian == nullptr) continue;
    const bool want_hessian = hessian != nullptr && !piece.is_affine();
    piece.evaluate(y, gradient != nullptr ? &gradient_scratch : nullptr,
                   want_hessian ? &hessian_scratch : nullptr);
    if (gradient != nullptr) *gradient += gradient_scratch;
    if (want_hessian) *hessian += hessian_scratch;
  }
  return total;
}

SmoothedObjective::SmoothedObjective(const StructuredObjective& objective)
    : objective_(&objective) {
  const int n = objective.dimension();
  const int k = objective.max_pieces();
  g_.resize(k);
  lambda_.resize(k);
  G_.resize(n, k);
  centred_.resize(n, k);
  grad_.resize(n);
  residual_.resize(n);
  hess_.resize(n, n);
  G_rows_.resize(n, k);
  rows_.resize(n);
}

void SmoothedObjective::set_duals(double eta, const Eigen::VectorXd& log_theta) {
  if (!(eta > 0.0) || !std::isfinite(eta)) {
    throw std::invalid_argument("SmoothedObjective::set_duals: eta = " + std::to_string(eta) +
                                ": must be finite and > 0");
  }
  if (log_theta.size() != objective_->total_pieces()) {
    throw std::invalid_argument("SmoothedObjective::set_duals: log_theta has " +
                                std::to_string(log_theta.size()) + " entries, expected " +
                                std::to_string(objective_->total_pieces()));
  }
  eta_ = eta;
  log_theta_ = &log_theta;
}

double SmoothedObjective::evaluate(const Eigen::Ref<const Eigen::VectorXd>& y,
                                   Eigen::VectorXd* gradient,
                                   Eigen::MatrixXd* hessian) const {
  const StructuredObjective& F = *objective_;
  double value = 0.0;
  if (const SmoothFunction* f = F.smooth()) {
    value = f->evaluate(y, gradient, hessian);
  } else {
    if (gradient != nullptr) gradient->setZero();
    if (hessian != nullptr) hessian->setZero();
  }
  const bool derivatives = gradient != nullptr || hessian != nullptr;
  for (int i = 0; i < F.num_terms(); ++i) {
    const int k = F.num_pieces(i);
    const auto log_theta = log_theta_->segment(F.piece_offset(i), k);
    auto g = g_.head(k);
    auto lambda = lambda_.head(k);
    auto G = G_.leftCols(k);
    for (int j = 0; j < k; ++j) {
      if (derivatives) {
        g[j] = F.piece(i, j).evaluate(y, &grad_, nullptr);
        G.col(j) = grad_;
      } else {
        g[j] = F.piece(i, j).value(y);
      }
    }
    if (!derivatives) {
      value += smooth_max_value(g, log_theta, eta_);
      continue;
    }
    value += smooth_max(g, log_theta, eta_, lambda);
    if (gradient != nullptr) add_smoothed_gradient(lambda, G, *gradient);
    if (hessian != nullptr) {
      for (int j = 0; j < k; ++j) {
        const SmoothFunction& piece = F.piece(i, j);
        if (piece.is_affine() || lambda[j] == 0.0) continue;
        piece.evaluate(y, nullptr, &hess_);
        hessian->noalias() += lambda[j] * hess_;
      }
      add_sparse_curvature(lambda, G, *hessian);
    }
  }
  return value;
}

void SmoothedObjective::add_sparse_curvature(const Eigen::Ref<const Eigen::VectorXd>& lambda,
                                             const Eigen::Ref<const Eigen::MatrixXd>& G,
                                             Eigen::MatrixXd& hessian) const {
  // The curvature (1/eta) sum_j lambda_j (G_j - gbar)(G_j - gbar)' vanishes on every row (and
  // column) where all piece gradients are zero, e.g. all but one for an L1 term: work on the
  // m non-zero rows only, O(m^2 K) instead of O(n^2 K).
  const Eigen::Index n = G.rows(), k = G.cols();
  Eigen::Index m = 0;
  for (Eigen::Index r = 0; r < n; ++r) {
    if ((G.row(r).array() != 0.0).any()) rows_[m++] = r;
  }
  if (m == n) {
    add_smoothing_curvature(lambda, G, eta_, hessian, centred_.leftCols(k));
    return;
  }
  if (m == 0) return;
  for (Eigen::Index a = 0; a < m; ++a) G_rows_.row(a).head(k) = G.row(rows_[a]);
  auto block = hess_.topLeftCorner(m, m);
  block.setZero();
  add_smoothing_curvature(lambda, G_rows_.topLeftCorner(m, k), eta_, block,
                          centred_.topLeftCorner(m, k));
  for (Eigen::Index b = 0; b < m; ++b) {
    for (Eigen::Index a = 0; a < m; ++a) hessian(rows_[a], rows_[b]) += block(a, b);
  }
}

void SmoothedObjective::weights_at(const Eigen::Ref<const Eigen::VectorXd>& y,
                                   Eigen::Ref<Eigen::VectorXd> lambda) const {
  const StructuredObjective& F = *objective_;
  for (int i = 0; i < F.num_terms(); ++i) {
    const int k = F.num_pieces(i);
    auto g = g_.head(k);
    for (int j = 0; j < k; ++j) g[j] = F.piece(i, j).value(y);
    smooth_max(g, log_theta_->segment(F.piece_offset(i), k), eta_,
               lambda.segment(F.piece_offset(i), k));
  }
}

void SmoothedObjective::dual_update(const Eigen::Ref<const Eigen::VectorXd>& y,
                                    double eta,
                                    Eigen::Ref<Eigen::VectorXd> log_theta) const {
  const StructuredObjective& F = *objective_;
  for (int i = 0; i < F.num_terms(); ++i) {
    const int k = F.num_pieces(i);
    auto g = g_.head(k);
    for (int j = 0; j < k; ++j) g[j] = F.piece(i, j).value(y);
    core::dual_update(g, eta, log_theta.segment(F.piece_offset(i), k));
  }
}

double SmoothedObjective::stationarity(const Eigen::Ref<const Eigen::VectorXd>& y,
                                       const Eigen::Ref<const Eigen::VectorXd>& log_theta,
                                       double* gradient_norm) const {
  const StructuredObjective& F = *objective_;
  Eigen::VectorXd& residual = residual_;
  if (const SmoothFunction* f = F.smooth()) {
    f->evaluate(y, &grad_, nullptr);
    residual = grad_;
  } else {
    residual.setZero();
  }
  double complementarity = 0.0;
  for (int i = 0; i < F.num_terms(); ++i) {
    const int k = F.num_pieces(i);
    const auto lt = log_theta.segment(F.piece_offset(i), k);
    auto g = g_.head(k);
    auto theta = lambda_.head(k);
    const double shift = lt.maxCoeff();
    for (int j = 0; j < k; ++j) theta[j] = std::exp(lt[j] - shift);
    theta /= theta.sum();
    for (int j = 0; j < k; ++j) {
      g[j] = F.piece(i, j).evaluate(y, &grad_, nullptr);
      residual += theta[j] * grad_;
    }
    const double g_max = g.maxCoeff();
    for (int j = 0; j < k; ++j) complementarity += theta[j] * (g_max - g[j]);
  }
  const double norm = residual.lpNorm<Eigen::Infinity>();
  if (gradient_norm != nullptr) *gradient_norm = norm;
  if (!std::isfinite(norm) || !std::isfinite(complementarity)) {
    return std::numeric_limits<double>::infinity();
  }
  return std::max(norm, complementarity);
}

}  // namespace tron::core
