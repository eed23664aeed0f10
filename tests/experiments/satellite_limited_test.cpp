// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The thrust-limited satellite: the box is set, TRON certifies a feasible optimum that obeys
// the discrete minimum principle (written out here with the RK4 matrices), and `tron run
// satellite-limited` (quick settings) writes feasible results for every solver.
#include "experiments/satellite_limited.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "experiments/trajectory_runs.hpp"
#include "tron/io/result_json.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace tron::experiments {
namespace {

TEST(SatelliteLimited, ProblemHasTheThrustBoxAndStaysConvexLinear) {
  const SatelliteLimitedTask task;
  const ocp::Problem problem = task.problem();
  ASSERT_TRUE(problem.has_control_bounds());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(problem.control_min()[i], -5e-3);
    EXPECT_EQ(problem.control_max()[i], 5e-3);
  }
  EXPECT_TRUE(problem.is_convex_linear());
  // The same objective as the unlimited task.
  const ocp::ControlTrajectory u = ocp::ControlTrajectory::Constant(3, 100, 1e-3);
  EXPECT_EQ(problem.objective(u), SatelliteTask{}.problem().objective(u));
}

// min_u 1/2|u|^2 + 100|u|_1 + lambda'u over |u_i| <= L is clip(-sign(lambda) max(|lambda| -
// 100, 0), L) per component, lambda_t = B' p_{t+1} with the costate p_T = 100 x_T,
// p_t = A' p_{t+1}: the optimum must be a fixed point of that map.
TEST(SatelliteLimited, TronCertifiesAFeasibleOptimumThatSatisfiesTheMinimumPrinciple) {
  const SatelliteLimitedTask task;
  const ocp::Problem problem = task.problem();
  solvers::TronIlqrOptions options = task.tron_options();
  options.verbosity = 0;
  solvers::TronIlqr tron(problem, options);
  ASSERT_TRUE(tron.certifies());
  const solvers::TrajectoryResult r = tron.solve(task.initial_controls());
  EXPECT_EQ(r.status, core::Status::kConverged) << r.message;
  EXPECT_EQ(problem.control_bound_violation(r.u), 0.0);
  EXPECT_LE(r.gap, 1e-6) << r.full_report();
  EXPECT_LE(r.lower_bound, r.objective);

  // The limits cost something: the limited optimum lies above the unlimited one's bound.
  solvers::TronIlqrOptions free_options = SatelliteTask{}.tron_options();
  free_options.verbosity = 0;
  const ocp::Problem free_problem = SatelliteTask{}.problem();
  solvers::TronIlqr free_tron(free_problem, free_options);
  const solvers::TrajectoryResult free_r = free_tron.solve(task.initial_controls());
  EXPECT_GT(r.lower_bound, free_r.objective);

  Eigen::Matrix<double, 6, 6> A;
  Eigen::Matrix<double, 6, 3> B;
  SatelliteTask::model().rk4(task.dt, A, B);
  Eigen::Matrix<double, 6, 1> p = task.terminal_weight * r.x.col(task.horizon);
  const double L = task.thrust_limit;
  double worst = 0.0;
  int in_band = 0;
  for (int t = task.horizon - 1; t >= 0; --t) {
    const Eigen::Vector3d lambda = B.transpose() * p;
    for (int i = 0; i < 3; ++i) {
      const double excess = std::abs(lambda[i]) - task.l1_weight;
      const double best = excess > 0.0 ? -std::copysign(std::min(excess, L), lambda[i]) : 0.0;
      worst = std::max(worst, std::abs(best - r.u(i, t)));
      if (excess > 0.0 && excess < L) ++in_band;
    }
    p = A.transpose() * p;
  }
  EXPECT_LE(worst, 1e-3 * L);
  // Bang-off-bang up to the entries whose costate falls in the thin band (100, 100 + L):
  // those are partial burns of the exact optimum, not solver error.
  const BangOffBangCounts c = classify_thrust(r.u, L, 1e-8);
  EXPECT_GT(c.saturated, 0);
  EXPECT_GT(c.off, 0);
  EXPECT_EQ(c.saturated + c.off + c.intermediate, 300);
  EXPECT_LE(c.intermediate, in_band + 2);
  RecordProperty("saturated", c.saturated);
  RecordProperty("off", c.off);
  RecordProperty("intermediate", c.intermediate);
}

TEST(SatelliteLimited, QuickRunWritesFeasibleResultsForEverySolver) {
  const std::string dir = std::string(TRON_BINARY_DIR) + "/test_output/satellite-limited";
  std::filesystem::remove_all(dir);
  RunOptions options;
  options.out_dir = dir;
  options.quick = true;
  options.figures = false;
  const std::vector<SummaryRow> rows = run_satellite_limited(options);
  ASSERT_EQ(rows.size(), 4u);
  const ocp::Problem problem = SatelliteLimitedTask{}.problem();
  for (const SummaryRow& row : rows) {
    EXPECT_EQ(row.task, "satellite-limited");
    const io::ResultFile file = io::read_result_json(dir + "/satellite-limited/" + row.solver + ".json");
    EXPECT_EQ(problem.control_bound_violation(file.result.u), 0.0) << row.solver;
    EXPECT_NEAR(file.result.objective, problem.objective(file.result.u),
                1e-10 * std::max(1.0, file.result.objective))
        << row.solver;
  }
}

}  // namespace
}  // namespace tron::experiments
