// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The schedule of TRON's outer loop (paper Algorithms 1 and 2): the smoothing parameter eta_k
// and the inner solver's gradient tolerance eps_k of outer iteration k,
//   eta_{k+1} = max(eta_min, eta_decrease eta_k),  eps_{k+1} = max(eps_min, eps_decrease eps_k),
// eta fixed when eta_decrease = 1. One definition for every TRON loop (core::Tron, TRON-iLQR,
// the augmented Lagrangian's TRON inner method).
#pragma once

#include <string>

namespace tron::core {

/// Options of the outer-loop schedule. Each solver holds one as `schedule`, with its own
/// defaults (the defaults below are TRON-iLQR's). Every value is in the solver's units: TRON-iLQR
/// multiplies eta and the inner tolerances by its cost scale (TronIlqrOptions::cost_scale);
/// core::Tron and the augmented Lagrangian use them as given.
struct ScheduleOptions {
  /// eta of the first outer iteration (finite, > 0).
  double eta_initial = 100.0;
  /// eta_{k+1} = max(eta_min, eta_decrease * eta_k); 1 keeps eta fixed. In (0, 1].
  double eta_decrease = 0.3;
  /// Floor of eta (finite, > 0, <= eta_initial).
  double eta_min = 1e-4;
  /// Inner tolerance eps_k = max(inner_tolerance_min, inner_tolerance_initial *
  /// inner_tolerance_decrease^(k-1)) on the inf-norm of the smoothed gradient. Initial and min
  /// finite and >= 0 (min <= initial); decrease in (0, 1].
  double inner_tolerance_initial = 30.0;
  double inner_tolerance_decrease = 0.5;
  double inner_tolerance_min = 1e-10;
  /// At a fixed eta (eta_decrease = 1) the first inner tolerance is at most this times
  /// eta_initial (finite, >= 0; 0: no cap), never below inner_tolerance_min: a loose inner
  /// solve suits a smooth first problem, not a stiff one. A decreasing schedule is never capped.
  double inner_tolerance_eta_ratio = 0.3;

  /// Empty when valid, else one line per broken rule, each starting with `prefix` (e.g.
  /// "TronIlqrOptions::schedule.") and naming field, value and rule.
  [[nodiscard]] std::string validate(const std::string& prefix) const;
};

/// The schedule's state during one solve: restart() at the start, advance() after every outer
/// iteration. Allocation-free.
class Schedule {
 public:
  explicit Schedule(const ScheduleOptions& options) : options_(options) { restart(); }

  /// Back to the first outer iteration's eta and inner tolerance.
  void restart();
  /// To the next outer iteration's values.
  void advance();

  /// eta of the current outer iteration (in the options' units).
  double eta() const { return eta_; }
  /// Inner gradient tolerance of the current outer iteration (in the options' units).
  double inner_tolerance() const { return inner_tolerance_; }
  const ScheduleOptions& options() const { return options_; }

 private:
  ScheduleOptions options_;
  double eta_ = 0.0;
  double inner_tolerance_ = 0.0;
};

}  // namespace tron::core
