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
/// \param g          K >= 2 finite piece values g_j(y).
/// \param log_theta  K log-weights (log of a point of the simplex; need not be normalised).
/// \param eta        smoothing parameter, > 0.
/// \param lambda     out, K: softmax(log_theta + g / eta), on the simplex.
/// \return eta * log(sum_j exp(log_theta_j) exp(g_j / eta)); tends to max_j g_j as eta -> 0.
/// Accuracy: absolute error about eps * (max|g| + eta), the condition number of the value
/// (log(sum) is rounded, then multiplied by eta).
/// Allocates nothing. Throws std::invalid_argument when K < 2, the sizes differ or eta is not
/// finite and > 0 (O(1) checks). A non-finite g gives a non-finite result, for the caller's
/// isfinite check (solvers turn it into Status::kNumericalError, never an exception).
///
/// Example:
/// \code
///   Eigen::Vector2d g(1.0, -2.0), lambda;
///   Eigen::VectorXd log_theta = tron::core::log_weights(Eigen::Vector2d(0.5, 0.5));
///   double L = tron::core::smooth_max(g, log_theta, 1e-3, lambda);  // ~1.0 - 1e-3 log 2
/// \endcode
double smooth_max(const Eigen::Ref<const Eigen::VectorXd>& g,
                  const Eigen::Ref<const Eigen::VectorXd>& log_theta,
                  double eta,
                  Eigen::Ref<Eigen::VectorXd> lambda);

/// Same value as smooth_max without the weights (same checks).
double smooth_max_value(const Eigen::Ref<const Eigen::VectorXd>& g,
                        const Eigen::Ref<const Eigen::VectorXd>& log_theta,
                        double eta);

/// The dual update theta <- softmax(log theta + g / eta), done exactly in log space
/// (log_theta becomes log lambda, normalised, floored at kMinLogWeight). Same checks as
/// smooth_max. The result is on the simplex: exp(log_theta) sums to 1 up to rounding, and every
/// log-weight stays finite, so a piece that becomes active later can regain weight.
/// A term of two pieces goes through dual_update2 (the same numbers, one exp fewer).
void dual_update(const Eigen::Ref<const Eigen::VectorXd>& g,
                 double eta,
                 Eigen::Ref<Eigen::VectorXd> log_theta);

/// dual_update for a term of two pieces (g_1, g_2), on log_theta[0..1], with the same
/// arithmetic and so the same result to the last bit; no checks (eta > 0 is the caller's).
/// The larger exponent's shifted term is exp(0) = 1, so it costs one exp and one log instead
/// of two exps and a log. Used in the hot loop of TRON-iLQR's dual update.
void dual_update2(double g1, double g2, double eta, double* log_theta);

/// One dual step of a term: dual_update(g, eta, log_theta), then the complementarity of the
/// new duals, sum_j theta_j (max_k g_k - g_j) >= 0 with theta_j = exp(log_theta_j) (the active
/// pieces add nothing). The one place where TRON's loops update a term's duals. Same checks as
/// dual_update.
double dual_step(const Eigen::Ref<const Eigen::VectorXd>& g,
                 double eta,
                 Eigen::Ref<Eigen::VectorXd> log_theta);

/// dual_step for a term of two pieces (g_1, g_2) on log_theta[0..1] (dual_update2, then the
/// complementarity); the same numbers as dual_step, no checks.
double dual_step2(double g1, double g2, double eta, double* log_theta);

/// Complementarity sum_j theta_j (max_k g_k - g_j) / sum_j theta_j of duals given as
/// log-weights that need not be normalised (no update). Sizes as smooth_max (not checked).
double complementarity(const Eigen::Ref<const Eigen::VectorXd>& g,
                       const Eigen::Ref<const Eigen::VectorXd>& log_theta);

/// Normalised log-weights of a point `theta` of the simplex; every entry must be > 0.
/// Throws std::invalid_argument for fewer than 2 entries or a non-finite or non-positive one.
Eigen::VectorXd log_weights(const Eigen::Ref<const Eigen::VectorXd>& theta);

/// Weights theta = exp(log_theta), normalised to sum 1 (may underflow to 0 for display only).
Eigen::VectorXd weights(const Eigen::Ref<const Eigen::VectorXd>& log_theta);

/// gradient += G * lambda, the smoothed gradient. G is n x K, column j = grad g_j.
/// Throws std::invalid_argument on mismatched sizes.
void add_smoothed_gradient(const Eigen::Ref<const Eigen::VectorXd>& lambda,
                           const Eigen::Ref<const Eigen::MatrixXd>& G,
                           Eigen::Ref<Eigen::VectorXd> gradient);

/// hessian += (1/eta) sum_j lambda_j (G_j - gbar)(G_j - gbar)^T with gbar = G * lambda: the
/// curvature the log-sum-exp adds to the lambda-weighted piece Hessians (which the caller adds).
/// Computed in centred form so that it stays positive semi-definite in floating point.
/// `scratch` must be n x K (no allocation). Throws std::invalid_argument on mismatched sizes
/// or an eta that is not finite and > 0.
void add_smoothing_curvature(const Eigen::Ref<const Eigen::VectorXd>& lambda,
                             const Eigen::Ref<const Eigen::MatrixXd>& G,
                             double eta,
                             Eigen::Ref<Eigen::MatrixXd> hessian,
                             Eigen::Ref<Eigen::MatrixXd> scratch);

}  // namespace tron::core
