// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// `tron solve PROBLEM.json`: reads a problem of the linear format (docs/problem-format.md),
// solves it from zero controls with TRON-iLQR (default), iLQR or ADMM, prints the iteration log
// and a brief report, and writes the result file (docs/cli.md). Bad input exits with code 2 before
// anything is written.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "interrupt.hpp"
#include "tron/io/linear_problem.hpp"
#include "tron/io/result_json.hpp"
#include "tron/ocp/constraints.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/solvers/admm.hpp"
#include "tron/solvers/augmented_lagrangian.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/trajectory_result.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace tron::apps {
namespace {

constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
/// Exit code of a solve that ran but found the constraints impossible to meet (status
/// infeasible; the least violating result is still reported and written).
constexpr int kInfeasibleExitCode = 3;

/// What the user asked for; NaN / 0 mark options left at the solver's default.
struct SolveSettings {
  std::string problem_path;
  std::string solver = "tron";
  std::string out_path;
  int max_iterations = 0;
  double tolerance = kUnset;
  double eta = kUnset;
  double eta_decrease = kUnset;
  double eta_min = kUnset;
  double time_limit_s = kUnset;
  double rho = kUnset;
  double violation_tolerance = kUnset;
  int verbosity = 1;
  bool quiet = false;
};

/// Builds the solver (bad options or an unsuitable problem throw before anything is printed),
/// calls `ready`, then solves from zero controls.
using SolverRun = solvers::TrajectoryResult (*)(const ocp::Problem&,
                                                const SolveSettings&,
                                                std::ostream* log,
                                                const std::function<void()>& ready);

/// One solver of `--solver`. To add one: write its run function below, add an entry here and
/// its name to the IsMember check; an entry with a null `run` is listed but exits with code 2.
struct SolverEntry {
  const char* name;
  const char* unavailable_reason;  ///< why `run` is null, else nullptr
  SolverRun run;
};

void reject_tron_only_options(const SolveSettings& s, const char* solver) {
  for (const auto& [value, flag] : {std::pair{s.eta, "--eta"},
                                    std::pair{s.eta_decrease, "--eta-decrease"},
                                    std::pair{s.eta_min, "--eta-min"}}) {
    if (!std::isnan(value)) {
      throw UsageError(std::string(flag) + " applies to --solver tron only, not " + solver);
    }
  }
}

/// TRON's eta schedule (--eta, --eta-decrease, --eta-min), the time limit, the log and the
/// interrupt callback, for TronIlqrOptions and AugmentedLagrangianOptions alike.
template <class Options>
void apply_schedule_and_reporting(const SolveSettings& s, std::ostream* log, Options& options) {
  if (!std::isnan(s.eta)) {
    options.schedule.eta_initial = s.eta;
    // A small --eta alone should not clash with the default floor of the schedule.
    if (std::isnan(s.eta_min)) options.schedule.eta_min = std::min(options.schedule.eta_min, s.eta);
  }
  if (!std::isnan(s.eta_decrease)) options.schedule.eta_decrease = s.eta_decrease;
  if (!std::isnan(s.eta_min)) options.schedule.eta_min = s.eta_min;
  if (!std::isnan(s.time_limit_s)) options.time_limit_s = s.time_limit_s;
  options.log = log;
  options.verbosity = s.verbosity;
  options.callback = stop_on_interrupt();
}

solvers::TrajectoryResult run_tron(const ocp::Problem& problem,
                                   const SolveSettings& s,
                                   std::ostream* log,
                                   const std::function<void()>& ready) {
  solvers::TronIlqrOptions options;
  if (s.max_iterations > 0) options.max_iterations = s.max_iterations;
  if (!std::isnan(s.tolerance)) {
    options.gap_tolerance = s.tolerance;
    options.stationarity_tolerance = s.tolerance;
  }
  apply_schedule_and_reporting(s, log, options);
  solvers::TronIlqr solver(problem, options);
  ready();
  const ocp::ControlTrajectory u0 =
      ocp::ControlTrajectory::Zero(problem.control_dim(), problem.horizon());
  return solver.solve(u0);
}

solvers::TrajectoryResult run_ilqr(const ocp::Problem& problem,
                                   const SolveSettings& s,
                                   std::ostream* log,
                                   const std::function<void()>& ready) {
  reject_tron_only_options(s, "ilqr");
  solvers::IlqrOptions options;
  if (s.max_iterations > 0) options.max_iterations = s.max_iterations;
  if (!std::isnan(s.tolerance)) options.gradient_tolerance = s.tolerance;
  if (!std::isnan(s.time_limit_s)) options.time_limit_s = s.time_limit_s;
  options.log = log;
  options.verbosity = s.verbosity;
  options.callback = stop_on_interrupt();
  solvers::Ilqr solver(problem, options);
  ready();
  const ocp::ControlTrajectory u0 =
      ocp::ControlTrajectory::Zero(problem.control_dim(), problem.horizon());
  return solver.solve(u0);
}

solvers::TrajectoryResult run_admm(const ocp::Problem& problem,
                                   const SolveSettings& s,
                                   std::ostream* log,
                                   const std::function<void()>& ready) {
  reject_tron_only_options(s, "admm");
  solvers::AdmmOptions options;
  if (s.max_iterations > 0) options.max_iterations = s.max_iterations;
  if (!std::isnan(s.tolerance)) {
    options.primal_tolerance = s.tolerance;
    options.dual_tolerance = s.tolerance;
  }
  if (!std::isnan(s.rho)) options.rho = s.rho;
  if (!std::isnan(s.time_limit_s)) options.time_limit_s = s.time_limit_s;
  options.log = log;
  options.verbosity = s.verbosity;
  options.callback = stop_on_interrupt();
  std::unique_ptr<solvers::Admm> solver;
  try {
    solver = std::make_unique<solvers::Admm>(problem, options);
  } catch (const std::invalid_argument& e) {
    // ADMM handles L1 costs on controls only: name the file so the user knows why.
    throw UsageError(s.problem_path + ": --solver admm: " + e.what());
  }
  ready();
  const ocp::ControlTrajectory u0 =
      ocp::ControlTrajectory::Zero(problem.control_dim(), problem.horizon());
  return solver->solve(u0);
}

/// `{"multipliers": {"stage": [t][i][r], "terminal": [i][r]}}`: the final multiplier of row r of
/// constraint i (lambda >= 0 for inequalities), in the order of io::to_constraints; stage
/// entries at steps where a constraint does not apply are 0.
std::string multipliers_to_json(const ocp::Constraints& constraints,
                                const ocp::ConstraintValues& multipliers) {
  const int T = multipliers.horizon();
  auto rows = [](const Eigen::Ref<const Eigen::VectorXd>& v) {
    nlohmann::json out = nlohmann::json::array();
    for (Eigen::Index r = 0; r < v.size(); ++r) out.push_back(v[r]);
    return out;
  };
  nlohmann::json stage = nlohmann::json::array();
  for (int t = 0; t < T; ++t) {
    nlohmann::json step = nlohmann::json::array();
    for (int i = 0; i < constraints.num_stage(); ++i) step.push_back(rows(multipliers.at(t, i)));
    stage.push_back(std::move(step));
  }
  nlohmann::json terminal = nlohmann::json::array();
  for (int i = 0; i < constraints.num_terminal(); ++i) terminal.push_back(rows(multipliers.at(T, i)));
  nlohmann::json doc;
  doc["multipliers"] = {{"stage", std::move(stage)}, {"terminal", std::move(terminal)}};
  return doc.dump();
}

/// Problems with state bounds or linear path constraints: the augmented Lagrangian with the
/// chosen solver inside (tron: TRON's smoothing and dual update merged into its outer loop).
solvers::TrajectoryResult run_constrained(const ocp::Problem& problem,
                                          const ocp::Constraints& constraints,
                                          const SolveSettings& s,
                                          std::ostream* log,
                                          const std::function<void()>& ready,
                                          std::string* multipliers_json) {
  solvers::AugmentedLagrangianOptions options;
  if (s.solver == "ilqr") {
    options.method = solvers::AugmentedLagrangianInner::kIlqr;
    reject_tron_only_options(s, "ilqr");
  } else if (s.solver == "admm") {
    options.method = solvers::AugmentedLagrangianInner::kAdmm;
    reject_tron_only_options(s, "admm");
    if (!std::isnan(s.rho)) options.admm.rho = s.rho;
  }
  if (s.max_iterations > 0) options.max_iterations = s.max_iterations;
  if (!std::isnan(s.tolerance)) options.stationarity_tolerance = s.tolerance;
  if (!std::isnan(s.violation_tolerance)) options.constraint_tolerance = s.violation_tolerance;
  apply_schedule_and_reporting(s, log, options);
  std::unique_ptr<solvers::AugmentedLagrangian> solver;
  try {
    solver = std::make_unique<solvers::AugmentedLagrangian>(problem, constraints, options);
  } catch (const std::invalid_argument& e) {
    throw UsageError(s.problem_path + ": --solver " + s.solver + ": " + e.what());
  }
  ready();
  const ocp::ControlTrajectory u0 =
      ocp::ControlTrajectory::Zero(problem.control_dim(), problem.horizon());
  solvers::TrajectoryResult result = solver->solve(u0);
  *multipliers_json = multipliers_to_json(constraints, solver->multipliers());
  return result;
}

constexpr SolverEntry kSolvers[] = {
    {"tron", nullptr, &run_tron},
    {"ilqr", nullptr, &run_ilqr},
    {"admm", nullptr, &run_admm},
};

const SolverEntry& find_solver(const std::string& name) {
  for (const SolverEntry& entry : kSolvers) {
    if (name == entry.name) return entry;
  }
  throw UsageError("--solver " + name + ": unknown solver");  // CLI11 checks first
}

// Fails early (before solving) when the result could not be written at all.
void check_output_path(const std::string& path) {
  if (path.empty()) throw UsageError("--out: empty file name");
  const auto slash = path.find_last_of('/');
  if (slash + 1 == path.size()) throw UsageError("--out " + path + ": not a file name");
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash == 0 ? 1 : slash);
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    throw UsageError("--out " + path + ": directory " + dir + " does not exist or is not writable");
  }
}

