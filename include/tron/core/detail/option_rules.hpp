// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Not API. Collects broken option rules as lines "Struct::field = value: rule", the one
// formatter of every Options::validate() in the library.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

namespace tron::core::detail {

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
  void require(bool ok, const std::string& field, double value, const char* rule) {
    require(ok, field.c_str(), value, rule);
  }
  /// Appends already formatted lines (e.g. of a nested options struct).
  void append(const std::string& lines) {
    if (lines.empty()) return;
    if (!lines_.empty()) lines_ += '\n';
    lines_ += lines;
  }
  const std::string& prefix() const { return prefix_; }
  const std::string& lines() const { return lines_; }

 private:
  std::string prefix_;
  std::string lines_;
};

inline bool in_open_unit(double v) { return v > 0.0 && v < 1.0; }
inline bool finite_nonnegative(double v) { return std::isfinite(v) && v >= 0.0; }
inline bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

/// Initial dual weights of every max-term: empty (uniform) or at least two positive numbers.
inline void require_initial_theta(OptionRules& rules, const Eigen::VectorXd& initial_theta) {
  for (Eigen::Index j = 0; j < initial_theta.size(); ++j) {
    const std::string field = "initial_theta[" + std::to_string(j) + "]";
    rules.require(std::isfinite(initial_theta[j]) && initial_theta[j] > 0.0, field,
                  initial_theta[j], "must be finite and > 0");
  }
  rules.require(initial_theta.size() != 1, "initial_theta.size()",
                static_cast<double>(initial_theta.size()), "must be 0 (uniform) or >= 2");
}

}  // namespace tron::core::detail
