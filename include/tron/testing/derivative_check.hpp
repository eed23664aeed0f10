// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Central-difference checks of gradients, Jacobians and Hessians, for tron's tests and for users
// checking their own models. Error rule: |a - n| / max(|a|, |n|, 1) per entry; the check passes
// when the worst entry is below the tolerance. Steps are relative to |x_i| (at least 1 * step).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace tron::testing {

/// Options of a derivative check.
struct DerivativeCheckOptions {
  /// Relative step for first derivatives: h_i = step * max(|x_i|, 1). The default is near
  /// eps^(1/3), which balances truncation and rounding for central differences.
  double first_order_step = 6e-6;
  /// Relative step for second derivatives from values (eps^(1/4)).
  double second_order_step = 1e-4;
  /// Largest accepted error |a - n| / max(|a|, |n|, 1).
  double tolerance = 1e-6;
};

/// Outcome of one comparison: the worst entry and a readable log.
struct DerivativeCheckResult {
  bool ok = true;
  double worst_error = 0.0;
  Eigen::Index worst_row = -1;
  Eigen::Index worst_col = -1;
  double worst_analytic = 0.0;
  double worst_numeric = 0.0;
  std::string log;  ///< one line: name, worst entry, values, verdict
};

namespace detail {
inline double step_for(double xi, double relative) { return relative * std::max(std::abs(xi), 1.0); }
}  // namespace detail

/// Central-difference gradient of a scalar function f: R^n -> R.
/// \tparam F callable as double(const Eigen::VectorXd&).
template <class F>
Eigen::VectorXd numeric_gradient(const F& f,
                                 const Eigen::VectorXd& x,
                                 const DerivativeCheckOptions& options = {}) {
  Eigen::VectorXd g(x.size());
  Eigen::VectorXd probe = x;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double h = detail::step_for(x[i], options.first_order_step);
    probe[i] = x[i] + h;
    const double plus = f(probe);
    probe[i] = x[i] - h;
    const double minus = f(probe);
    probe[i] = x[i];
    g[i] = (plus - minus) / (2.0 * h);
  }
  return g;
}

/// Central-difference Jacobian (m x n) of a vector function f: R^n -> R^m.
/// \tparam F callable as Eigen::VectorXd(const Eigen::VectorXd&).
template <class F>
Eigen::MatrixXd numeric_jacobian(const F& f,
                                 const Eigen::VectorXd& x,
                                 const DerivativeCheckOptions& options = {}) {
  Eigen::VectorXd probe = x;
  Eigen::MatrixXd J;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double h = detail::step_for(x[i], options.first_order_step);
    probe[i] = x[i] + h;
    const Eigen::VectorXd plus = f(probe);
    probe[i] = x[i] - h;
    const Eigen::VectorXd minus = f(probe);
    probe[i] = x[i];
    if (i == 0) J.resize(plus.size(), x.size());
    J.col(i) = (plus - minus) / (2.0 * h);
  }
  return J;
}

/// Central-difference Hessian of f: R^n -> R from function values only (symmetrised).
template <class F>
Eigen::MatrixXd numeric_hessian(const F& f,
                                const Eigen::VectorXd& x,
                                const DerivativeCheckOptions& options = {}) {
  const Eigen::Index n = x.size();
  Eigen::MatrixXd H(n, n);
  Eigen::VectorXd probe = x;
  const double f0 = f(x);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double hi = detail::step_for(x[i], options.second_order_step);
    probe[i] = x[i] + hi;
    const double fp = f(probe);
    probe[i] = x[i] - hi;
    const double fm = f(probe);
    probe[i] = x[i];
    H(i, i) = (fp - 2.0 * f0 + fm) / (hi * hi);
    for (Eigen::Index j = 0; j < i; ++j) {
      const double hj = detail::step_for(x[j], options.second_order_step);
      double corner[4];
      const double si[4] = {1, 1, -1, -1}, sj[4] = {1, -1, 1, -1};
      for (int c = 0; c < 4; ++c) {
        probe[i] = x[i] + si[c] * hi;
        probe[j] = x[j] + sj[c] * hj;
        corner[c] = f(probe);
      }
      probe[i] = x[i];
      probe[j] = x[j];
      H(i, j) = H(j, i) = (corner[0] - corner[1] - corner[2] + corner[3]) / (4.0 * hi * hj);
    }
  }
  return H;
}

