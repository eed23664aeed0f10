// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The smoothing kernel against central differences, a long-double direct evaluation of
// eta log sum theta exp(g / eta), exact bounds at extreme eta and |g|, and its input checks.
#include "tron/core/smoothing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "tron/testing/derivative_check.hpp"

namespace tron::core {
namespace {

// Direct evaluation in long double with the unshifted formula (only where exp does not
// overflow): an independent truth for the shifted double-precision kernel.
// Weights come from the same log-weights the kernel sees, so only the kernel's error is measured.
long double direct_value(const Eigen::VectorXd& g, const Eigen::VectorXd& log_theta, double eta) {
  long double sum = 0.0L;
  for (Eigen::Index j = 0; j < g.size(); ++j) {
    sum += std::exp(static_cast<long double>(log_theta[j]) + static_cast<long double>(g[j]) / eta);
  }
  return static_cast<long double>(eta) * std::log(sum);
}

Eigen::VectorXd direct_weights(const Eigen::VectorXd& g, const Eigen::VectorXd& log_theta,
                               double eta) {
  long double sum = 0.0L;
  Eigen::Matrix<long double, Eigen::Dynamic, 1> w(g.size());
  for (Eigen::Index j = 0; j < g.size(); ++j) {
    w[j] = std::exp(static_cast<long double>(log_theta[j]) + static_cast<long double>(g[j]) / eta);
    sum += w[j];
  }
  Eigen::VectorXd out(g.size());
  for (Eigen::Index j = 0; j < g.size(); ++j) out[j] = static_cast<double>(w[j] / sum);
  return out;
}

Eigen::VectorXd random_simplex(int k, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.05, 1.0);
  Eigen::VectorXd theta(k);
  for (int j = 0; j < k; ++j) theta[j] = u(rng);
  return theta / theta.sum();
}

// The kernel as a function of the piece values g (G = identity): gradient lambda and Hessian
// (diag(lambda) - lambda lambda') / eta, assembled by the library's own helpers.
struct KernelInG {
  Eigen::VectorXd log_theta;
  double eta;
  double value(const Eigen::VectorXd& g) const { return smooth_max_value(g, log_theta, eta); }
  Eigen::VectorXd gradient(const Eigen::VectorXd& g) const {
    Eigen::VectorXd lambda(g.size()), grad = Eigen::VectorXd::Zero(g.size());
    smooth_max(g, log_theta, eta, lambda);
    add_smoothed_gradient(lambda, Eigen::MatrixXd::Identity(g.size(), g.size()), grad);
    return grad;
  }
  Eigen::MatrixXd hessian(const Eigen::VectorXd& g) const {
    const Eigen::Index k = g.size();
    Eigen::VectorXd lambda(k);
    smooth_max(g, log_theta, eta, lambda);
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(k, k), scratch(k, k);
    add_smoothing_curvature(lambda, Eigen::MatrixXd::Identity(k, k), eta, H, scratch);
    return H;
  }
};

TEST(Smoothing, ValueTendsToMaxAsEtaShrinks) {
  Eigen::VectorXd g(2), log_theta = Eigen::VectorXd::Constant(2, std::log(0.5)), lambda(2);
  g << 1.0, -2.0;
  EXPECT_NEAR(smooth_max(g, log_theta, 1e-8, lambda), 1.0, 1e-7);
  EXPECT_NEAR(lambda[0], 1.0, 1e-15);
}

TEST(Smoothing, MatchesLongDoubleDirectEvaluation) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int k : {2, 3, 5}) {
    for (double eta : {1e3, 10.0, 1.0, 1e-1, 1e-2, 1e-3}) {
      for (int trial = 0; trial < 20; ++trial) {
        Eigen::VectorXd g(k);
        for (int j = 0; j < k; ++j) g[j] = normal(rng);
        // Keep g / eta within long double's exp range (|g / eta| < 1e4).
        g *= std::min(1.0, 5.0 * eta);
        const Eigen::VectorXd theta = random_simplex(k, rng);
        const Eigen::VectorXd log_theta = log_weights(theta);
        Eigen::VectorXd lambda(k);
        const double value = smooth_max(g, log_theta, eta, lambda);
        const double truth = static_cast<double>(direct_value(g, log_theta, eta));
        // The value's condition number: absolute error ~ eps (|g| + eta), as
        // eta log(sum ...) carries the rounding of log(sum) times eta.
        const double tolerance = 8.0 * 2.2e-16 * (std::max(1.0, g.cwiseAbs().maxCoeff()) + eta);
        EXPECT_NEAR(value, truth, tolerance) << "k=" << k << " eta=" << eta;
        EXPECT_NEAR(smooth_max_value(g, log_theta, eta), value, 1e-15 * std::max(1.0, std::abs(value)));
        EXPECT_LT((lambda - direct_weights(g, log_theta, eta)).lpNorm<Eigen::Infinity>(), 1e-15);
      }
    }
  }
}

