// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Sparsity counts and the markdown summary table.
#include "experiments/summary.hpp"

#include <cmath>
#include <cstdio>

#include "experiments/output.hpp"

namespace tron::experiments {
namespace {

std::string number(const char* format, double value) {
  if (!std::isfinite(value)) return "-";
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

std::string count(const std::optional<SparsityCounts>& s, int SparsityCounts::*field) {
  if (!s || s->total == 0) return "-";
  return std::to_string((*s).*field) + "/" + std::to_string(s->total);
}

}  // namespace

SparsityCounts count_sparsity(const Eigen::Ref<const Eigen::VectorXd>& values) {
  SparsityCounts c;
  c.total = static_cast<int>(values.size());
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const double a = std::abs(values[i]);
    c.below_1e8 += a < 1e-8;
    c.below_1e6 += a < 1e-6;
    c.below_1e4 += a < 1e-4;
  }
  return c;
}

std::string summary_markdown(const std::vector<SummaryRow>& rows) {
  bool clearance = false, goal = false;
  for (const SummaryRow& r : rows) {
    clearance = clearance || std::isfinite(r.min_clearance);
    goal = goal || std::isfinite(r.goal_distance);
  }
  std::string out = "# tron run summary\n\n";
  out += "| task | solver | status | objective | time_s | outer | inner | <1e-8 | <1e-6 | <1e-4 |";
  if (clearance) out += " min clearance |";
  if (goal) out += " goal distance |";
  out += "\n|---|---|---|---:|---:|---:|---:|---:|---:|---:|";
  if (clearance) out += "---:|";
  if (goal) out += "---:|";
  out += "\n";
  for (const SummaryRow& r : rows) {
    out += "| " + r.task + " | " + r.solver + " | " + r.status + " | " +
           number("%.12g", r.objective) + " | " + number("%.3e", r.time_s) + " | " +
           std::to_string(r.outer_iterations) + " | " + std::to_string(r.inner_iterations) +
           " | " + count(r.sparsity, &SparsityCounts::below_1e8) + " | " +
           count(r.sparsity, &SparsityCounts::below_1e6) + " | " +
           count(r.sparsity, &SparsityCounts::below_1e4) + " |";
    if (clearance) out += " " + number("%.3e", r.min_clearance) + " |";
    if (goal) out += " " + number("%.3e", r.goal_distance) + " |";
    out += "\n";
  }
  return out;
}

void write_summary(const std::string& path, const std::vector<SummaryRow>& rows) {
  write_text_file(path, summary_markdown(rows));
}

}  // namespace tron::experiments
