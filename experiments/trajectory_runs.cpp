// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The runs of the three trajectory tasks behind `tron run`: solve, write results and figures,
// summarise.
#include "experiments/trajectory_runs.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <type_traits>
#include <ostream>

#include "experiments/diffdrive.hpp"
#include "experiments/needle.hpp"
#include "experiments/output.hpp"
#include "experiments/satellite.hpp"
#include "experiments/satellite_limited.hpp"
#include "tron/io/result_json.hpp"
#include "tron/solvers/admm.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace tron::experiments {
namespace {

using Solve = std::function<solvers::TrajectoryResult()>;

struct SolverRun {
  const char* name;
  Solve solve;
};

// Runs each selected solver, writes DIR/TASK/SOLVER.json and returns the summary rows.
std::vector<SummaryRow> run_task(const std::string& task,
                                 const ocp::Problem& problem,
                                 const Eigen::VectorXd& goal,
                                 const std::vector<SolverRun>& runs,
                                 const std::function<double(const ocp::StateTrajectory&)>& clearance,
                                 const RunOptions& options) {
  const std::string dir = options.out_dir + "/" + task;
  std::filesystem::create_directories(dir);
  std::vector<SummaryRow> rows;
  for (const SolverRun& run : runs) {
    if (!options.wants(run.name)) continue;
    if (options.stopped()) break;  // an interrupt: start no further solver
    if (options.progress != nullptr) {
      *options.progress << task << "  " << run.name << " ..." << std::flush;
    }
    solvers::TrajectoryResult r = run.solve();
    options.mark_interrupted(r);
    TrajectoryMetrics metrics;
    metrics.sparsity = control_sparsity(problem, r.u);
    metrics.goal_distance = (r.x.col(problem.horizon()) - goal).norm();
    if (clearance) metrics.min_clearance = clearance(r.x);

    io::ResultJsonExtras extras;
    extras.strings.push_back({"experiment", task});
    extras.numbers.push_back({"goal_distance", metrics.goal_distance});
    if (metrics.sparsity.total > 0) {
      extras.numbers.push_back({"sparse_below_1e-8", metrics.sparsity.below_1e8});
      extras.numbers.push_back({"sparse_below_1e-6", metrics.sparsity.below_1e6});
      extras.numbers.push_back({"sparse_below_1e-4", metrics.sparsity.below_1e4});
      extras.numbers.push_back({"sparse_total", metrics.sparsity.total});
    }
    if (clearance) extras.numbers.push_back({"min_clearance", metrics.min_clearance});
    io::write_result_json(dir + "/" + run.name + ".json", r, extras);

    SummaryRow row;
    row.task = task;
    row.solver = run.name;
    row.status = std::string(core::to_string(r.status));
    row.objective = r.objective;
    row.time_s = r.time_s;
    row.outer_iterations = r.iterations;
    row.inner_iterations = r.inner_iterations;
    if (metrics.sparsity.total > 0) row.sparsity = metrics.sparsity;
    row.min_clearance = metrics.min_clearance;
    row.goal_distance = metrics.goal_distance;
    rows.push_back(row);
    if (options.progress != nullptr) {
      char text[256];
      std::snprintf(text, sizeof(text), " %-16s objective %.8g  %d/%d its  %.3g s", row.status.c_str(),
                    r.objective, r.iterations, r.inner_iterations, r.time_s);
      *options.progress << text;
      if (std::isfinite(r.gap)) *options.progress << "  gap " << r.gap;
      if (clearance) *options.progress << "  clearance " << metrics.min_clearance;
      if (metrics.sparsity.total > 0) {
        *options.progress << "  zeros " << metrics.sparsity.below_1e8 << "/"
                          << metrics.sparsity.total;
      }
      *options.progress << '\n';
    }
  }
  if (options.figures && !rows.empty() && !options.stopped()) {
    if (run_figure_script(source_path("scripts/plot_experiments.py"), {options.out_dir, task},
                          options.progress) &&
        options.progress != nullptr) {
      *options.progress << task << "  figures in " << dir << "/\n";
    }
  }
  return rows;
}

// The log and the stop callback of `options` in a solver's options.
template <class SolverOptions>
SolverOptions with_reporting(SolverOptions o, const RunOptions& options) {
  o.log = options.log;
  o.callback = options.stop_callback();
  return o;
}

template <class Task>
std::vector<SolverRun> standard_runs(const Task& task, const ocp::Problem& problem, bool admm,
                                     const RunOptions& options) {
  std::vector<SolverRun> runs;
  runs.push_back({"tron", [&task, &problem, &options] {
                    solvers::TronIlqr solver(problem, with_reporting(task.tron_options(), options));
                    return solver.solve(task.initial_controls());
                  }});
  // The paper's own setting: eta fixed at the paper's value.
  runs.push_back({"tron_paper", [&task, &problem, &options] {
                    solvers::TronIlqrOptions o = with_reporting(task.paper_tron_options(), options);
                    solvers::TronIlqr solver(problem, o);
                    return solver.solve(task.initial_controls());
                  }});
  runs.push_back({"ilqr", [&task, &problem, &options] {
                    solvers::Ilqr solver(problem, with_reporting(task.ilqr_options(), options));
                    return solver.solve(task.initial_controls());
                  }});
  if constexpr (!std::is_same_v<Task, DiffDriveTask>) {
    if (admm) {
      runs.push_back({"admm", [&task, &problem, &options] {
                        solvers::Admm solver(problem, with_reporting(task.admm_options(), options));
                        return solver.solve(task.initial_controls());
                      }});
    }
  }
  return runs;
}

}  // namespace

