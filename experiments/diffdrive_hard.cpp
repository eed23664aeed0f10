// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The hard-obstacle diff drive: the clearances as an autodiff constraint, the runs and their
// result files and summary rows.
#include "experiments/diffdrive_hard.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <utility>

#include "tron/io/result_json.hpp"
#include "tron/ocp/autodiff_constraint.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace tron::experiments {
namespace {

constexpr int kRows = 15;  // 11 discs, 4 walls

// -d_i(x) <= 0: for a disc |p - c| - (radius + robot); for a wall n'p - offset.
struct Clearances {
  std::vector<Obstacle> discs;
  double robot_radius, x_min, x_max, y_min, y_max;

  template <class S>
  void operator()(const Eigen::Matrix<S, 3, 1>& x, const Eigen::Matrix<S, 0, 1>&,
                  Eigen::Matrix<S, kRows, 1>& c) const {
    using std::sqrt;
    for (int i = 0; i < 11; ++i) {
      const S dx = x[0] - discs[i].centre[0], dy = x[1] - discs[i].centre[1];
      c[i] = (discs[i].radius + robot_radius) - sqrt(dx * dx + dy * dy);
    }
    c[11] = (x_min + robot_radius) - x[0];
    c[12] = (y_min + robot_radius) - x[1];
    c[13] = x[0] - (x_max - robot_radius);
    c[14] = x[1] - (y_max - robot_radius);
  }
};

// Writes DIR/diffdrive-hard/NAME.json and returns the summary row.
SummaryRow report(const DiffDriveHardTask& task, const char* name,
                  const solvers::TrajectoryResult& r, const RunOptions& options) {
  const std::string dir = options.out_dir + "/diffdrive-hard";
  std::filesystem::create_directories(dir);
  SummaryRow row;
  row.task = "diffdrive-hard";
  row.solver = name;
  row.status = std::string(core::to_string(r.status));
  row.objective = r.objective;
  row.time_s = r.time_s;
  row.outer_iterations = r.iterations;
  row.inner_iterations = r.inner_iterations;
  row.min_clearance = task.scene.min_clearance(r.x);
  row.goal_distance = (r.x.col(task.scene.horizon) - DiffDriveTask::goal()).norm();
  io::ResultJsonExtras extras;
  extras.strings.push_back({"experiment", row.task});
  extras.numbers.push_back({"goal_distance", row.goal_distance});
  extras.numbers.push_back({"min_clearance", row.min_clearance});
  io::write_result_json(dir + "/" + name + ".json", r, extras);
  if (options.progress != nullptr) {
    char text[256];
    std::snprintf(text, sizeof(text),
                  "diffdrive-hard  %s  %-16s objective %.8g  %d/%d its  %.3g s  clearance %.3g\n",
                  name, row.status.c_str(), r.objective, r.iterations, r.inner_iterations,
                  r.time_s, row.min_clearance);
    *options.progress << text;
  }
  return row;
}

}  // namespace

ocp::Problem DiffDriveHardTask::problem() const {
  // The scene's problem without its max-terms (the hinges).
  const ocp::Problem soft = scene.problem();
  ocp::Cost stage, terminal;
  stage.set_smooth(soft.stage_cost().smooth()->clone());
  terminal.set_smooth(soft.terminal_cost().smooth()->clone());
  return ocp::Problem(soft.horizon(), soft.x0(), soft.dynamics().clone(), std::move(stage),
                      std::move(terminal));
}

ocp::Constraints DiffDriveHardTask::constraints() const {
  const Clearances clearances{DiffDriveTask::obstacles(), scene.robot_radius, scene.x_min,
                              scene.x_max, scene.y_min, scene.y_max};
  ocp::Constraints cs;
  cs.add_stage(ocp::make_autodiff_inequality<3, 0, kRows>(clearances), 1);
  cs.add_terminal(ocp::make_autodiff_inequality<3, 0, kRows>(clearances));
  return cs;
}

solvers::AugmentedLagrangianOptions DiffDriveHardTask::options(
    solvers::AugmentedLagrangianInner inner) const {
  solvers::AugmentedLagrangianOptions o;
  o.method = inner;
  o.max_iterations = iterations;
  o.max_inner_iterations = inner_iterations;
  o.constraint_tolerance = tolerance;
  o.stationarity_tolerance = 1e-6;
  o.penalty_initial = penalty_initial;
  o.penalty_increase = penalty_increase;
  return o;
}

std::vector<SummaryRow> run_diffdrive_hard(const RunOptions& options) {
  DiffDriveHardTask task;
  if (options.quick) task.iterations = 20;
  if (options.quick) task.scene.iterations = 20;
  const ocp::Problem problem = task.problem();
  const ocp::Constraints constraints = task.constraints();
  const ocp::ControlTrajectory u0 = task.scene.initial_controls();
  std::vector<std::pair<const char*, std::function<solvers::TrajectoryResult()>>> runs;
  for (const auto& [name, inner] : {std::pair{"tron", solvers::AugmentedLagrangianInner::kTron},
                                    std::pair{"ilqr", solvers::AugmentedLagrangianInner::kIlqr}}) {
    runs.emplace_back(name, [&, inner = inner] {
      solvers::AugmentedLagrangianOptions o = task.options(inner);
      o.log = options.log;
      o.callback = options.stop_callback();
      solvers::AugmentedLagrangian solver(problem, constraints, o);
      return solver.solve(u0);
    });
  }
  const ocp::Problem penalised = task.scene.problem();
  runs.emplace_back("tron_penalty", [&] {
    solvers::TronIlqrOptions o = task.scene.tron_options();
    o.log = options.log;
    o.callback = options.stop_callback();
    solvers::TronIlqr solver(penalised, o);
    return solver.solve(u0);
  });
  std::vector<SummaryRow> rows;
  for (auto& [name, solve] : runs) {
    if (!options.wants(name)) continue;
    if (options.stopped()) break;
    solvers::TrajectoryResult r = solve();
    options.mark_interrupted(r);
    rows.push_back(report(task, name, r, options));
  }
  return rows;
}

}  // namespace tron::experiments
