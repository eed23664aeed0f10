// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Collects broken option rules as lines "Struct::field = value: rule" (private helper).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Core>

namespace tron::solvers::detail {

class OptionRules {
 public:
  explicit OptionRules(std::string prefix) : prefix_(std::move(prefix)) {}

  /// Adds a line unless `ok`.
  void require(bool ok, const char* field, double value, const char* rule) {
    if (ok) return;
    char text[64];
    std::snprintf(text, sizeof(text), "%.17g", value);
    if (!lines_.empty()) lines_ += '\n';
    lines_ += prefix_ + field + " = " + text + ": " + rule;
  }
  /// Appends already formatted lines (e.g. of a nested options struct).
  void append(const std::string& lines) {
    if (lines.empty()) return;
    if (!lines_.empty()) lines_ += '\n';
    lines_ += lines;
  }
  const std::string& lines() const { return lines_; }

 private:
  std::string prefix_;
  std::string lines_;
};

inline bool in_open_unit(double v) { return v > 0.0 && v < 1.0; }
inline bool finite_nonnegative(double v) { return std::isfinite(v) && v >= 0.0; }

/// The rules of TRON's schedule eta_k = max(eta_min, eta_initial * eta_decrease^k), shared by
/// every solver that runs it.
inline void require_eta_schedule(OptionRules& rules, double eta_initial, double eta_decrease,
                                 double eta_min) {
  rules.require(std::isfinite(eta_initial) && eta_initial > 0.0, "eta_initial", eta_initial,
                "must be finite and > 0");
  rules.require(eta_decrease > 0.0 && eta_decrease <= 1.0, "eta_decrease", eta_decrease,
                "must lie in (0, 1]");
  rules.require(std::isfinite(eta_min) && eta_min > 0.0 && eta_min <= eta_initial, "eta_min",
                eta_min, "must be finite, > 0 and <= eta_initial");
}

/// Initial dual weights of every max-term: empty (uniform) or at least two positive numbers.
inline void require_initial_theta(OptionRules& rules, const Eigen::VectorXd& initial_theta) {
  for (Eigen::Index j = 0; j < initial_theta.size(); ++j) {
    const std::string field = "initial_theta[" + std::to_string(j) + "]";
    rules.require(std::isfinite(initial_theta[j]) && initial_theta[j] > 0.0, field.c_str(),
                  initial_theta[j], "must be finite and > 0");
  }
  rules.require(initial_theta.size() != 1, "initial_theta.size()",
                static_cast<double>(initial_theta.size()), "must be 0 (uniform) or >= 2");
}

/// The inner solves' tolerance schedule (geometric with a floor) and iteration cap.
inline void require_inner_schedule(OptionRules& rules, double inner_tolerance_initial,
                                   double inner_tolerance_decrease, double inner_tolerance_min,
                                   int max_inner_iterations) {
  rules.require(finite_nonnegative(inner_tolerance_initial), "inner_tolerance_initial",
                inner_tolerance_initial, "must be finite and >= 0");
  rules.require(inner_tolerance_decrease > 0.0 && inner_tolerance_decrease <= 1.0,
                "inner_tolerance_decrease", inner_tolerance_decrease, "must lie in (0, 1]");
  rules.require(finite_nonnegative(inner_tolerance_min) &&
                    inner_tolerance_min <= inner_tolerance_initial,
                "inner_tolerance_min", inner_tolerance_min,
                "must be finite, >= 0 and <= inner_tolerance_initial");
  rules.require(max_inner_iterations >= 1, "max_inner_iterations", max_inner_iterations,
                "must be >= 1");
}

}  // namespace tron::solvers::detail