std::string format(const char* pattern, double value) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

void print_header(const ocp::Problem& problem,
                  const std::string& path,
                  const char* solver,
                  const io::LinearConstraintsSpec& constraints,
                  bool augmented_lagrangian) {
  const ocp::Cost& stage = problem.stage_cost();
  const ocp::Cost& terminal = problem.terminal_cost();
  std::string what;
  if (constraints.u_min.size() + constraints.u_max.size() > 0) what += ", u bounds";
  if (constraints.x_min.size() + constraints.x_max.size() > 0) what += ", x bounds";
  if (!constraints.linear.empty()) {
    what += ", " + std::to_string(constraints.linear.size()) + " linear constraint" +
            (constraints.linear.size() == 1 ? "" : "s");
  }
  std::printf("tron solve %s: T = %d, n = %d, m = %d, %d stage and %d terminal max-terms%s%s; "
              "solver %s%s\n",
              path.c_str(), problem.horizon(), problem.state_dim(), problem.control_dim(),
              stage.num_max_terms(), terminal.num_max_terms(), what.c_str(),
              problem.is_convex_linear() ? " (convex)" : "", solver,
              augmented_lagrangian ? " (augmented Lagrangian)" : "");
  std::fflush(stdout);
}

void print_report(const solvers::TrajectoryResult& r) {
  std::cout << "status      " << core::to_string(r.status) << ": " << r.message << "\n"
            << "objective   " << format("%.10e", r.objective) << " (initial "
            << format("%.10e", r.initial_objective) << ")\n";
  if (std::isfinite(r.lower_bound)) {
    std::cout << "lower bound " << format("%.10e", r.lower_bound) << " (certified relative gap "
              << format("%.2e", r.gap) << ")\n";
  }
  if (std::isfinite(r.max_violation) || r.status == core::Status::kInfeasible) {
    std::cout << "violation   " << format("%.3e", r.max_violation) << " (max over constraints)\n";
  }
  std::cout << "iterations  " << r.iterations << " outer, " << r.inner_iterations << " inner\n"
            << "time        " << format("%.3e", r.time_s) << " s (setup "
            << format("%.3e", r.setup_time_s) << " s)\n";
}

