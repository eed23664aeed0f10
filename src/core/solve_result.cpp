// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Human-readable reports of a SolveResult.
#include "tron/core/solve_result.hpp"

#include <cstdio>
#include <string>

namespace tron::core {

std::string SolveResult::brief_report() const {
  char text[320];
  std::snprintf(text, sizeof(text),
                "%s: %s after %d iterations (%d inner), objective %.10e -> %.10e, %.3e s",
                solver.empty() ? "solver" : solver.c_str(), std::string(to_string(status)).c_str(),
                iterations, inner_iterations, initial_objective, objective, time_s);
  return text;
}

std::string SolveResult::full_report() const {
  std::string out;
  char line[320];
  std::snprintf(line, sizeof(line), "solver              %s\n",
                solver.empty() ? "-" : solver.c_str());
  out += line;
  std::snprintf(line, sizeof(line), "variables           %ld\n", static_cast<long>(y.size()));
  out += line;
  std::snprintf(line, sizeof(line), "max-terms           %zu\n", theta.size());
  out += line;
  std::snprintf(line, sizeof(line), "objective initial   %.15e\n", initial_objective);
  out += line;
  std::snprintf(line, sizeof(line), "objective final     %.15e\n", objective);
  out += line;
  std::snprintf(line, sizeof(line), "objective change    %.6e\n", objective - initial_objective);
  out += line;
  std::snprintf(line, sizeof(line), "stationarity        %.6e\n", stationarity);
  out += line;
  std::snprintf(line, sizeof(line),
                "iterations          %d outer, %d inner, %d line-search trials, %d regularised, "
                "%d inner solves short of eps_k\n",
                iterations, inner_iterations, line_search_steps, regularized_steps,
                failed_inner_solves);
  out += line;
  std::snprintf(line, sizeof(line), "time                %.6e s solve, %.6e s setup\n", time_s,
                setup_time_s);
  out += line;
  std::snprintf(line, sizeof(line), "termination         %s\n",
                std::string(to_string(status)).c_str());
  out += line;
  out += "message             " + message + "\n";
  return out;
}

}  // namespace tron::core
