// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// TRON's outer-loop schedule; see include/tron/core/schedule.hpp.
#include "tron/core/schedule.hpp"

#include <algorithm>
#include <cmath>

#include "tron/core/detail/option_rules.hpp"

namespace tron::core {

std::string ScheduleOptions::validate(const std::string& prefix) const {
  detail::OptionRules rules(prefix);
  rules.require(detail::finite_positive(eta_initial), "eta_initial", eta_initial,
                "must be finite and > 0");
  rules.require(eta_decrease > 0.0 && eta_decrease <= 1.0, "eta_decrease", eta_decrease,
                "must lie in (0, 1]");
  rules.require(detail::finite_positive(eta_min) && eta_min <= eta_initial, "eta_min", eta_min,
                "must be finite, > 0 and <= eta_initial");
  rules.require(detail::finite_nonnegative(inner_tolerance_initial), "inner_tolerance_initial",
                inner_tolerance_initial, "must be finite and >= 0");
  rules.require(inner_tolerance_decrease > 0.0 && inner_tolerance_decrease <= 1.0,
                "inner_tolerance_decrease", inner_tolerance_decrease, "must lie in (0, 1]");
  rules.require(detail::finite_nonnegative(inner_tolerance_min) &&
                    inner_tolerance_min <= inner_tolerance_initial,
                "inner_tolerance_min", inner_tolerance_min,
                "must be finite, >= 0 and <= inner_tolerance_initial");
  rules.require(detail::finite_nonnegative(inner_tolerance_eta_ratio),
                "inner_tolerance_eta_ratio", inner_tolerance_eta_ratio,
                "must be finite and >= 0");
  return rules.lines();
}

void Schedule::restart() {
  const ScheduleOptions& o = options_;
  eta_ = o.eta_initial;
  inner_tolerance_ = o.inner_tolerance_initial;
  // The cap applies at a fixed eta (every inner problem as stiff as the first); a decreasing
  // schedule's own start is kept.
  if (o.inner_tolerance_eta_ratio > 0.0 && o.eta_decrease == 1.0) {
    inner_tolerance_ = std::max(o.inner_tolerance_min,
                                std::min(inner_tolerance_, o.inner_tolerance_eta_ratio * eta_));
  }
}

void Schedule::advance() {
  const ScheduleOptions& o = options_;
  eta_ = std::max(o.eta_min, o.eta_decrease * eta_);
  inner_tolerance_ = std::max(o.inner_tolerance_min, o.inner_tolerance_decrease * inner_tolerance_);
}

}  // namespace tron::core
