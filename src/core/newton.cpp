// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Newton's method with Armijo backtracking and a growing diagonal shift for indefinite Hessians.
#include "tron/core/newton.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace tron::core {
namespace {

void rule(std::string& out, const char* field, double value, const char* text) {
  char line[200];
  std::snprintf(line, sizeof(line), "NewtonOptions::%s = %g: %s\n", field, value, text);
  out += line;
}

// Largest shift tried before declaring the Hessian unusable.
constexpr double kMaxShift = 1e300;

}  // namespace

std::string NewtonOptions::validate() const {
  std::string out;
  if (max_iterations < 1) rule(out, "max_iterations", max_iterations, "must be >= 1");
  if (!(gradient_tolerance >= 0.0)) {
    rule(out, "gradient_tolerance", gradient_tolerance, "must be >= 0");
  }
  if (!(roundoff_decrement >= 0.0)) {
    rule(out, "roundoff_decrement", roundoff_decrement, "must be >= 0");
  }
  if (!(armijo > 0.0 && armijo < 0.5)) rule(out, "armijo", armijo, "must lie in (0, 0.5)");
  if (!(backtrack > 0.0 && backtrack < 1.0)) {
    rule(out, "backtrack", backtrack, "must lie in (0, 1)");
  }
  if (max_line_search_steps < 1) {
    rule(out, "max_line_search_steps", max_line_search_steps, "must be >= 1");
  }
  if (!(regularization_initial > 0.0) || !std::isfinite(regularization_initial)) {
    rule(out, "regularization_initial", regularization_initial, "must be finite and > 0");
  }
  if (!(regularization_increase > 1.0) || !std::isfinite(regularization_increase)) {
    rule(out, "regularization_increase", regularization_increase, "must be finite and > 1");
  }
  if (!out.empty()) out.pop_back();
  return out;
}

Newton::Newton(int dimension, Options options) : options_(std::move(options)) {
  if (dimension < 1) {
    throw std::invalid_argument("Newton: dimension = " + std::to_string(dimension) +
                                ": must be >= 1");
  }
  const std::string problems = options_.validate();
  if (!problems.empty()) throw std::invalid_argument(problems);
  gradient_.resize(dimension);
  hessian_.resize(dimension, dimension);
  shifted_.resize(dimension, dimension);
  // Factorise once here: sizes the storage and sets its status, which Eigen leaves
  // uninitialised in a sized-but-empty LLT (copying that is undefined behaviour).
  llt_.compute(Eigen::MatrixXd::Identity(dimension, dimension));
  direction_.resize(dimension);
  trial_.resize(dimension);
}

NewtonReport Newton::minimize(const SmoothFunction& function,
                              Eigen::Ref<Eigen::VectorXd> y,
                              double tolerance) {
  if (y.size() != dimension() || function.dimension() != dimension()) {
    throw std::invalid_argument("Newton::minimize: y has " + std::to_string(y.size()) +
                                " entries and the function " +
                                std::to_string(function.dimension()) + " variables, expected " +
                                std::to_string(dimension()));
  }
  if (tolerance < 0.0) tolerance = options_.gradient_tolerance;
  NewtonReport report;
  report.value = function.evaluate(y, &gradient_, &hessian_);
  report.gradient_norm = gradient_.lpNorm<Eigen::Infinity>();
  if (!std::isfinite(report.value) || !std::isfinite(report.gradient_norm) ||
      !hessian_.allFinite()) {
    report.status = Status::kNumericalError;
    return report;
  }
  for (;;) {
    if (report.gradient_norm <= tolerance) {
      report.status = Status::kConverged;
      return report;
    }
    if (report.iterations >= options_.max_iterations) {
      report.status = Status::kMaxIterations;
      return report;
    }
    // Factorise H, shifting its diagonal until it is positive definite.
    shifted_ = hessian_;
    llt_.compute(shifted_);
    if (llt_.info() != Eigen::Success) {
      ++report.regularized_steps;
      double shift = options_.regularization_initial *
                     std::max(1.0, hessian_.diagonal().cwiseAbs().maxCoeff());
      for (;;) {
        shifted_ = hessian_;
        shifted_.diagonal().array() += shift;
        llt_.compute(shifted_);
        if (llt_.info() == Eigen::Success) break;
        shift *= options_.regularization_increase;
        if (!(shift < kMaxShift)) {
          report.status = Status::kNumericalError;
          return report;
        }
      }
    }
    direction_ = -gradient_;
    llt_.solveInPlace(direction_);
    double slope = gradient_.dot(direction_);
    if (!(slope < 0.0) || !direction_.allFinite()) {
      // A numerically singular factorisation: fall back to steepest descent.
      direction_ = -gradient_;
      slope = -gradient_.squaredNorm();
    }
    const double decrement = -0.5 * slope;
    const double roundoff = options_.roundoff_decrement * std::max(1.0, std::abs(report.value));
    if (decrement <= roundoff) {
      // The Armijo test cannot tell this decrease from rounding: take the full step.
      y += direction_;
      ++report.iterations;
      const double previous_norm = report.gradient_norm;
      report.value = function.evaluate(y, &gradient_, &hessian_);
      report.gradient_norm = gradient_.lpNorm<Eigen::Infinity>();
      if (!std::isfinite(report.value) || !std::isfinite(report.gradient_norm) ||
          !hessian_.allFinite()) {
        report.status = Status::kNumericalError;
        return report;
      }
      if (report.gradient_norm > tolerance && report.gradient_norm > 0.5 * previous_norm) {
        report.status = Status::kConverged;  // at the rounding floor of the gradient
        return report;
      }
      continue;
    }
    // Backtracking line search with the Armijo condition.
    double t = 1.0;
    bool accepted = false;
    double trial_value = 0.0;
    for (int s = 0; s < options_.max_line_search_steps; ++s) {
      trial_.noalias() = y + t * direction_;
      trial_value = function.value(trial_);
      ++report.line_search_steps;
      if (std::isfinite(trial_value) &&
          trial_value <= report.value + options_.armijo * t * slope) {
        accepted = true;
        break;
      }
      t *= options_.backtrack;
    }
    if (!accepted) {
      report.status = decrement <= 1e3 * roundoff ? Status::kConverged : Status::kLineSearchFailed;
      return report;
    }
    y = trial_;
    ++report.iterations;
    report.value = function.evaluate(y, &gradient_, &hessian_);
    report.gradient_norm = gradient_.lpNorm<Eigen::Infinity>();
    if (!std::isfinite(report.value) || !std::isfinite(report.gradient_norm) ||
        !hessian_.allFinite()) {
      report.status = Status::kNumericalError;
      return report;
    }
  }
}

}  // namespace tron::core
