// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// One-line and multi-line summaries of a trajectory solve (after Ceres's Solver::Summary).
#include "tron/solvers/trajectory_result.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace tron::solvers {
namespace {

std::string format(const char* fmt, double value) {
  char text[64];
  if (std::isnan(value)) return "-";
  std::snprintf(text, sizeof(text), fmt, value);
  return text;
}

}  // namespace

ProblemSize problem_size(const ocp::Problem& problem) {
  ProblemSize size;
  size.horizon = problem.horizon();
  size.state_dim = problem.state_dim();
  size.control_dim = problem.control_dim();
  size.stage_max_terms = problem.stage_cost().num_max_terms();
  size.terminal_max_terms = problem.terminal_cost().num_max_terms();
  size.pieces = problem.horizon() * problem.stage_cost().num_pieces() +
                problem.terminal_cost().num_pieces();
  return size;
}

std::string TrajectoryResult::brief_report() const {
  const std::string name = solver.empty() ? "solver" : solver;
  char text[320];
  std::snprintf(text, sizeof(text),
                "%s: %.*s, %d iterations (%d inner), objective %.10e -> %.10e, %.3e s", name.c_str(),
                static_cast<int>(core::to_string(status).size()), core::to_string(status).data(),
                iterations, inner_iterations, initial_objective, objective, time_s);
  std::string out = text;
  if (!std::isnan(gap)) out += ", gap " + format("%.2e", gap);
  return out;
}

std::string TrajectoryResult::full_report() const {
  std::string out;
  char line[256];
  const std::string name = solver.empty() ? "solver" : solver;
  out += name + " report\n";
  std::snprintf(line, sizeof(line),
                "  problem: T = %d, n = %d, m = %d, max-terms %d per stage + %d terminal, %d pieces\n",
                problem_size.horizon, problem_size.state_dim, problem_size.control_dim,
                problem_size.stage_max_terms, problem_size.terminal_max_terms, problem_size.pieces);
  out += line;
  std::snprintf(line, sizeof(line), "  objective: initial %.12e, final %.12e, change %.6e\n",
                initial_objective, objective, objective - initial_objective);
  out += line;
  if (!std::isnan(lower_bound) || !std::isnan(gap)) {
    out += "  certificate: lower bound " + format("%.12e", lower_bound) + ", relative gap " +
           format("%.3e", gap) + "\n";
  }
  if (!certificate_note.empty()) out += "  certificate: " + certificate_note + "\n";
  if (!std::isnan(stationarity)) {
    out += "  stationarity " + format("%.3e", stationarity) + ", complementarity " +
           format("%.3e", complementarity) + ", final eta " + format("%.3e", final_eta) + "\n";
  }
  std::snprintf(line, sizeof(line),
                "  counts: %d outer, %d inner iterations, %d line-search steps, %d rejected\n",
                iterations, inner_iterations, line_search_steps, rejected_steps);
  out += line;
  std::snprintf(line, sizeof(line),
                "  time: %.6f s solve (derivatives %.6f, backward %.6f, line search %.6f, dual "
                "update %.6f, certificate %.6f), setup %.6f s\n",
                time_s, times.derivatives_s, times.backward_pass_s, times.line_search_s,
                times.dual_update_s, times.certificate_s, setup_time_s);
  out += line;
  out += "  termination: " + std::string(core::to_string(status)) + " (" + message + ")\n";
  return out;
}

}  // namespace tron::solvers