SparsityCounts control_sparsity(const ocp::Problem& problem, const ocp::ControlTrajectory& u) {
  std::vector<int> components;
  const ocp::Cost& stage = problem.stage_cost();
  for (int i = 0; i < stage.num_max_terms(); ++i) {
    int index = -1;
    double weight = 0.0;
    if (stage.max_term(i).is_control_l1(&index, &weight)) components.push_back(index);
  }
  Eigen::VectorXd values(static_cast<Eigen::Index>(components.size()) * u.cols());
  Eigen::Index k = 0;
  for (Eigen::Index t = 0; t < u.cols(); ++t) {
    for (int index : components) values(k++) = u(index, t);
  }
  return count_sparsity(values);
}

std::vector<SummaryRow> run_diffdrive(const RunOptions& options) {
  DiffDriveTask task;
  if (options.quick) task.iterations = 20;
  const ocp::Problem problem = task.problem();
  return run_task("diffdrive", problem, DiffDriveTask::goal(),
                  standard_runs(task, problem, false, options),
                  [&task](const ocp::StateTrajectory& x) { return task.min_clearance(x); },
                  options);
}

std::vector<SummaryRow> run_needle(const RunOptions& options) {
  NeedleTask task;
  if (options.quick) task.iterations = 10;
  const ocp::Problem problem = task.problem();
  Eigen::VectorXd goal(6);
  goal << -1.5, -1.5, 2.8, 0.0, 0.0, 0.0;
  return run_task("needle", problem, goal, standard_runs(task, problem, true, options), {},
                  options);
}

std::vector<SummaryRow> run_satellite(const RunOptions& options) {
  SatelliteTask task;
  if (options.quick) task.iterations = 30;
  const ocp::Problem problem = task.problem();
  return run_task("satellite", problem, Eigen::VectorXd::Zero(6),
                  standard_runs(task, problem, true, options), {}, options);
}

std::vector<SummaryRow> run_satellite_limited(const RunOptions& options) {
  SatelliteLimitedTask task;
  if (options.quick) task.iterations = 30;
  const ocp::Problem problem = task.problem();
  return run_task("satellite-limited", problem, Eigen::VectorXd::Zero(6),
                  standard_runs(task, problem, true, options), {}, options);
}

}  // namespace tron::experiments
