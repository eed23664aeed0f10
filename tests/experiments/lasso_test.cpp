// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The paper's lasso (Fig. 2): TRON reaches the optimum that coordinate descent computes, with the
// duals the paper describes; Newton stalls and the subgradient method is slow; the runner writes
// the result files and summary; bad input and unknown names are rejected.
#include "experiments/lasso.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "experiments/output.hpp"
#include "experiments/registry.hpp"
#include "experiments/summary.hpp"
#include "tests/core/lasso_reference.hpp"

namespace tron::experiments {
namespace {

using core::testing_support::LassoInstance;

const LassoData& paper_data() {
  static const LassoData data = read_lasso_csv(default_lasso_data_path());
  return data;
}

std::string temp_dir(const std::string& name) {
  const std::string dir = std::string(TRON_BINARY_DIR) + "/test_output/" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(Lasso, DataIsThePapersInstance) {
  EXPECT_EQ(paper_data().X.rows(), 1000);
  EXPECT_EQ(paper_data().X.cols(), 2);
  // F at the start w = (0.01, 0.01) against a direct evaluation of (1/N)|Xw - y|^2 + rho|w|_1.
  const core::StructuredObjective F = make_lasso_objective(paper_data(), 0.05);
  const Eigen::Vector2d w(0.01, 0.01);
  const double direct =
      (paper_data().X * w - paper_data().y).squaredNorm() / 1000.0 + 0.05 * w.lpNorm<1>();
  EXPECT_NEAR(F.value(w), direct, 1e-14);
}

TEST(Lasso, TronReachesTheCoordinateDescentOptimumWithThePapersDuals) {
  const LassoInstance reference = LassoInstance::from_data(paper_data().X, paper_data().y, 0.05);
  const Eigen::VectorXd w_star = reference.coordinate_descent();
  const double best = reference.objective(w_star);
  ASSERT_EQ(w_star[1], 0.0);  // the paper's optimum [-0.0005, 0]
  ASSERT_LT(w_star[0], 0.0);

  const core::StructuredObjective F = make_lasso_objective(paper_data(), 0.05);
  const core::SolveResult r = solve_lasso(F, "tron", LassoSettings{});
  EXPECT_EQ(r.iterations, 100);
  EXPECT_NEAR(r.objective, best, 1e-10) << r.brief_report();
  EXPECT_NEAR(r.y[0], w_star[0], 1e-10);
  EXPECT_LT(std::abs(r.y[1]), 1e-8);
  // Duals: coordinate 0 is negative, so the piece -rho w_0 is active and its weight tends to 1;
  // coordinate 1 is zero and its weight stays inside (0, 1), at the KKT multiplier
  // theta_1 = (1 - grad_1 f(w*) / rho) / 2.
  EXPECT_GT(r.theta[0][1], 1.0 - 1e-6);
  const double multiplier = 0.5 * (1.0 - reference.gradient(w_star)[1] / 0.05);
  EXPECT_GT(r.theta[1][0], 0.05);
  EXPECT_LT(r.theta[1][0], 0.95);
  EXPECT_NEAR(r.theta[1][0], multiplier, 1e-6);
  // The duals' history starts at 0.5 and the active one rises towards 1.
  EXPECT_DOUBLE_EQ(r.theta_history(0, 0), 0.5);
  EXPECT_GT(r.theta_history(1, 100), r.theta_history(1, 50));
}

TEST(Lasso, NewtonStallsAndSubgradientIsSlow) {
  const core::StructuredObjective F = make_lasso_objective(paper_data(), 0.05);
  const core::SolveResult tron = solve_lasso(F, "tron", LassoSettings{});
  const core::SolveResult newton = solve_lasso(F, "newton", LassoSettings{});
  const core::SolveResult subgradient = solve_lasso(F, "subgradient", LassoSettings{});
  EXPECT_LT(tron.objective, subgradient.objective);
  EXPECT_LT(subgradient.objective, newton.objective);
  // Stalled: the line search halves dozens of times per step near the kink.
  EXPECT_GT(newton.line_search_steps, 20 * newton.iterations);
  EXPECT_LT(newton.history.back().step_norm, 1e-8);
  // Slow: after 100 steps the subgradient method is still well short of the optimum.
  EXPECT_GT(subgradient.objective - tron.objective, 1e-5);
  EXPECT_THROW(solve_lasso(F, "ilqr", LassoSettings{}), std::invalid_argument);
}

TEST(Lasso, BadDataFilesAreRejectedNamingTheProblem) {
  const std::string dir = temp_dir("lasso_bad_data");
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  auto message = [](const std::string& path) {
    try {
      read_lasso_csv(path);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(dir + "/missing.csv").find("cannot open"), std::string::npos);
  EXPECT_NE(message(write("ragged.csv", "a,b,y\n1,2,3\n1,2\n")).find(":3:"), std::string::npos);
  EXPECT_NE(message(write("text.csv", "a,b,y\n1,x,3\n")).find("'x'"), std::string::npos);
  EXPECT_NE(message(write("nan.csv", "a,y\n1,nan\n")).find("finite"), std::string::npos);
  EXPECT_NE(message(write("one.csv", "y\n1\n")).find("2 columns"), std::string::npos);
}

TEST(Lasso, RunWritesResultFilesAndSummary) {
  RunOptions options;
  options.out_dir = temp_dir("lasso_run");
  options.figures = false;
  const std::vector<SummaryRow> rows = run_lasso(options);
  ASSERT_EQ(rows.size(), 3u);
  for (const char* solver : {"tron", "newton", "subgradient"}) {
    std::ifstream in(options.out_dir + "/lasso/" + solver + ".json");
    ASSERT_TRUE(in) << solver;
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["solver"], solver);
    EXPECT_EQ(j["w"].size(), 2u);
    EXPECT_EQ(j["history"].size(), 101u);
    EXPECT_TRUE(j["objective"].is_number());
    EXPECT_DOUBLE_EQ(j["history"].back()["objective"].get<double>(), j["objective"].get<double>());
    if (std::string(solver) == "tron") {
      EXPECT_EQ(j["history"][0]["theta"].size(), 2u);
      EXPECT_DOUBLE_EQ(j["history"][0]["theta"][1][0].get<double>(), 0.5);
      EXPECT_TRUE(j["history"][5]["eta"].is_number());
    }
  }
  EXPECT_EQ(rows[0].solver, "tron");
  ASSERT_TRUE(rows[0].sparsity.has_value());
  EXPECT_EQ(rows[0].sparsity->below_1e8, 1);  // w = (-0.00056, ~0)
  EXPECT_EQ(rows[0].sparsity->total, 2);

  // The selection filter and the summary through the registry.
  options.solvers = {"newton"};
  const auto only = run_experiments({find_experiment("lasso")}, options);
  ASSERT_EQ(only.size(), 1u);
  std::ifstream summary(options.out_dir + "/summary.md");
  std::stringstream text;
  text << summary.rdbuf();
  EXPECT_NE(text.str().find("| lasso | newton |"), std::string::npos) << text.str();
  EXPECT_EQ(find_experiment("nope"), nullptr);
}

TEST(Summary, MarkdownTableHasOneRowPerRunAndOptionalColumns) {
  SummaryRow a;
  a.task = "lasso";
  a.solver = "tron";
  a.status = "converged";
  a.objective = 0.5;
  a.time_s = 1e-3;
  a.outer_iterations = 10;
  a.inner_iterations = 20;
  a.sparsity = count_sparsity(Eigen::Vector3d(0.0, 1e-7, 1e-5));
  EXPECT_EQ(a.sparsity->below_1e8, 1);
  EXPECT_EQ(a.sparsity->below_1e6, 2);
  EXPECT_EQ(a.sparsity->below_1e4, 3);
  std::string md = summary_markdown({a});
  EXPECT_NE(md.find("| lasso | tron | converged | 0.5 | 1.000e-03 | 10 | 20 | 1/3 | 2/3 | 3/3 |"),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("clearance"), std::string::npos);
  SummaryRow b = a;
  b.sparsity.reset();
  b.min_clearance = -6.6e-5;
  md = summary_markdown({a, b});
  EXPECT_NE(md.find("min clearance"), std::string::npos);
  EXPECT_NE(md.find("| - | - | - | -6.600e-05 |"), std::string::npos) << md;
}

TEST(Output, AFailingFigureScriptOnlyWarns) {
  std::ostringstream warnings;
  EXPECT_FALSE(run_figure_script(source_path("scripts/no_such_script.py"), {}, &warnings));
  const std::string text = warnings.str();
  EXPECT_NE(text.find("warning: figures not made"), std::string::npos);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
}

int run_cli(const std::string& args, std::string* output) {
  // One file per test process: ctest runs these tests in parallel.
  const std::string file = std::string(TRON_BINARY_DIR) + "/test_output/cli_output_" +
                           std::to_string(::getpid()) + ".txt";
  std::filesystem::create_directories(std::string(TRON_BINARY_DIR) + "/test_output");
  const int status = std::system((std::string(TRON_CLI) + " " + args + " > " + file + " 2>&1").c_str());
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  *output = text.str();
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(RunCommand, UnknownNamesExitWithCode2AndOneLine) {
  std::string out;
  EXPECT_EQ(run_cli("run nosuch", &out), 2);
  EXPECT_NE(out.find("unknown experiment 'nosuch'"), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_EQ(run_cli("run lasso --solver ilqr", &out), 2);
  EXPECT_NE(out.find("unknown solver 'ilqr'"), std::string::npos) << out;
  EXPECT_EQ(run_cli("run lasso --data /nonexistent.csv --out " + temp_dir("cli_bad"), &out), 2);
  EXPECT_NE(out.find("/nonexistent.csv"), std::string::npos) << out;
}

TEST(RunCommand, RunsLassoAndWritesEverything) {
  const std::string dir = temp_dir("cli_lasso");
  std::string out;
  ASSERT_EQ(run_cli("run lasso --no-figures --out " + dir, &out), 0) << out;
  for (const char* f : {"/lasso/tron.json", "/lasso/newton.json", "/lasso/subgradient.json",
                        "/summary.md"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + f)) << f;
  }
  EXPECT_NE(out.find("lasso  tron"), std::string::npos) << out;
}

}  // namespace
}  // namespace tron::experiments