TEST(Smoothing, DerivativesInPieceValuesMatchCentralDifferences) {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (double eta : {1.0, 1e-3, 1e-8}) {
    for (int k : {2, 3, 4}) {
      for (int trial = 0; trial < 5; ++trial) {
        KernelInG kernel{log_weights(random_simplex(k, rng)), eta};
        // Near a tie: the pieces differ by a few eta, where the curvature lives.
        Eigen::VectorXd g = Eigen::VectorXd::Constant(k, normal(rng));
        for (int j = 0; j < k; ++j) g[j] += 2.0 * eta * normal(rng);
        testing::DerivativeCheckOptions options;
        // Steps well inside the smoothing width; the error rule is relative to max(|a|, 1).
        options.first_order_step = 1e-3 * eta / std::max(1.0, g.cwiseAbs().maxCoeff());
        options.tolerance = eta < 1e-6 ? 1e-4 : 1e-6;
        auto f = [&](const Eigen::VectorXd& z) { return kernel.value(z); };
        auto grad = [&](const Eigen::VectorXd& z) { return kernel.gradient(z); };
        const auto gr = testing::check_gradient(f, kernel.gradient(g), g, "gradient", options);
        EXPECT_TRUE(gr.ok) << gr.log << " eta=" << eta;
        // Hessian entries scale like 1/eta: compare relative to that scale.
        const Eigen::MatrixXd H = kernel.hessian(g) * eta;
        const Eigen::MatrixXd Hn = testing::numeric_jacobian(grad, g, options) * eta;
        const auto hr = testing::compare_derivatives(H, Hn, "hessian*eta", options.tolerance);
        EXPECT_TRUE(hr.ok) << hr.log << " eta=" << eta;
      }
    }
  }
}

TEST(Smoothing, CurvatureIsPositiveSemidefiniteAndMatchesClosedForm) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 4, k = 3;
  Eigen::MatrixXd G(n, k);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) G(i, j) = normal(rng);
  const Eigen::VectorXd lambda = random_simplex(k, rng);
  const double eta = 1e-2;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n), scratch(n, k);
  add_smoothing_curvature(lambda, G, eta, H, scratch);
  // DESIGN.md's uncentred form: (1/eta)(sum lambda_j G_j G_j' - gbar gbar').
  const Eigen::VectorXd gbar = G * lambda;
  const Eigen::MatrixXd expected =
      (G * lambda.asDiagonal() * G.transpose() - gbar * gbar.transpose()) / eta;
  EXPECT_LT((H - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
  EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-12 * eig.eigenvalues().cwiseAbs().maxCoeff());
}