void run_solve(const SolveSettings& s) {
  const SolverEntry& entry = find_solver(s.solver);
  if (!std::isnan(s.rho) && s.solver != "admm") {
    throw UsageError("--rho applies to --solver admm only, not " + s.solver);
  }
  if (entry.run == nullptr) throw UsageError("--solver " + s.solver + ": " + entry.unavailable_reason);
  if (!s.out_path.empty()) check_output_path(s.out_path);

  // Bad files throw std::invalid_argument naming the path and the field: exit code 2.
  const io::LinearProblemSpec spec = io::read_linear_problem(s.problem_path);
  const ocp::Problem problem = io::to_problem(spec);
  // Every constraint, control bounds included, goes to the augmented Lagrangian (the problem
  // carries the control bounds too, for solvers that keep them in their backward pass).
  const bool augmented_lagrangian = !spec.constraints.empty();
  const ocp::Constraints constraints =
      augmented_lagrangian ? io::to_constraints(spec, true) : ocp::Constraints();
  if (!augmented_lagrangian && !std::isnan(s.violation_tolerance)) {
    throw UsageError("--violation-tolerance applies to problems with \"constraints\" only");
  }

  std::ostream* log = s.quiet || s.verbosity == 0 ? nullptr : &std::cout;
  // Ctrl-C stops the solver at the end of its iteration; the best result is still reported
  // and written (status interrupted), then the command exits with 130 (apps/interrupt.hpp).
  InterruptScope interrupt_scope;
  const auto ready = [&] {
    if (!s.quiet) {
      print_header(problem, s.problem_path, entry.name, spec.constraints, augmented_lagrangian);
    }
  };
  std::string multipliers_json;
  solvers::TrajectoryResult result =
      augmented_lagrangian ? run_constrained(problem, constraints, s, log, ready, &multipliers_json)
                           : entry.run(problem, s, log, ready);
  result.status = interrupted_status(result.status);
  if (result.status == core::Status::kInterrupted) result.message = "interrupted (SIGINT); " + result.message;
  std::cout.flush();
  if (!s.quiet) print_report(result);

  if (!s.out_path.empty()) {
    io::ResultJsonExtras extras;
    extras.strings.emplace_back("problem", s.problem_path);
    extras.json_object = multipliers_json;
    io::write_result_json(s.out_path, result, extras);
    if (!s.quiet) std::cout << "wrote       " << s.out_path << "\n";
  }
  if (result.status == core::Status::kInterrupted) {
    std::cout.flush();
    std::exit(kInterruptedExitCode);
  }
  if (result.status == core::Status::kInfeasible) {
    std::cout.flush();
    std::cerr << "tron: " << s.problem_path << ": the constraints cannot be met (status infeasible, "
              << "max violation " << format("%.3e", result.max_violation) << ")\n";
    std::exit(kInfeasibleExitCode);
  }
}

}  // namespace

