// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// One outer iteration of any solver: feeds the iteration log, the JSON history and callbacks.
#pragma once

#include <functional>
#include <limits>

namespace tron::core {

/// What a solver knows at the end of an outer iteration (row 0 = the initial guess).
/// Fields that do not apply to a solver stay NaN (printed as "-").
struct IterationRecord {
  int iteration = 0;  ///< outer iteration; 0 is the initial guess.
  /// True non-smooth objective of the iterate (never the smoothed one).
  double objective = std::numeric_limits<double>::quiet_NaN();
  double eta = std::numeric_limits<double>::quiet_NaN();  ///< smoothing parameter used.
  /// Inf-norm of the smoothed gradient at inner exit (ADMM: of u - z).
  double stationarity = std::numeric_limits<double>::quiet_NaN();
  int inner_iterations = 0;  ///< inner Newton / iLQR iterations of this outer iteration.
  /// Inf-norm of the change of the decision variables since the previous record.
  double step_norm = std::numeric_limits<double>::quiet_NaN();
  double time_s = 0.0;  ///< cumulative solve time in seconds.
  /// Certified lower bound on the optimum (convex linear problems), else NaN.
  double lower_bound = std::numeric_limits<double>::quiet_NaN();
  /// Relative gap (objective - lower_bound) / max(1, |objective|), else NaN.
  double gap = std::numeric_limits<double>::quiet_NaN();
  double rho = std::numeric_limits<double>::quiet_NaN();  ///< ADMM penalty, else NaN.
  /// Maximum constraint violation (constrained solves), else NaN.
  double max_violation = std::numeric_limits<double>::quiet_NaN();
};

/// Called after every outer iteration; returning false stops the solve with Status::kUserStop.
using IterationCallback = std::function<bool(const IterationRecord&)>;

}  // namespace tron::core
