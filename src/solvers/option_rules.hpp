// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Collects broken option rules as lines "Struct::field = value: rule" (private helper).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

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

}  // namespace tron::solvers::detail
