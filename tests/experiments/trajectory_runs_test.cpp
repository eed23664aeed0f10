// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// `tron run` for the trajectory tasks (quick settings): every result file's objective equals
// the true cost recomputed from its controls, its trajectory is the rollout of those controls,
// and the summary rows agree with the files.
#include "experiments/trajectory_runs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "experiments/diffdrive.hpp"
#include "experiments/needle.hpp"
#include "experiments/satellite.hpp"
#include "tron/io/result_json.hpp"

namespace tron::experiments {
namespace {

std::string scratch_dir(const std::string& name) {
  const std::string dir = std::string(TRON_BINARY_DIR) + "/test_output/" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

void check_files(const std::string& dir,
                 const std::string& task,
                 const ocp::Problem& problem,
                 const std::vector<SummaryRow>& rows,
                 const std::vector<std::string>& solvers) {
  ASSERT_EQ(rows.size(), solvers.size());
  for (std::size_t k = 0; k < solvers.size(); ++k) {
    const std::string path = dir + "/" + task + "/" + solvers[k] + ".json";
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    const io::ResultFile file = io::read_result_json(path);
    const solvers::TrajectoryResult& r = file.result;
    ASSERT_EQ(r.u.rows(), problem.control_dim());
    ASSERT_EQ(r.u.cols(), problem.horizon());
    const double recomputed = problem.objective(r.u);
    EXPECT_NEAR(r.objective, recomputed, 1e-10 * std::max(1.0, std::abs(recomputed)))
        << task << "/" << solvers[k];
    ocp::StateTrajectory x;
    ASSERT_TRUE(problem.rollout(r.u, x));
    EXPECT_LT((x - r.x).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + x.cwiseAbs().maxCoeff()));
    EXPECT_FALSE(r.history.empty());
    EXPECT_EQ(rows[k].solver, solvers[k]);
    EXPECT_EQ(rows[k].objective, r.objective);
    // The reported objective is one of the history's (TRON: the lowest, its best iterate).
    double lowest = INFINITY, nearest = INFINITY;
    for (const core::IterationRecord& row : r.history) {
      lowest = std::min(lowest, row.objective);
      nearest = std::min(nearest, std::abs(row.objective - r.objective));
    }
    EXPECT_LE(nearest, 1e-12 * std::max(1.0, r.objective)) << task << "/" << solvers[k];
    if (solvers[k].rfind("tron", 0) == 0) {
      EXPECT_NEAR(r.objective, lowest, 1e-12 * std::max(1.0, r.objective)) << task << "/" << solvers[k];
    }
  }
}

RunOptions quick(const std::string& dir) {
  RunOptions options;
  options.out_dir = dir;
  options.quick = true;
  options.figures = false;
  return options;
}

TEST(TrajectoryRuns, SatelliteFilesHoldTheirTrueObjectives) {
  const std::string dir = scratch_dir("satellite");
  const auto rows = run_satellite(quick(dir));
  check_files(dir, "satellite", SatelliteTask{}.problem(), rows, {"tron", "tron_paper", "ilqr", "admm"});
  for (const SummaryRow& row : rows) {
    ASSERT_TRUE(row.sparsity.has_value());
    EXPECT_EQ(row.sparsity->total, 300);
  }
}

TEST(TrajectoryRuns, NeedleFilesHoldTheirTrueObjectives) {
  const std::string dir = scratch_dir("needle");
  const auto rows = run_needle(quick(dir));
  check_files(dir, "needle", NeedleTask{}.problem(), rows, {"tron", "tron_paper", "ilqr", "admm"});
  for (const SummaryRow& row : rows) EXPECT_EQ(row.sparsity->total, 100);
}

TEST(TrajectoryRuns, DiffDriveFilesHoldTheirTrueObjectivesAndClearances) {
  const std::string dir = scratch_dir("diffdrive");
  RunOptions options = quick(dir);
  const auto rows = run_diffdrive(options);
  const DiffDriveTask task;
  check_files(dir, "diffdrive", task.problem(), rows, {"tron", "tron_paper", "ilqr"});
  for (const SummaryRow& row : rows) {
    const io::ResultFile file = io::read_result_json(dir + "/diffdrive/" + row.solver + ".json");
    EXPECT_NEAR(row.min_clearance, task.min_clearance(file.result.x), 1e-12);
    EXPECT_FALSE(row.sparsity.has_value());
  }
}

TEST(TrajectoryRuns, SolverSelectionIsHonoured) {
  const std::string dir = scratch_dir("selection");
  RunOptions options = quick(dir);
  options.solvers = {"admm"};
  const auto rows = run_satellite(options);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].solver, "admm");
  EXPECT_FALSE(std::filesystem::exists(dir + "/satellite/tron.json"));
}

}  // namespace
}  // namespace tron::experiments
