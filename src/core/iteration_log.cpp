// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Fixed-width iteration rows, formatted with snprintf so no logging library is needed.
#include "tron/core/iteration_log.hpp"

#include <cmath>
#include <cstdio>
#include <ostream>

namespace tron::core {
namespace {

constexpr int kHeaderEvery = 20;

// Writes `value` with `format` into `buffer`, or a right-aligned "-" when it does not apply.
void format_or_dash(char* buffer, std::size_t size, const char* format, int width, double value) {
  if (std::isnan(value)) {
    std::snprintf(buffer, size, "%*s", width, "-");
  } else {
    std::snprintf(buffer, size, format, value);
  }
}

}  // namespace

IterationLog::IterationLog(std::ostream* out, IterationLogColumns columns)
    : out_(out), columns_(columns) {}

void IterationLog::header() {
  char text[256];
  int n = std::snprintf(text, sizeof(text), "%4s %15s %8s %8s %5s %8s %8s", "iter", "objective",
                        "eta", "stat", "inner", "step", "time_s");
  if (columns_.gap) n += std::snprintf(text + n, sizeof(text) - n, " %8s", "gap");
  if (columns_.rho) n += std::snprintf(text + n, sizeof(text) - n, " %8s", "rho");
  if (columns_.max_violation) std::snprintf(text + n, sizeof(text) - n, " %8s", "viol");
  *out_ << text << '\n';
}

void IterationLog::row(const IterationRecord& r) {
  if (out_ == nullptr) return;
  if (rows_ % kHeaderEvery == 0) header();
  ++rows_;
  char objective[32], eta[16], stat[16], step[16], time[16], extra[16];
  format_or_dash(objective, sizeof(objective), "%15.8e", 15, r.objective);
  format_or_dash(eta, sizeof(eta), "%8.1e", 8, r.eta);
  format_or_dash(stat, sizeof(stat), "%8.2e", 8, r.stationarity);
  format_or_dash(step, sizeof(step), "%8.2e", 8, r.step_norm);
  format_or_dash(time, sizeof(time), "%8.2e", 8, r.time_s);
  char text[256];
  int n = std::snprintf(text, sizeof(text), "%4d %s %s %s %5d %s %s", r.iteration, objective, eta,
                        stat, r.inner_iterations, step, time);
  if (columns_.gap) {
    format_or_dash(extra, sizeof(extra), "%8.2e", 8, r.gap);
    n += std::snprintf(text + n, sizeof(text) - n, " %s", extra);
  }
  if (columns_.rho) {
    format_or_dash(extra, sizeof(extra), "%8.1e", 8, r.rho);
    n += std::snprintf(text + n, sizeof(text) - n, " %s", extra);
  }
  if (columns_.max_violation) {
    format_or_dash(extra, sizeof(extra), "%8.2e", 8, r.max_violation);
    std::snprintf(text + n, sizeof(text) - n, " %s", extra);
  }
  *out_ << text << '\n';
}

void IterationLog::line(const char* text) {
  if (out_ == nullptr) return;
  *out_ << "     " << text << '\n';
}

}  // namespace tron::core
