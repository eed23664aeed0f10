// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The result file: every field written and read back exactly, non-finite numbers as null,
// extras, duals, and atomic writes (a failed write leaves no file and keeps an old one).
#include "tron/io/result_json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <dirent.h>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tron/io/linear_problem.hpp"

namespace tron::io {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ocp::Problem small_problem() {
  return to_problem(parse_linear_problem(R"({
    "horizon": 3, "x0": [1, 2], "A": [[1, 0.1], [0, 1]], "B": [[0], [0.1]],
    "stage": {"R": [[1]], "l1_u": [0.5], "max_terms": [[{}, {"ax": [1, 0]}, {"b": 1}]]},
    "terminal": {"l1_x": [1, 1]}})"));
}

solvers::TrajectoryResult sample_result(const ocp::Problem& problem) {
  solvers::TrajectoryResult r;
  r.status = core::Status::kConverged;
  r.message = "relative gap 3.2e-08 <= 1e-07";
  r.solver = "tron";
  r.u = Eigen::MatrixXd(1, 3);
  r.u << 0.1, -1.0 / 3.0, 2e-17;
  problem.rollout(r.u, r.x);
  r.objective = problem.objective(r.u);
  r.initial_objective = 12.5;
  r.iterations = 7;
  r.inner_iterations = 31;
  r.line_search_steps = 40;
  r.rejected_steps = 1;
  r.time_s = 1.5e-3;
  r.setup_time_s = 2e-5;
  r.lower_bound = r.objective - 1e-9;
  r.gap = 1e-9 / r.objective;
  r.stationarity = 1e-10;
  for (int k = 0; k < 3; ++k) {
    core::IterationRecord rec;
    rec.iteration = k;
    rec.objective = 10.0 - k;
    rec.eta = k == 0 ? kNaN : 0.5 / k;
    rec.stationarity = k == 0 ? kNaN : 1e-3 / k;
    rec.inner_iterations = 3 * k;
    rec.step_norm = k == 0 ? kNaN : 0.1 * k;
    rec.time_s = 1e-4 * k;
    rec.gap = k == 2 ? 1e-9 : kNaN;
    r.history.push_back(rec);
  }
  r.duals = ocp::DualWeights(problem);
  r.duals.log_theta(1, 1) = Eigen::Vector3d(std::log(0.2), std::log(0.3), std::log(0.5));
  return r;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

int files_starting_with(const std::string& dir, const std::string& prefix) {
  int count = 0;
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return -1;
  while (dirent* e = readdir(d)) count += std::string(e->d_name).rfind(prefix, 0) == 0;
  closedir(d);
  return count;
}

TEST(ResultJson, RoundTripsEveryField) {
  const ocp::Problem problem = small_problem();
  const solvers::TrajectoryResult r = sample_result(problem);
  const ResultFile back = parse_result_json(result_to_json(r));
  const solvers::TrajectoryResult& b = back.result;
  EXPECT_EQ(b.status, r.status);
  EXPECT_EQ(b.message, r.message);
  EXPECT_EQ(b.solver, "tron");
  EXPECT_EQ(b.objective, r.objective);
  EXPECT_EQ(b.initial_objective, 12.5);
  EXPECT_EQ(b.iterations, 7);
  EXPECT_EQ(b.inner_iterations, 31);
  EXPECT_EQ(b.line_search_steps, 40);
  EXPECT_EQ(b.rejected_steps, 1);
  EXPECT_EQ(b.time_s, r.time_s);
  EXPECT_EQ(b.lower_bound, r.lower_bound);
  EXPECT_EQ(b.gap, r.gap);
  EXPECT_EQ(b.stationarity, r.stationarity);
  EXPECT_TRUE(std::isnan(b.max_violation));
  // Trajectories: x has T + 1 rows of n numbers, u T rows of m, bit for bit.
  EXPECT_EQ(b.x, r.x);
  EXPECT_EQ(b.u, r.u);
  ASSERT_EQ(b.history.size(), 3u);
  EXPECT_TRUE(std::isnan(b.history[0].eta));
  EXPECT_EQ(b.history[2].eta, 0.25);
  EXPECT_EQ(b.history[2].inner_iterations, 6);
  EXPECT_EQ(b.history[1].step_norm, 0.1);
  EXPECT_EQ(b.history[2].gap, 1e-9);
  EXPECT_TRUE(std::isnan(b.history[1].gap));
  // Duals: T steps of 2 stage terms (the l1_u term, the max-term) and 2 terminal terms (l1_x).
  ASSERT_EQ(back.stage_duals.size(), 3u);
  ASSERT_EQ(back.stage_duals[1].size(), 2u);
  EXPECT_NEAR(back.stage_duals[1][1](2), 0.5, 1e-15);
  EXPECT_NEAR(back.stage_duals[0][0](0), 0.5, 1e-15);  // uniform over 2 pieces
  ASSERT_EQ(back.terminal_duals.size(), 2u);
  EXPECT_EQ(back.terminal_duals[1].size(), 2);
}

TEST(ResultJson, TrajectoriesAreRowsPerTimeStep) {
  const ocp::Problem problem = small_problem();
  const std::string text = result_to_json(sample_result(problem));
  // u is T = 3 rows of m = 1 number; x is T + 1 = 4 rows of n = 2.
  EXPECT_NE(text.find("\"u\": [\n    [0.1],\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\"x\": [\n    [1.0, 2.0],\n"), std::string::npos) << text;
}

TEST(ResultJson, WritesNonFiniteNumbersAsNull) {
  solvers::TrajectoryResult r;
  r.status = core::Status::kNumericalError;
  r.objective = std::numeric_limits<double>::infinity();
  r.u = Eigen::MatrixXd::Constant(1, 2, kNaN);
  r.x = Eigen::MatrixXd::Zero(1, 3);
  const std::string text = result_to_json(r);
  EXPECT_NE(text.find("\"objective\": null"), std::string::npos) << text;
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;
  EXPECT_EQ(text.find("inf"), std::string::npos) << text;
  EXPECT_EQ(text.find("\"lower_bound\""), std::string::npos) << "not certified: no lower_bound";
  const ResultFile back = parse_result_json(text);
  EXPECT_TRUE(std::isnan(back.result.objective));
  EXPECT_TRUE(std::isnan(back.result.u(0, 1)));
  EXPECT_EQ(back.result.status, core::Status::kNumericalError);
}

TEST(ResultJson, AddsExtrasAndRejectsClashes) {
  const ocp::Problem problem = small_problem();
  ResultJsonExtras extras;
  extras.numbers = {{"sparsity", 0.75}, {"optimum", kNaN}};
  extras.strings = {{"experiment", "lasso"}};
  extras.json_object = R"({"problem": {"T": 3}})";
  extras.duals = false;
  const std::string text = result_to_json(sample_result(problem), extras);
  EXPECT_NE(text.find("\"experiment\": \"lasso\""), std::string::npos);
  EXPECT_NE(text.find("\"T\": 3"), std::string::npos);
  EXPECT_EQ(text.find("\"duals\""), std::string::npos);
  const ResultFile back = parse_result_json(text);
  ASSERT_EQ(back.numbers.size(), 2u);
  EXPECT_EQ(back.numbers[0].first, "sparsity");
  EXPECT_EQ(back.numbers[0].second, 0.75);
  EXPECT_TRUE(std::isnan(back.numbers[1].second));

  ResultJsonExtras clash;
  clash.numbers = {{"objective", 1.0}};
  EXPECT_THROW((void)result_to_json(sample_result(problem), clash), std::invalid_argument);
  ResultJsonExtras twice;
  twice.numbers = {{"a", 1.0}};
  twice.strings = {{"a", "b"}};
  EXPECT_THROW((void)result_to_json(sample_result(problem), twice), std::invalid_argument);
  ResultJsonExtras not_object;
  not_object.json_object = "[1]";
  EXPECT_THROW((void)result_to_json(sample_result(problem), not_object), std::invalid_argument);
}

TEST(ResultJson, WritesAtomicallyAndLeavesNoTemporaryFile) {
  const ocp::Problem problem = small_problem();
  const std::string dir = TRON_BINARY_DIR;
  const std::string path = dir + "/io_test_result.json";
  std::remove(path.c_str());
  write_result_json(path, sample_result(problem));
  const ResultFile back = read_result_json(path);
  EXPECT_EQ(back.result.iterations, 7);
  EXPECT_EQ(files_starting_with(dir, ".io_test_result.json.tmp"), 0);

  // A failing write (bad extras) throws before touching the old file.
  const std::string before = slurp(path);
  ResultJsonExtras clash;
  clash.strings = {{"status", "fine"}};
  EXPECT_THROW(write_result_json(path, sample_result(problem), clash), std::invalid_argument);
  EXPECT_EQ(slurp(path), before);
  EXPECT_EQ(files_starting_with(dir, ".io_test_result.json.tmp"), 0);
  std::remove(path.c_str());
}

TEST(ResultJson, FailsWithoutAFileWhenTheDirectoryIsMissing) {
  const ocp::Problem problem = small_problem();
  const std::string path = std::string(TRON_BINARY_DIR) + "/no_such_dir/result.json";
  try {
    write_result_json(path, sample_result(problem));
    FAIL() << "wrote into a missing directory";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": cannot create a file", 0), 0u) << e.what();
  }
  EXPECT_FALSE(std::ifstream(path).good());
}

TEST(ResultJson, ReaderNamesTheFieldOfBadFiles) {
  try {
    (void)parse_result_json(R"({"status": "converged", "objective": 1, "x": [[1], [2, 3]], "u": []})");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "x[1]: expected 1 number, got 2");
  }
  EXPECT_THROW((void)parse_result_json(R"({"status": "fine", "objective": 1, "x": [], "u": []})"),
               std::invalid_argument);
  EXPECT_THROW((void)parse_result_json(R"({"objective": 1, "x": [], "u": []})"), std::invalid_argument);
}

}  // namespace
}  // namespace tron::io
