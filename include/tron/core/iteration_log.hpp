// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The fixed-width iteration log every solver prints: one row per outer iteration, a header
// every 20 rows (columns iter, objective, eta, stat, inner, step, time_s, then extras).
#pragma once

#include <iosfwd>

#include "tron/core/iteration_record.hpp"

namespace tron::core {

/// Which optional columns follow `time_s`.
struct IterationLogColumns {
  bool gap = false;            ///< relative gap to a lower bound (certified problems)
  bool rho = false;            ///< ADMM penalty
  bool max_violation = false;  ///< constraint violation
};

/// Prints rows to a stream (null = silent), repeating the header every 20 rows.
class IterationLog {
 public:
  /// `out` is not owned and must outlive the log; null makes every call a no-op.
  explicit IterationLog(std::ostream* out, IterationLogColumns columns = {});

  /// Prints one row (and the header first when due).
  void row(const IterationRecord& record);

  /// Prints a free-form line (e.g. an inner iteration at verbosity 2), prefixed by spaces.
  void line(const char* text);

 private:
  void header();

  std::ostream* out_;
  IterationLogColumns columns_;
  int rows_ = 0;
};

}  // namespace tron::core