// max_j (g_j + eta log theta_j) <= L <= max_j g_j hold exactly for theta on the simplex.
TEST(Smoothing, ExtremeEtaAndValuesStayFiniteAndWithinExactBounds) {
  std::mt19937 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (double eta : {1e3, 1.0, 1e-3, 1e-8, 1e-12}) {
    for (double scale : {1.0, 1e6, 1e12}) {
      for (int trial = 0; trial < 10; ++trial) {
        const int k = 2 + trial % 3;
        Eigen::VectorXd g(k);
        for (int j = 0; j < k; ++j) g[j] = scale * normal(rng);
        if (trial % 2 == 0) g[1] = g[0];  // exact tie
        const Eigen::VectorXd log_theta = log_weights(random_simplex(k, rng));
        Eigen::VectorXd lambda(k);
        const double value = smooth_max(g, log_theta, eta, lambda);
        ASSERT_TRUE(std::isfinite(value)) << "eta=" << eta << " scale=" << scale;
        ASSERT_TRUE(lambda.allFinite());
        EXPECT_NEAR(lambda.sum(), 1.0, 1e-15);
        EXPECT_GE(lambda.minCoeff(), 0.0);
        const double upper = g.maxCoeff();
        double lower = -std::numeric_limits<double>::infinity();
        for (int j = 0; j < k; ++j) lower = std::max(lower, g[j] + eta * log_theta[j]);
        const double slack = 4e-16 * std::max({1.0, std::abs(upper), std::abs(lower)});
        EXPECT_LE(value, upper + slack) << "eta=" << eta << " scale=" << scale;
        EXPECT_GE(value, lower - slack) << "eta=" << eta << " scale=" << scale;
        // The curvature stays finite (entries ~ |G|^2 / eta).
        Eigen::MatrixXd G = Eigen::MatrixXd::Identity(2, k), H = Eigen::MatrixXd::Zero(2, 2),
                        scratch(2, k);
        add_smoothing_curvature(lambda, G, eta, H, scratch);
        EXPECT_TRUE(H.allFinite());
      }
    }
  }
}

TEST(Smoothing, DualUpdateIsSoftmaxAndStaysOnTheSimplex) {
  std::mt19937 rng(9);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (double eta : {1.0, 1e-3, 1e-12}) {
    Eigen::VectorXd log_theta = log_weights(random_simplex(3, rng));
    for (int step = 0; step < 200; ++step) {
      Eigen::VectorXd g(3);
      for (int j = 0; j < 3; ++j) g[j] = 1e6 * normal(rng);
      Eigen::VectorXd lambda(3);
      smooth_max(g, log_theta, eta, lambda);
      dual_update(g, eta, log_theta);
      ASSERT_TRUE(log_theta.allFinite()) << "eta=" << eta << " step=" << step;
      EXPECT_NEAR(weights(log_theta).sum(), 1.0, 1e-15);
      EXPECT_NEAR(log_theta.array().exp().sum(), 1.0, 1e-14);  // normalised in log space
      EXPECT_LT((weights(log_theta) - lambda).lpNorm<Eigen::Infinity>(), 1e-15);
    }
  }
}

TEST(Smoothing, DualUpdateNeverLosesAWeightAndLetsItRecover) {
  Eigen::VectorXd log_theta = log_weights(Eigen::Vector2d(0.5, 0.5));
  Eigen::Vector2d g(1e12, -1e12);
  for (int step = 0; step < 1000; ++step) dual_update(g, 1e-12, log_theta);
  ASSERT_TRUE(log_theta.allFinite());
  EXPECT_LT(log_theta[1], -1e26);  // weight exp(-2e27) underflows for display only
  // At the floor, further updates keep it finite.
  log_theta << 0.0, kMinLogWeight;
  dual_update(g, 1e-12, log_theta);
  EXPECT_TRUE(std::isfinite(log_theta[1]));
  EXPECT_GE(log_theta[1], kMinLogWeight);
  // A piece that becomes active regains its weight once its lead outweighs its log-weight.
  log_theta = log_weights(Eigen::Vector2d(1.0 - 1e-300, 1e-300));
  const Eigen::Vector2d flipped(0.0, 1.0);
  for (int step = 0; step < 10; ++step) dual_update(flipped, 1.0, log_theta);
  EXPECT_GT(weights(log_theta)[1], 0.0);
  for (int step = 0; step < 1000; ++step) dual_update(flipped, 1.0, log_theta);
  EXPECT_GT(weights(log_theta)[1], 0.99);
}

