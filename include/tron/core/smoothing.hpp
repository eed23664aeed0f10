// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The smoothing kernel of TRON for one max-term max_j g_j(y), j = 1..K (paper eqs. 5 and 6):
//   smoothed value  L = eta * log(sum_j theta_j exp(g_j / eta)),
//   weights         lambda = softmax(log theta + g / eta),
//   gradient        sum_j lambda_j grad g_j,
//   Hessian         sum_j lambda_j hess g_j + (1/eta) sum_j lambda_j (grad g_j - gbar)(...)^T,
//   dual update     theta <- lambda.
// Weights are kept as logarithms and every exponential is shifted by the maximum, so nothing
// overflows for eta down to 1e-12 with |g| up to 1e12, and no weight ever becomes exactly 0.
#pragma once

#include <Eigen/Core>

namespace tron::core {

/// Log-weights are never stored below this (finite) floor, so a weight is never exactly zero
/// and log_theta + g / eta stays finite for any finite g and eta >= 1e-300 / 1e12.
inline constexpr double kMinLogWeight = -1e300;

/// Smoothed value of one max-term and its softmax weights.
/// \param g          K >= 1 finite piece values g_j(y).
/// \param log_theta  K log-weights (log of a point of the simplex; need not be normalised).
/// \param eta        smoothing parameter, > 0.
/// \param lambda     out, K: softmax(log_theta + g / eta), on the simplex.
/// \return eta * log(sum_j exp(log_theta_j) exp(g_j / eta)); tends to max_j g_j as eta -> 0.
/// Allocates nothing.
double smooth_max(const Eigen::Ref<const Eigen::VectorXd>& g,
                  const Eigen::Ref<const Eigen::VectorXd>& log_theta,
                  double eta,
                  Eigen::Ref<Eigen::VectorXd> lambda);

/// Same value as smooth_max without the weights.
double smooth_max_value(const Eigen::Ref<const Eigen::VectorXd>& g,
                        const Eigen::Ref<const Eigen::VectorXd>& log_theta,
                        double eta);

/// The dual update theta <- softmax(log theta + g / eta), done exactly in log space
/// (log_theta becomes log lambda, normalised, floored at kMinLogWeight).
void dual_update(const Eigen::Ref<const Eigen::VectorXd>& g,
                 double eta,
                 Eigen::Ref<Eigen::VectorXd> log_theta);

/// Normalised log-weights of a point `theta` of the simplex; every entry must be > 0.
/// Throws std::invalid_argument for a non-finite, non-positive or empty theta.
Eigen::VectorXd log_weights(const Eigen::Ref<const Eigen::VectorXd>& theta);

/// Weights theta = exp(log_theta), normalised to sum 1 (may underflow to 0 for display only).
Eigen::VectorXd weights(const Eigen::Ref<const Eigen::VectorXd>& log_theta);

/// gradient += G * lambda, the smoothed gradient. G is n x K, column j = grad g_j.
void add_smoothed_gradient(const Eigen::Ref<const Eigen::VectorXd>& lambda,
                           const Eigen::Ref<const Eigen::MatrixXd>& G,
                           Eigen::Ref<Eigen::VectorXd> gradient);

/// hessian += (1/eta) sum_j lambda_j (G_j - gbar)(G_j - gbar)^T with gbar = G * lambda: the
/// curvature the log-sum-exp adds to the lambda-weighted piece Hessians (which the caller adds).
/// Computed in centred form so that it stays positive semi-definite in floating point.
/// `scratch` must be n x K (no allocation).
void add_smoothing_curvature(const Eigen::Ref<const Eigen::VectorXd>& lambda,
                             const Eigen::Ref<const Eigen::MatrixXd>& G,
                             double eta,
                             Eigen::Ref<Eigen::MatrixXd> hessian,
                             Eigen::Ref<Eigen::MatrixXd> scratch);

}  // namespace tron::core
