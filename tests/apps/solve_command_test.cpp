// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// `tron solve` end to end: the binary (TRON_CLI) is run on problem files; exit codes, stderr,
// stdout and result files are checked. Optimality is verified independently of the solvers
// (tests/apps/linear_reference.hpp): a weak-duality lower bound from the file's duals, FISTA on
// an L1-only problem, a closed form on a one-step problem.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "linear_reference.hpp"
#include "tron/io/linear_problem.hpp"
#include "tron/io/result_json.hpp"

namespace tron {
namespace {

namespace ref = testing_reference;

const std::string kData = TRON_SOURCE_DIR "/tests/data/";

struct CliRun {
  int code = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

bool exists(const std::string& path) { return ::access(path.c_str(), F_OK) == 0; }

// A scratch directory per test, under the build tree.
std::string scratch() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  for (char& ch : name) {
    if (ch == '/') ch = '_';
  }
  const std::string dir = std::string(TRON_BINARY_DIR) + "/apps_test_scratch/" + name;
  const std::string command = "rm -rf '" + dir + "' && mkdir -p '" + dir + "'";
  EXPECT_EQ(std::system(command.c_str()), 0);
  return dir;
}

CliRun run_cli(const std::string& args, const std::string& dir) {
  const std::string out = dir + "/stdout.txt", err = dir + "/stderr.txt";
  const std::string command = std::string("'") + TRON_CLI + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(command.c_str());
  CliRun run;
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = slurp(out);
  run.err = slurp(err);
  return run;
}

std::string write_file(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

int count_lines(const std::string& text) {
  int lines = 0;
  for (char ch : text) lines += ch == '\n';
  return lines;
}

// ---- bad input: exit code 2, one line on stderr naming the field, nothing written ------------

struct RejectionCase {
  const char* name;
  const char* document;        // a whole problem file
  const char* expected_field;  // the message after "tron: FILE: " starts with this
};

const char* const kModel =
    R"("horizon": 4, "x0": [0, 1], "A": [[1, 0.1], [0, 1]], "B": [[0], [0.1]])";

std::string with_model(const std::string& rest) {
  return "{" + std::string(kModel) + (rest.empty() ? "" : ", " + rest) + "}";
}

class SolveRejects : public ::testing::TestWithParam<RejectionCase> {};

TEST_P(SolveRejects, ExitsWithTwoNamingTheFieldAndWritesNothing) {
  const RejectionCase& c = GetParam();
  const std::string dir = scratch();
  const std::string problem = write_file(dir + "/problem.json", c.document);
  const std::string result = dir + "/result.json";
  const CliRun run = run_cli("solve '" + problem + "' --out '" + result + "'", dir);
  EXPECT_EQ(run.code, 2) << run.err;
  const std::string prefix = "tron: " + problem + ": " + c.expected_field;
  EXPECT_EQ(run.err.rfind(prefix, 0), 0u) << "stderr: " << run.err << "expected: " << prefix;
  EXPECT_EQ(count_lines(run.err), 1) << run.err;
  EXPECT_EQ(run.out, "");
  EXPECT_FALSE(exists(result));
}

const RejectionCase kRejections[] = {
    {"InvalidJson", "{\"horizon\": 3,,}", "invalid JSON: parse error at line 1"},
    {"NotAnObject", "[]", "(document): expected a JSON object"},
    {"MissingHorizon", R"({"x0": [0], "A": [[1]], "B": [[1]]})", "horizon: missing required field"},
    {"MissingB", R"({"horizon": 2, "x0": [0], "A": [[1]]})", "B: missing required field"},
    {"HorizonZero", R"({"horizon": 0, "x0": [0], "A": [[1]], "B": [[1]]})", "horizon: expected an integer"},
    {"UnknownTopLevelField", R"({"horizon": 2, "x0": [0], "A": [[1]], "B": [[1]], "D": 1})",
     "D: unknown field"},
    {"UnknownStageField", "", "stage.S: unknown field"},
    {"DuplicateKey", R"({"horizon": 2, "horizon": 3, "x0": [0], "A": [[1]], "B": [[1]]})",
     "horizon: duplicate key"},
    {"WrongFormat", "", "format: unsupported format"},
    {"WrongRowsOfA", R"({"horizon": 2, "x0": [0, 1], "A": [[1, 0]], "B": [[1], [1]]})",
     "A: expected 2 rows, got 1"},
    {"WrongPieceSize", "", "stage.max_terms[1][0].ax: expected 2 numbers, got 3"},
    {"Overflow", "", "x0[1]: number 1e999 overflows a double"},
    {"StringForNumber", "", "stage.R[0][0]: expected a number, got a string"},
    {"NullForNumber", "", "c[1]: expected a number, got null"},
    {"OnePieceMaxTerm", "", "stage.max_terms[0]: a max-term needs at least 2 pieces, got 1"},
    {"NegativeL1", "", "terminal.l1_x[1]: L1 weight must be >= 0"},
    {"ControlInTerminalPiece", "", "terminal.max_terms[0][1].au: not allowed in terminal pieces"},
    {"AsymmetricQ", "", "stage.Q: not symmetric"},
    {"IndefiniteR", "", "stage.R: not positive semidefinite"},
};

// Cases whose document is built from the shared model, filled in here.
std::vector<RejectionCase> rejection_cases() {
  static std::vector<std::string> storage;
  storage.clear();
  storage.reserve(32);
  auto doc = [&](const std::string& text) { return storage.emplace_back(text).c_str(); };
  std::vector<RejectionCase> cases(std::begin(kRejections), std::end(kRejections));
  for (RejectionCase& c : cases) {
    const std::string name = c.name;
    if (name == "UnknownStageField") c.document = doc(with_model(R"("stage": {"S": 1})"));
    if (name == "WrongFormat") c.document = doc(with_model(R"("format": "tron.qp.v1")"));
    if (name == "WrongPieceSize") {
      c.document = doc(with_model(
          R"("stage": {"max_terms": [[{}, {"b": 1}], [{"ax": [1, 0, 0]}, {"ax": [-1, 0]}]]})"));
    }
    if (name == "Overflow") {
      c.document = doc(R"({"horizon": 4, "x0": [0, 1e999], "A": [[1, 0.1], [0, 1]], "B": [[0], [0.1]]})");
    }
    if (name == "StringForNumber") c.document = doc(with_model(R"("stage": {"R": [["1"]]})"));
    if (name == "NullForNumber") c.document = doc(with_model(R"("c": [0, null])"));
    if (name == "OnePieceMaxTerm") c.document = doc(with_model(R"("stage": {"max_terms": [[{"b": 1}]]})"));
    if (name == "NegativeL1") c.document = doc(with_model(R"("terminal": {"l1_x": [1, -1]})"));
    if (name == "ControlInTerminalPiece") {
      c.document = doc(with_model(R"("terminal": {"max_terms": [[{}, {"au": [1]}]]})"));
    }
    if (name == "AsymmetricQ") c.document = doc(with_model(R"("stage": {"Q": [[1, 1], [0, 1]]})"));
    if (name == "IndefiniteR") c.document = doc(with_model(R"("stage": {"R": [[-1]]})"));
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(EveryRule, SolveRejects, ::testing::ValuesIn(rejection_cases()),
                         [](const ::testing::TestParamInfo<RejectionCase>& param_info) {
                           return std::string(param_info.param.name);
                         });

TEST(SolveCommand, RejectsTheInvalidDataFiles) {
  const std::string dir = scratch();
  const std::pair<const char*, const char*> files[] = {
      {"invalid_terminal_au.json", "terminal.max_terms[0][1].au: not allowed"},
      {"invalid_piece_size.json", "stage.max_terms[1][0].ax: expected 2 numbers, got 3"},
      {"invalid_overflow.json", "x0[1]: number 1e999 overflows a double"},
      {"invalid_syntax.json", "invalid JSON: parse error at line 4"},
  };
  for (const auto& [file, field] : files) {
    const std::string result = dir + "/result.json";
    const CliRun run = run_cli("solve '" + kData + file + "' --out '" + result + "'", dir);
    EXPECT_EQ(run.code, 2) << file;
    const std::string prefix = "tron: " + kData + file + ": " + field;
    EXPECT_EQ(run.err.rfind(prefix, 0), 0u) << run.err;
    EXPECT_EQ(count_lines(run.err), 1) << run.err;
    EXPECT_FALSE(exists(result)) << file;
  }
}

TEST(SolveCommand, RejectsAMissingFile) {
  const std::string dir = scratch();
  const CliRun run = run_cli("solve '" + dir + "/nothing.json'", dir);
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.err.rfind("tron: " + dir + "/nothing.json: cannot read file", 0), 0u) << run.err;
}

TEST(SolveCommand, AdmmRejectsProblemsWithOtherThanL1ControlTerms) {
  const std::string dir = scratch();
  const std::string result = dir + "/result.json";
  const CliRun run =
      run_cli("solve '" + kData + "linear_example.json' --solver admm --out '" + result + "'", dir);
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.err.rfind("tron: " + kData + "linear_example.json: --solver admm: ", 0), 0u) << run.err;
  EXPECT_EQ(count_lines(run.err), 1) << run.err;
  EXPECT_EQ(run.out, "");
  EXPECT_FALSE(exists(result));
}

TEST(SolveCommand, RejectsBadOptions) {
  const std::string dir = scratch();
  const std::string problem = "'" + kData + "linear_tiny.json'";
  for (const char* options : {"--solver newton", "--max-iterations 0", "--tolerance -1",
                              "--eta 0", "--eta-decrease 1.5", "--verbosity 3", "--bogus",
                              "--time-limit 0", "--rho 1", "--solver admm --rho 0"}) {
    const CliRun run = run_cli("solve " + problem + " " + options, dir);
    EXPECT_EQ(run.code, 2) << options << "\n" << run.err;
    EXPECT_FALSE(run.err.empty()) << options;
    EXPECT_EQ(run.out.find("tron solve "), std::string::npos) << options << ": solved anyway";
  }
  const CliRun no_file = run_cli("solve", dir);
  EXPECT_EQ(no_file.code, 2);
  const CliRun eta_for_ilqr = run_cli("solve " + problem + " --solver ilqr --eta 0.1", dir);
  EXPECT_EQ(eta_for_ilqr.code, 2);
  EXPECT_EQ(eta_for_ilqr.err, "tron: --eta applies to --solver tron only, not ilqr\n");
}

TEST(SolveCommand, RejectsAnOutputDirectoryThatDoesNotExistBeforeSolving) {
  const std::string dir = scratch();
  const CliRun run = run_cli("solve '" + kData + "linear_tiny.json' --out '" + dir + "/no/r.json'", dir);
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.err.rfind("tron: --out " + dir + "/no/r.json: directory", 0), 0u) << run.err;
  EXPECT_EQ(run.out, "");
}

// ---- solving -------------------------------------------------------------------------------

struct Solved {
  io::LinearProblemSpec spec;
  ref::CondensedProblem condensed;
  io::ResultFile file;
  CliRun run;
};

Solved solve_file(const std::string& name, const std::string& options, const std::string& dir) {
  Solved s;
  const std::string result = dir + "/result.json";
  s.run = run_cli("solve '" + kData + name + "' --out '" + result + "' " + options, dir);
  EXPECT_EQ(s.run.code, 0) << s.run.err << s.run.out;
  s.spec = io::read_linear_problem(kData + name);
  s.condensed = ref::condense(s.spec);
  s.file = io::read_result_json(result);
  return s;
}

double relative_gap(double objective, double bound) {
  return (objective - bound) / std::max(1.0, std::abs(objective));
}

// The file is self-consistent: its objective is the formula's cost of its u, and its x is the
// rollout of its u.
void expect_consistent(const Solved& s) {
  const solvers::TrajectoryResult& r = s.file.result;
  ASSERT_EQ(r.u.rows(), s.spec.control_dim());
  ASSERT_EQ(r.u.cols(), s.spec.horizon);
  ASSERT_EQ(r.x.rows(), s.spec.state_dim());
  ASSERT_EQ(r.x.cols(), s.spec.horizon + 1);
  const Eigen::VectorXd U = ref::stack(r.u);
  const double recomputed = ref::objective(s.condensed, U);
  EXPECT_NEAR(r.objective, recomputed, 1e-12 * std::max(1.0, std::abs(recomputed)));
  EXPECT_LE((r.x - ref::states(s.condensed, U)).lpNorm<Eigen::Infinity>(),
            1e-12 * std::max(1.0, r.x.lpNorm<Eigen::Infinity>()));
}

TEST(SolveCommand, TronCertifiesTheOptimumOfTheDocumentedExample) {
  const std::string dir = scratch();
  const Solved s = solve_file("linear_example.json", "", dir);
  expect_consistent(s);
  const solvers::TrajectoryResult& r = s.file.result;
  EXPECT_EQ(r.solver, "tron");
  EXPECT_EQ(r.status, core::Status::kConverged) << r.message;
  // Weak duality with the file's duals, computed here from the condensed problem: a lower
  // bound on the optimum whatever the solver did; the gap to it bounds the true gap.
  const double bound = ref::dual_lower_bound(s.condensed, s.file.stage_duals, s.file.terminal_duals);
  EXPECT_LE(relative_gap(r.objective, bound), 1e-6) << "objective " << r.objective << " bound " << bound;
  EXPECT_GE(relative_gap(r.objective, bound), -1e-12);
  // The certificate the solver reports agrees with the independent one.
  EXPECT_TRUE(std::isfinite(r.lower_bound));
  EXPECT_LE(r.lower_bound, r.objective + 1e-12 * std::abs(r.objective));
  EXPECT_LE(r.gap, 1e-6);
  EXPECT_NEAR(r.lower_bound, bound, 1e-6 * std::max(1.0, std::abs(r.objective)));
}

TEST(SolveCommand, TronMatchesFistaOnAnL1ControlProblem) {
  const std::string dir = scratch();
  const Solved s = solve_file("linear_l1.json", "", dir);
  expect_consistent(s);
  const solvers::TrajectoryResult& r = s.file.result;
  EXPECT_EQ(r.status, core::Status::kConverged) << r.message;
  const Eigen::VectorXd U = ref::fista_l1_controls(s.spec);
  const double optimum = ref::objective(s.condensed, U);
  // FISTA's point satisfies the subgradient conditions of the condensed problem.
  const Eigen::MatrixXd H = s.condensed.M.transpose() * s.condensed.W * s.condensed.M;
  const Eigen::VectorXd grad =
      2.0 * H * U + 2.0 * s.condensed.M.transpose() * (s.condensed.W * (s.condensed.z0 - s.condensed.zr));
  const Eigen::VectorXd w = s.spec.stage.l1_u.replicate(s.spec.horizon, 1);
  for (Eigen::Index i = 0; i < U.size(); ++i) {
    if (U(i) != 0.0) {
      EXPECT_NEAR(grad(i) + w(i) * (U(i) > 0 ? 1.0 : -1.0), 0.0, 1e-9) << i;
    } else {
      EXPECT_LE(std::abs(grad(i)), w(i) + 1e-9) << i;
    }
  }
  EXPECT_GT((U.array() == 0.0).count(), 0) << "the L1 cost should make some controls zero";
  EXPECT_LE(relative_gap(r.objective, optimum), 1e-6) << r.objective << " vs " << optimum;
  EXPECT_GE(relative_gap(r.objective, optimum), -1e-10) << "better than the optimum?";
  const double bound = ref::dual_lower_bound(s.condensed, s.file.stage_duals, s.file.terminal_duals);
  EXPECT_LE(bound, optimum + 1e-9 * std::abs(optimum));
  EXPECT_LE(relative_gap(r.objective, bound), 1e-6);
}

TEST(SolveCommand, TronFindsTheClosedFormOfAOneStepProblem) {
  // J(u) = 2 + u^2 + |u| + (1 + u)^2, minimised at u = -1/4 with J = 2.875.
  const std::string dir = scratch();
  const Solved s = solve_file("linear_tiny.json", "", dir);
  expect_consistent(s);
  EXPECT_LE(relative_gap(s.file.result.objective, 2.875), 1e-6);
  EXPECT_GE(s.file.result.objective, 2.875 - 1e-12);
  EXPECT_NEAR(s.file.result.u(0, 0), -0.25, 1e-3);
}

TEST(SolveCommand, PrintsTheIterationLogAndAReport) {
  const std::string dir = scratch();
  const Solved s = solve_file("linear_example.json", "", dir);
  const std::string& out = s.run.out;
  for (const char* column : {"iter", "objective", "eta", "stat", "inner", "step", "time_s", "gap"}) {
    EXPECT_NE(out.find(column), std::string::npos) << column << "\n" << out;
  }
  EXPECT_NE(out.find("status      converged"), std::string::npos) << out;
  EXPECT_NE(out.find("lower bound"), std::string::npos) << out;
  EXPECT_NE(out.find("wrote       " + dir + "/result.json"), std::string::npos) << out;
  // One row per history record (row 0 = the initial guess): each starts with its number.
  for (const core::IterationRecord& rec : s.file.result.history) {
    char row[16];
    std::snprintf(row, sizeof row, "\n%4d ", rec.iteration);
    EXPECT_NE(out.find(row), std::string::npos) << "row " << rec.iteration;
  }
  EXPECT_EQ(s.run.err, "");
}

TEST(SolveCommand, QuietPrintsNothingOnSuccess) {
  const std::string dir = scratch();
  const Solved s = solve_file("linear_example.json", "--quiet", dir);
  EXPECT_EQ(s.run.out, "");
  EXPECT_EQ(s.run.err, "");
  EXPECT_EQ(s.file.result.status, core::Status::kConverged);
}

TEST(SolveCommand, AdmmApproachesTheFistaOptimumOfAnL1ControlProblem) {
  const std::string dir = scratch();
  const Solved s = solve_file("linear_l1.json", "--solver admm --quiet", dir);
  expect_consistent(s);
  EXPECT_EQ(s.file.result.solver, "admm");
  const double optimum = ref::objective(s.condensed, ref::fista_l1_controls(s.spec));
  // ADMM stops on residuals (1e-6), not on a gap: close to the optimum, never below it.
  EXPECT_LE(relative_gap(s.file.result.objective, optimum), 1e-4);
  EXPECT_GE(relative_gap(s.file.result.objective, optimum), -1e-10);
}

TEST(SolveCommand, VerbosityZeroPrintsTheReportWithoutTheLog) {
  const std::string dir = scratch();
  const CliRun run = run_cli("solve '" + kData + "linear_tiny.json' --verbosity 0", dir);
  EXPECT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("status      "), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("iter "), std::string::npos) << run.out;
}

TEST(SolveCommand, IlqrBaselineWritesAResultNoBetterThanTheOptimum) {
  const std::string dir = scratch();
  const Solved s = solve_file("linear_example.json", "--solver ilqr --quiet", dir);
  expect_consistent(s);
  EXPECT_EQ(s.file.result.solver, "ilqr");
  EXPECT_TRUE(s.file.stage_duals.empty());
  // Weak duality: any uniform weights bound the optimum from below.
  std::vector<std::vector<Eigen::VectorXd>> stage;
  for (const auto& terms : s.condensed.stage_terms) {
    std::vector<Eigen::VectorXd> step;
    for (const auto& term : terms) step.push_back(Eigen::VectorXd::Constant(term.h.size(), 1.0 / term.h.size()));
    stage.push_back(step);
  }
  std::vector<Eigen::VectorXd> terminal;
  for (const auto& term : s.condensed.terminal_terms) {
    terminal.push_back(Eigen::VectorXd::Constant(term.h.size(), 1.0 / term.h.size()));
  }
  EXPECT_GE(s.file.result.objective, ref::dual_lower_bound(s.condensed, stage, terminal));
}

TEST(SolveCommand, OptionsReachTheSolver) {
  const std::string dir = scratch();
  const Solved s = solve_file("linear_example.json", "--max-iterations 2 --quiet", dir);
  EXPECT_LE(s.file.result.iterations, 2);
  EXPECT_EQ(s.file.result.status, core::Status::kMaxIterations) << s.file.result.message;
  const Solved eta = solve_file("linear_example.json", "--eta 0.01 --eta-decrease 1 --max-iterations 1 --quiet", dir);
  ASSERT_GE(eta.file.result.history.size(), 2u);
  EXPECT_EQ(eta.file.result.history[1].eta, 0.01);
}

}  // namespace
}  // namespace tron