// The dual update in long double, straight from its definition: log of theta_j exp(g_j / eta)
// normalised, with the largest exponent z_j = log theta_j + g_j / eta shifted out (so that no
// exp overflows) and floored at kMinLogWeight as the kernel does. Finite inputs only.
std::vector<long double> reference_dual_update(const std::vector<double>& g, double eta,
                                               const std::vector<double>& log_theta) {
  std::vector<long double> z(g.size());
  for (std::size_t j = 0; j < g.size(); ++j) {
    z[j] = static_cast<long double>(log_theta[j]) + static_cast<long double>(g[j]) / eta;
  }
  const long double z_max = *std::max_element(z.begin(), z.end());
  long double sum = 0.0L;
  for (const long double zj : z) sum += std::exp(zj - z_max);
  std::vector<long double> updated(g.size());
  for (std::size_t j = 0; j < g.size(); ++j) {
    updated[j] = std::max(z[j] - z_max - std::log(sum), static_cast<long double>(kMinLogWeight));
  }
  return updated;
}

// The scale the update's rounding is relative to: its inputs' exponents (rounding g_j / eta
// and log theta_j + g_j / eta, then subtracting the largest, costs eps times these) plus the
// log of the sum (at most log K, here below 1 + |z|). A log-weight near 0 (the dominant piece,
// -log(1 + exp(-gap))) is accurate to eps in absolute terms, not relative to itself.
long double update_scale(const std::vector<double>& g, double eta,
                         const std::vector<double>& log_theta) {
  long double scale = 1.0L;
  for (std::size_t j = 0; j < g.size(); ++j) {
    scale += std::abs(static_cast<long double>(g[j]) / eta) +
             std::abs(static_cast<long double>(log_theta[j]));
  }
  return scale;
}

