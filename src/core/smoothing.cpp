// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Shifted log-sum-exp for the TRON smoothing kernel; see include/tron/core/smoothing.hpp.
#include "tron/core/smoothing.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tron::core {
namespace {

// Shape and eta checks at the kernel's boundary: O(1), so they cost nothing in hot loops, and
// they turn a caller's sizing mistake into a clear message instead of reading out of bounds.
void check_term(const char* where, Eigen::Index pieces, Eigen::Index weights, double eta) {
  if (pieces < 2) {
    throw std::invalid_argument(std::string(where) + ": a max-term needs at least 2 pieces, got " +
                                std::to_string(pieces));
  }
  if (weights != pieces) {
    throw std::invalid_argument(std::string(where) + ": g has " + std::to_string(pieces) +
                                " pieces but log_theta has " + std::to_string(weights) +
                                " entries");
  }
  if (!(eta > 0.0) || !std::isfinite(eta)) {
    throw std::invalid_argument(std::string(where) + ": eta = " + std::to_string(eta) +
                                ": must be finite and > 0");
  }
}

template <class M>
std::string shape(const M& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

// Index of the largest z_j = log_theta_j + g_j / eta, and that value.
Eigen::Index argmax_exponent(const Eigen::Ref<const Eigen::VectorXd>& g,
                             const Eigen::Ref<const Eigen::VectorXd>& log_theta,
                             double eta,
                             double* z_max) {
  Eigen::Index best = 0;
  double best_z = log_theta[0] + g[0] / eta;
  for (Eigen::Index j = 1; j < g.size(); ++j) {
    const double z = log_theta[j] + g[j] / eta;
    if (z > best_z) {
      best_z = z;
      best = j;
    }
  }
  *z_max = best_z;
  return best;
}

// sum_j exp(z_j - z_max) >= 1, so its log is finite and >= 0.
double shifted_sum(const Eigen::Ref<const Eigen::VectorXd>& g,
                   const Eigen::Ref<const Eigen::VectorXd>& log_theta,
                   double eta,
                   double z_max) {
  double sum = 0.0;
  for (Eigen::Index j = 0; j < g.size(); ++j) sum += std::exp(log_theta[j] + g[j] / eta - z_max);
  return sum;
}

// eta * (z_max + log sum), written as g_best + eta * (log_theta_best + log sum) so that the
// large g / eta is never multiplied back by eta (which would round at tiny eta).
double smoothed_value(const Eigen::Ref<const Eigen::VectorXd>& g,
                      const Eigen::Ref<const Eigen::VectorXd>& log_theta,
                      double eta,
                      Eigen::Index best,
                      double sum) {
  return g[best] + eta * (log_theta[best] + std::log(sum));
}

}  // namespace

double smooth_max(const Eigen::Ref<const Eigen::VectorXd>& g,
                  const Eigen::Ref<const Eigen::VectorXd>& log_theta,
                  double eta,
                  Eigen::Ref<Eigen::VectorXd> lambda) {
  check_term("smooth_max", g.size(), log_theta.size(), eta);
  if (lambda.size() != g.size()) {
    throw std::invalid_argument("smooth_max: lambda has " + std::to_string(lambda.size()) +
                                " entries, expected " + std::to_string(g.size()));
  }
  double z_max = 0.0;
  const Eigen::Index best = argmax_exponent(g, log_theta, eta, &z_max);
  double sum = 0.0;
  for (Eigen::Index j = 0; j < g.size(); ++j) {
    lambda[j] = std::exp(log_theta[j] + g[j] / eta - z_max);
    sum += lambda[j];
  }
  lambda /= sum;
  return smoothed_value(g, log_theta, eta, best, sum);
}

double smooth_max_value(const Eigen::Ref<const Eigen::VectorXd>& g,
                        const Eigen::Ref<const Eigen::VectorXd>& log_theta,
                        double eta) {
  check_term("smooth_max_value", g.size(), log_theta.size(), eta);
  double z_max = 0.0;
  const Eigen::Index best = argmax_exponent(g, log_theta, eta, &z_max);
  return smoothed_value(g, log_theta, eta, best, shifted_sum(g, log_theta, eta, z_max));
}

void dual_update(const Eigen::Ref<const Eigen::VectorXd>& g,
                 double eta,
                 Eigen::Ref<Eigen::VectorXd> log_theta) {
  check_term("dual_update", g.size(), log_theta.size(), eta);
  if (g.size() == 2) {
    // The same arithmetic with one exp instead of two (hinges, |.| and other two-piece terms).
    dual_update2(g[0], g[1], eta, log_theta.data());
    return;
  }
  double z_max = 0.0;
  argmax_exponent(g, log_theta, eta, &z_max);
  const double log_sum = std::log(shifted_sum(g, log_theta, eta, z_max));
  for (Eigen::Index j = 0; j < g.size(); ++j) {
    const double updated = log_theta[j] + g[j] / eta - z_max - log_sum;
    log_theta[j] = std::max(updated, kMinLogWeight);
  }
}

void dual_update2(double g1, double g2, double eta, double* log_theta) {
  const double z1 = log_theta[0] + g1 / eta;
  const double z2 = log_theta[1] + g2 / eta;
  // As argmax_exponent: the first piece on ties and when z2 is NaN.
  const double z_max = z2 > z1 ? z2 : z1;
  const double s1 = z1 - z_max, s2 = z2 - z_max;
  if (!std::isfinite(s1) || !std::isfinite(s2)) {
    // Infinite or NaN exponents: the general kernel's exps give the result.
    const double sum = std::exp(s1) + std::exp(s2);
    const double log_sum = std::log(sum);
    log_theta[0] = std::max(s1 - log_sum, kMinLogWeight);
    log_theta[1] = std::max(s2 - log_sum, kMinLogWeight);
    return;
  }
  // One of s1, s2 is exactly 0, whose exp is exactly 1; the sum is commutative.
  const double log_sum = std::log(1.0 + std::exp(z2 > z1 ? s1 : s2));
  log_theta[0] = std::max(s1 - log_sum, kMinLogWeight);
  log_theta[1] = std::max(s2 - log_sum, kMinLogWeight);
}

namespace {

// sum_j exp(log_theta_j) (top - g_j) over the pieces below `top`, piece by piece.
double normalised_complementarity(const double* g, const double* log_theta, Eigen::Index K,
                                  double top) {
  double sum = 0.0;
  for (Eigen::Index j = 0; j < K; ++j) {
    if (g[j] < top) sum += std::exp(log_theta[j]) * (top - g[j]);
  }
  return sum;
}

}  // namespace

double dual_step(const Eigen::Ref<const Eigen::VectorXd>& g,
                 double eta,
                 Eigen::Ref<Eigen::VectorXd> log_theta) {
  dual_update(g, eta, log_theta);
  return normalised_complementarity(g.data(), log_theta.data(), g.size(), g.maxCoeff());
}

double dual_step2(double g1, double g2, double eta, double* log_theta) {
  dual_update2(g1, g2, eta, log_theta);
  const double pieces[2] = {g1, g2};
  return normalised_complementarity(pieces, log_theta, 2, std::max(g1, g2));
}

double complementarity(const Eigen::Ref<const Eigen::VectorXd>& g,
                       const Eigen::Ref<const Eigen::VectorXd>& log_theta) {
  const double top = g.maxCoeff();
  const double shift = log_theta.maxCoeff();
  double sum = 0.0;
  double weighted = 0.0;
  for (Eigen::Index j = 0; j < g.size(); ++j) {
    const double w = std::exp(log_theta[j] - shift);
    sum += w;
    weighted += w * (top - g[j]);
  }
  return weighted / sum;
}

Eigen::VectorXd log_weights(const Eigen::Ref<const Eigen::VectorXd>& theta) {
  if (theta.size() < 2) {
    throw std::invalid_argument("dual weights: a max-term needs at least 2 weights, got " +
                                std::to_string(theta.size()));
  }
  double total = 0.0;
  for (Eigen::Index j = 0; j < theta.size(); ++j) {
    if (!std::isfinite(theta[j]) || theta[j] <= 0.0) {
      throw std::invalid_argument("dual weights: theta[" + std::to_string(j) + "] = " +
                                  std::to_string(theta[j]) + ": must be finite and > 0");
    }
    total += theta[j];
  }
  Eigen::VectorXd result(theta.size());
  for (Eigen::Index j = 0; j < theta.size(); ++j) result[j] = std::log(theta[j] / total);
  return result;
}

Eigen::VectorXd weights(const Eigen::Ref<const Eigen::VectorXd>& log_theta) {
  const double shift = log_theta.maxCoeff();
  Eigen::VectorXd theta = (log_theta.array() - shift).exp().matrix();
  theta /= theta.sum();
  return theta;
}

void add_smoothed_gradient(const Eigen::Ref<const Eigen::VectorXd>& lambda,
                           const Eigen::Ref<const Eigen::MatrixXd>& G,
                           Eigen::Ref<Eigen::VectorXd> gradient) {
  if (G.cols() != lambda.size() || G.rows() != gradient.size()) {
    throw std::invalid_argument("add_smoothed_gradient: G is " + shape(G) + ", lambda has " +
                                std::to_string(lambda.size()) + " entries and gradient " +
                                std::to_string(gradient.size()));
  }
  gradient.noalias() += G * lambda;
}

void add_smoothing_curvature(const Eigen::Ref<const Eigen::VectorXd>& lambda,
                             const Eigen::Ref<const Eigen::MatrixXd>& G,
                             double eta,
                             Eigen::Ref<Eigen::MatrixXd> hessian,
                             Eigen::Ref<Eigen::MatrixXd> scratch) {
  if (G.cols() != lambda.size() || scratch.rows() != G.rows() || scratch.cols() != G.cols() ||
      hessian.rows() != G.rows() || hessian.cols() != G.rows()) {
    throw std::invalid_argument("add_smoothing_curvature: G is " + shape(G) + ", lambda has " +
                                std::to_string(lambda.size()) + " entries, hessian is " +
                                shape(hessian) + ", scratch is " + shape(scratch) +
                                " (expected n x n and n x K)");
  }
  if (!(eta > 0.0) || !std::isfinite(eta)) {
    throw std::invalid_argument("add_smoothing_curvature: eta = " + std::to_string(eta) +
                                ": must be finite and > 0");
  }
  // scratch_j = G_j - gbar: centring first keeps the sum positive semi-definite.
  for (Eigen::Index j = 0; j < G.cols(); ++j) scratch.col(j) = G.col(j);
  for (Eigen::Index i = 0; i < G.rows(); ++i) {
    const double mean = G.row(i).dot(lambda);
    for (Eigen::Index j = 0; j < G.cols(); ++j) scratch(i, j) -= mean;
  }
  // Rank-one updates rather than a matrix product: small, and never allocates.
  for (Eigen::Index j = 0; j < G.cols(); ++j) {
    const double weight = lambda[j] / eta;
    if (weight == 0.0) continue;
    hessian.noalias() += weight * scratch.col(j) * scratch.col(j).transpose();
  }
}

}  // namespace tron::core