/// Compares an analytic derivative with a numeric one entry by entry (same shape required).
inline DerivativeCheckResult compare_derivatives(const Eigen::MatrixXd& analytic,
                                                 const Eigen::MatrixXd& numeric,
                                                 const std::string& name,
                                                 double tolerance = DerivativeCheckOptions{}.tolerance) {
  DerivativeCheckResult r;
  if (analytic.rows() != numeric.rows() || analytic.cols() != numeric.cols()) {
    r.ok = false;
    r.worst_error = INFINITY;
    r.log = name + ": shape mismatch, analytic " + std::to_string(analytic.rows()) + "x" +
            std::to_string(analytic.cols()) + " vs numeric " + std::to_string(numeric.rows()) +
            "x" + std::to_string(numeric.cols());
    return r;
  }
  for (Eigen::Index i = 0; i < analytic.rows(); ++i) {
    for (Eigen::Index j = 0; j < analytic.cols(); ++j) {
      const double a = analytic(i, j), n = numeric(i, j);
      double error = std::abs(a - n) / std::max({std::abs(a), std::abs(n), 1.0});
      if (std::isnan(error)) error = INFINITY;  // a NaN derivative is the worst possible entry
      if (r.worst_row < 0 || error > r.worst_error) {
        r.worst_error = error;
        r.worst_row = i;
        r.worst_col = j;
        r.worst_analytic = a;
        r.worst_numeric = n;
      }
    }
  }
  r.ok = r.worst_error <= tolerance;
  char text[256];
  std::snprintf(text, sizeof(text), "%s: worst error %.3e at (%ld,%ld): analytic %.12e numeric %.12e (%s)",
                name.c_str(), r.worst_error, static_cast<long>(r.worst_row),
                static_cast<long>(r.worst_col), r.worst_analytic, r.worst_numeric,
                r.ok ? "ok" : "FAILED");
  r.log = text;
  return r;
}

/// Checks `gradient` (n) of f at x against central differences.
template <class F>
DerivativeCheckResult check_gradient(const F& f,
                                     const Eigen::VectorXd& gradient,
                                     const Eigen::VectorXd& x,
                                     const std::string& name = "gradient",
                                     const DerivativeCheckOptions& options = {}) {
  return compare_derivatives(gradient, numeric_gradient(f, x, options), name, options.tolerance);
}

/// Checks `jacobian` (m x n) of f at x against central differences.
template <class F>
DerivativeCheckResult check_jacobian(const F& f,
                                     const Eigen::MatrixXd& jacobian,
                                     const Eigen::VectorXd& x,
                                     const std::string& name = "jacobian",
                                     const DerivativeCheckOptions& options = {}) {
  return compare_derivatives(jacobian, numeric_jacobian(f, x, options), name, options.tolerance);
}

/// Checks `hessian` (n x n) of f at x against central differences of the gradient function
/// `grad` (callable as Eigen::VectorXd(const Eigen::VectorXd&)): more accurate than values.
template <class G>
DerivativeCheckResult check_hessian_from_gradient(const G& grad,
                                                  const Eigen::MatrixXd& hessian,
                                                  const Eigen::VectorXd& x,
                                                  const std::string& name = "hessian",
                                                  const DerivativeCheckOptions& options = {}) {
  return compare_derivatives(hessian, numeric_jacobian(grad, x, options), name, options.tolerance);
}

/// Checks `hessian` (n x n) of f at x against second differences of values (looser: use a
/// tolerance near 1e-5 and prefer check_hessian_from_gradient when a gradient exists).
template <class F>
DerivativeCheckResult check_hessian(const F& f,
                                    const Eigen::MatrixXd& hessian,
                                    const Eigen::VectorXd& x,
                                    const std::string& name = "hessian",
                                    const DerivativeCheckOptions& options = {}) {
  return compare_derivatives(hessian, numeric_hessian(f, x, options), name, options.tolerance);
}

}  // namespace tron::testing