// dual_update (every K) and dual_update2 against the long-double reference: each log-weight
// within 4 eps of the update's scale (the worst seen is 1.25 eps), over random pieces of many
// scales, ties, weights that underflow, log-weights at the floor and unnormalised ones.
TEST(Smoothing, DualUpdateMatchesALongDoubleReference) {
  std::mt19937 rng(21);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double eps = std::numeric_limits<double>::epsilon();
  int checked = 0;
  auto check = [&](const std::vector<double>& g, double eta, const std::vector<double>& lt) {
    const std::vector<long double> truth = reference_dual_update(g, eta, lt);
    const long double bound = 4.0L * eps * update_scale(g, eta, lt);
    const Eigen::Index k = static_cast<Eigen::Index>(g.size());
    Eigen::VectorXd general = Eigen::Map<const Eigen::VectorXd>(lt.data(), k);
    dual_update(Eigen::Map<const Eigen::VectorXd>(g.data(), k), eta, general);
    std::vector<Eigen::VectorXd> results{general};
    if (k == 2) {
      Eigen::VectorXd fast = Eigen::Map<const Eigen::VectorXd>(lt.data(), k);
      dual_update2(g[0], g[1], eta, fast.data());
      results.push_back(fast);
    }
    for (const Eigen::VectorXd& result : results) {
      for (Eigen::Index j = 0; j < k; ++j) {
        ASSERT_GE(result[j], kMinLogWeight);
        ASSERT_LE(std::abs(result[j] - truth[j]), bound)
            << "K = " << k << ", piece " << j << ": g = (" << g[0] << ", " << g[1]
            << ", ...), eta = " << eta << ", log theta = (" << lt[0] << ", " << lt[1]
            << ", ...): " << result[j] << " vs " << static_cast<double>(truth[j]) << " (error "
            << static_cast<double>(4.0L * std::abs(result[j] - truth[j]) / bound)
            << " eps of the scale)";
      }
    }
    ++checked;
  };
  for (int trial = 0; trial < 20000; ++trial) {
    const int k = trial % 4 == 3 ? 3 : 2;
    const double scale = std::ldexp(1.0, exponent(rng) / 10);
    const double eta = std::ldexp(1.0, exponent(rng) / 8);
    std::vector<double> g(k), theta(k), lt(k);
    for (int j = 0; j < k; ++j) g[j] = scale * normal(rng);
    if (trial % 7 == 0) g[1] = g[0];   // tie
    if (trial % 5 == 0) g[1] = -g[0];  // |.|
    double total = 0.0;
    for (int j = 0; j < k; ++j) total += theta[j] = uniform(rng) + 1e-3;
    for (int j = 0; j < k; ++j) lt[j] = std::log(theta[j] / total);
    if (trial % 11 == 0) lt[1] = kMinLogWeight;
    if (trial % 13 == 0) lt[0] = -1e3 * uniform(rng);  // given duals need not be normalised
    check(g, eta, lt);
  }
  const double half = std::log(0.5);
  for (const double eta : {1e-300, 1e-12, 1e-3, 1.0, 1e3, 1e300}) {
    // Ties: equal weights stay equal (exactly), at log(1/2).
    for (const double g : {0.0, -0.0, 1.0, -7.5, 1e-300, 1e8}) {  // g / eta finite
      check({g, g}, eta, {half, half});
      double tied[2] = {half, half};
      dual_update2(g, g, eta, tied);
      EXPECT_EQ(tied[0], tied[1]);
    }
    // A log-weight at the floor, behind and ahead.
    check({0.0, 1.0}, eta, {0.0, kMinLogWeight});
    check({1.0, 0.0}, eta, {0.0, kMinLogWeight});
    check({1.0, 0.0, 0.5}, eta, {half, kMinLogWeight, half});
  }
  // A weight that underflows (exp(-2000) = 0) keeps a finite log-weight, and at the floor it
  // stays there exactly.
  check({0.0, -2000.0}, 1.0, {half, half});
  check({1e12, -1e12}, 1e-12, {half, half});
  double floored[2] = {0.0, kMinLogWeight};
  dual_update2(1.0, 0.0, 1.0, floored);
  EXPECT_EQ(floored[0], 0.0);
  EXPECT_EQ(floored[1], kMinLogWeight);
  EXPECT_EQ(checked, 20000 + 6 * (6 + 3) + 2);

  // Non-finite pieces, as documented: a NaN or +inf piece (or exponent: g / eta overflowing)
  // makes every log-weight NaN, for the solvers' isfinite checks; a -inf piece gets the floor
  // and the other piece all the weight.
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto update = [](double g1, double g2, double eta, double l1, double l2, bool through_dual_update) {
    Eigen::Vector2d lt(l1, l2);
    if (through_dual_update) {
      dual_update(Eigen::Vector2d(g1, g2), eta, lt);
    } else {
      dual_update2(g1, g2, eta, lt.data());
    }
    return lt;
  };
  for (const bool general : {true, false}) {
    SCOPED_TRACE(general ? "dual_update" : "dual_update2");
    for (const double eta : {1e-300, 1.0, 1e300}) {
      for (const double bad : {nan, inf}) {
        EXPECT_TRUE(update(bad, 1.0, eta, half, half, general).array().isNaN().all());
        EXPECT_TRUE(update(1.0, bad, eta, half, half, general).array().isNaN().all());
        EXPECT_TRUE(update(bad, -bad, eta, half, half, general).array().isNaN().all());
      }
      EXPECT_EQ(update(-inf, 1.0, eta, half, half, general), Eigen::Vector2d(kMinLogWeight, 0.0));
      EXPECT_EQ(update(1.0, -inf, eta, half, half, general), Eigen::Vector2d(0.0, kMinLogWeight));
    }
    EXPECT_TRUE(update(1e300, 0.0, 1e-300, half, half, general).array().isNaN().all());
  }
}