void register_solve_command(CLI::App& app) {
  auto settings = std::make_shared<SolveSettings>();
  auto* solve = app.add_subcommand(
      "solve", "Solve a problem file of the linear format (docs/problem-format.md)");
  solve->add_option("problem", settings->problem_path, "Problem file (JSON, tron.linear.v1)")
      ->required()
      ->type_name("PROBLEM.json");
  solve->add_option("--solver", settings->solver,
                    "Solver: tron (default), ilqr or admm (L1 costs on controls only)")
      ->check(CLI::IsMember({"tron", "ilqr", "admm"}))
      ->type_name("NAME");
  solve->add_option("--max-iterations", settings->max_iterations,
                    "Outer iterations (tron: dual updates; ilqr: iLQR iterations)")
      ->check(CLI::PositiveNumber)
      ->type_name("K");
  solve->add_option("--tolerance", settings->tolerance,
                    "tron: relative gap and stationarity tolerance; ilqr: gradient tolerance")
      ->check(CLI::PositiveNumber)
      ->type_name("E");
  solve->add_option("--out", settings->out_path, "Write the result (JSON) to this file")
      ->type_name("RESULT.json");
  solve->add_option("--eta", settings->eta, "tron: initial smoothing parameter eta")
      ->check(CLI::PositiveNumber)
      ->type_name("ETA");
  solve->add_option("--eta-decrease", settings->eta_decrease,
                    "tron: eta_{k+1} = max(eta_min, C eta_k), C in (0, 1]; 1 keeps eta fixed")
      ->check(CLI::Range(std::numeric_limits<double>::min(), 1.0))
      ->type_name("C");
  solve->add_option("--eta-min", settings->eta_min, "tron: floor of the eta schedule")
      ->check(CLI::PositiveNumber)
      ->type_name("ETA");
  solve->add_option("--rho", settings->rho, "admm: penalty rho of the augmented term (> 0)")
      ->check(CLI::PositiveNumber)
      ->type_name("RHO");
  solve->add_option("--violation-tolerance", settings->violation_tolerance,
                    "Problems with constraints: stop only when the max violation is below V "
                    "(default 1e-8)")
      ->check(CLI::PositiveNumber)
      ->type_name("V");
  solve->add_option("--time-limit", settings->time_limit_s, "Wall-time budget of the solve, seconds")
      ->check(CLI::PositiveNumber)
      ->type_name("S");
  solve->add_option("--verbosity", settings->verbosity,
                    "0: no iteration log; 1: one row per outer iteration; 2: also inner rows")
      ->check(CLI::Range(0, 2))
      ->type_name("V");
  solve->add_flag("-q,--quiet", settings->quiet, "Print nothing on success");
  solve->callback([settings] { run_solve(*settings); });
}

}  // namespace tron::apps