TEST(Smoothing, LogWeightsRoundTrip) {
  const Eigen::Vector3d theta(0.2, 0.3, 0.5);
  const Eigen::VectorXd lt = log_weights(theta * 7.0);  // normalised
  EXPECT_LT((weights(lt) - theta).lpNorm<Eigen::Infinity>(), 1e-15);
}

// Runs `call` and returns the message of the std::invalid_argument it must throw.
template <class F>
std::string invalid_argument_text(F call) {
  try {
    call();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument thrown";
  return "";
}

TEST(Smoothing, BadInputIsRejectedWithAClearMessage) {
  const Eigen::VectorXd g2 = Eigen::Vector2d(1.0, 2.0), g3 = Eigen::Vector3d(1.0, 2.0, 3.0);
  const Eigen::VectorXd lt2 = Eigen::Vector2d::Constant(std::log(0.5));
  const Eigen::VectorXd g1 = Eigen::VectorXd::Constant(1, 1.0), lt1 = Eigen::VectorXd::Zero(1);
  Eigen::VectorXd lambda2(2), lambda3(3);
  EXPECT_NE(invalid_argument_text([&] { smooth_max(g3, lt2, 1.0, lambda3); }).find("log_theta"),
            std::string::npos);
  EXPECT_NE(invalid_argument_text([&] { smooth_max(g2, lt2, 1.0, lambda3); }).find("lambda"),
            std::string::npos);
  EXPECT_NE(invalid_argument_text([&] { smooth_max(g1, lt1, 1.0, lambda2); }).find("2 pieces"),
            std::string::npos);
  EXPECT_NE(invalid_argument_text([&] { smooth_max_value(g2, lt2, 0.0); }).find("eta"),
            std::string::npos);
  EXPECT_NE(invalid_argument_text([&] { smooth_max_value(g2, lt2, -1.0); }).find("eta"),
            std::string::npos);
  EXPECT_NE(invalid_argument_text([&] {
              smooth_max_value(g2, lt2, std::numeric_limits<double>::quiet_NaN());
            }).find("eta"),
            std::string::npos);
  Eigen::VectorXd lt_copy = lt2;
  EXPECT_NE(invalid_argument_text([&] { dual_update(g3, 1.0, lt_copy); }).find("dual_update"),
            std::string::npos);
  EXPECT_NE(invalid_argument_text([&] { dual_update(g2, 0.0, lt_copy); }).find("eta"),
            std::string::npos);
  EXPECT_NE(invalid_argument_text([&] { log_weights(Eigen::Vector2d(0.5, 0.0)); }).find("theta[1]"),
            std::string::npos);
  EXPECT_NE(invalid_argument_text([&] {
              log_weights(Eigen::Vector2d(std::numeric_limits<double>::infinity(), 1.0));
            }).find("theta[0]"),
            std::string::npos);
  EXPECT_NE(invalid_argument_text([&] { log_weights(Eigen::VectorXd::Ones(1)); }).find("2"),
            std::string::npos);
  Eigen::VectorXd grad(3);
  EXPECT_NE(invalid_argument_text([&] {
              add_smoothed_gradient(lambda2, Eigen::MatrixXd::Zero(2, 2), grad);
            }).find("add_smoothed_gradient"),
            std::string::npos);
  Eigen::MatrixXd H(2, 2), scratch(2, 3);
  EXPECT_NE(invalid_argument_text([&] {
              add_smoothing_curvature(lambda2, Eigen::MatrixXd::Zero(2, 2), 1.0, H, scratch);
            }).find("scratch"),
            std::string::npos);
}

TEST(Smoothing, NonFinitePieceValuesGiveNonFiniteResultsNotExceptions) {
  const Eigen::VectorXd lt2 = Eigen::Vector2d::Constant(std::log(0.5));
  Eigen::VectorXd lambda(2);
  const Eigen::Vector2d g(std::numeric_limits<double>::quiet_NaN(), 1.0);
  EXPECT_FALSE(std::isfinite(smooth_max(g, lt2, 1.0, lambda)));
}

}  // namespace
}  // namespace tron::core
