// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// SIGINT handling of `tron solve` and `tron run` (apps/interrupt.hpp): build/tron is started
// on a long problem, interrupted once it is solving, and must stop at the end of the current
// iteration, write the best result so far with status "interrupted" (its objective the true
// objective of its controls) and exit with code 130; `tron run` must start no further solver
// or experiment. A second SIGINT exits at once.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "experiments/diffdrive.hpp"
#include "tron/io/linear_problem.hpp"
#include "tron/io/result_json.hpp"
#include "tron/ocp/problem.hpp"

namespace tron::robustness {
namespace {

using Clock = std::chrono::steady_clock;

std::string fresh_dir(const std::string& name) {
  const std::string dir = std::string(TRON_BINARY_DIR) + "/robustness_tmp/" + name;
  const int rc = std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str());
  EXPECT_EQ(rc, 0);
  return dir;
}

// A convex problem that takes TRON-iLQR many seconds with its stopping rules off: a chain of
// 4 double integrators over T = 4000 steps with L1 controls and hinge max-terms.
std::string long_problem_json() {
  const int n = 4;
  std::ostringstream s;
  s << R"({"horizon": 4000, "x0": [1, -1, 0.5, 0], "A": [)";
  for (int r = 0; r < n; ++r) {
    s << (r ? "," : "") << "[";
    for (int c = 0; c < n; ++c) s << (c ? "," : "") << (r == c ? 1.0 : (c == r + 1 ? 0.01 : 0.0));
    s << "]";
  }
  s << R"(], "B": [[0, 0], [0.01, 0], [0, 0], [0, 0.01]],
    "stage": {"Q": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], "R": [[0.01, 0], [0, 0.01]],
              "l1_u": [0.3, 0.3],
              "max_terms": [[{"b": 0}, {"ax": [1, 0, 0, 0], "b": -0.5}]]},
    "terminal": {"Q": [[100,0,0,0],[0,100,0,0],[0,0,100,0],[0,0,0,100]]}})";
  return s.str();
}

struct Child {
  pid_t pid = -1;
  int stdout_fd = -1;
};

// Starts `tron ARGS...` with stdout on a pipe.
Child start_cli(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(TRON_CLI));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int pipe_fds[2];
  EXPECT_EQ(pipe(pipe_fds), 0);
  Child child;
  child.pid = fork();
  if (child.pid == 0) {
    dup2(pipe_fds[1], STDOUT_FILENO);
    close(pipe_fds[0]);
    close(pipe_fds[1]);
    execv(TRON_CLI, argv.data());
    _exit(127);
  }
  close(pipe_fds[1]);
  child.stdout_fd = pipe_fds[0];
  return child;
}

// Starts `tron solve problem --out result --tolerance 1e-300 --max-iterations 100000` with stdout on
// a pipe.
Child start_solve(const std::string& problem, const std::string& result) {
  return start_cli({"solve", problem, "--out", result, "--tolerance", "1e-300", "--max-iterations",
                    "100000"});
}

// Reads the child's stdout until `done(text so far)` holds, the child closes it, or timeout_s
// passed; returns what it read.
template <typename Done>
std::string read_until(int fd, Done done, double timeout_s) {
  std::string out;
  const Clock::time_point start = Clock::now();
  fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
  while (!done(out) && std::chrono::duration<double>(Clock::now() - start).count() < timeout_s) {
    char buffer[4096];
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n > 0) {
      out.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0) {
      break;  // the child closed stdout (exited)
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  return out;
}

// Reads the child's stdout until iteration row 1 has arrived (so the command is solving, past
// its initial guess) or `timeout_s` passed; returns what it read. `tron solve` writes its log
// through stdout's buffer, which reaches the pipe in blocks of some 60 rows: the wait is for
// output, however long the machine takes to produce it.
std::string wait_for_first_iteration(int fd, double timeout_s) {
  return read_until(
      fd, [](const std::string& text) { return text.find("\n   1 ") != std::string::npos; },
      timeout_s);
}

// Waits up to timeout_s for the child; SIGKILLs it (and returns -1) when it does not exit.
int wait_exit(pid_t pid, double timeout_s) {
  const Clock::time_point start = Clock::now();
  while (std::chrono::duration<double>(Clock::now() - start).count() < timeout_s) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return -1;
}

// What an interrupted command must have written: status interrupted, the best iterate so far
// (finite, at least one and fewer than `budget` iterations, no worse than the initial guess),
// its objective the true objective of the controls written.
void expect_interrupted_result(const io::ResultFile& file, const ocp::Problem& problem,
                               int budget) {
  EXPECT_EQ(file.result.status, core::Status::kInterrupted);
  ASSERT_TRUE(std::isfinite(file.result.objective));
  EXPECT_GE(file.result.iterations, 1);
  EXPECT_LT(file.result.iterations, budget);
  const double recomputed = problem.objective(file.result.u);
  EXPECT_LE(std::abs(recomputed - file.result.objective),
            1e-9 * std::max(1.0, std::abs(recomputed)));
  EXPECT_LE(file.result.objective, file.result.initial_objective);
}

TEST(Sigint, SolveWritesTheBestResultWithStatusInterrupted) {
  const std::string dir = fresh_dir("sigint_once");
  const std::string problem_path = dir + "/problem.json";
  const std::string result_path = dir + "/result.json";
  std::ofstream(problem_path) << long_problem_json();

  Child child = start_solve(problem_path, result_path);
  ASSERT_GT(child.pid, 0);
  const std::string log = wait_for_first_iteration(child.stdout_fd, 60.0);
  ASSERT_NE(log.find("\n   1 "), std::string::npos) << log;
  ASSERT_EQ(kill(child.pid, SIGINT), 0);
  const int code = wait_exit(child.pid, 60.0);
  close(child.stdout_fd);
  ASSERT_NE(code, -1) << "tron solve did not stop within 60 s of SIGINT; log:\n" << log;
  EXPECT_EQ(code, 130) << log;

  expect_interrupted_result(io::read_result_json(result_path),
                            io::to_problem(io::read_linear_problem(problem_path)), 100000);
}

TEST(Sigint, SecondInterruptExitsAtOnce) {
  const std::string dir = fresh_dir("sigint_twice");
  const std::string problem_path = dir + "/problem.json";
  const std::string result_path = dir + "/result.json";
  std::ofstream(problem_path) << long_problem_json();

  Child child = start_solve(problem_path, result_path);
  ASSERT_GT(child.pid, 0);
  const std::string log = wait_for_first_iteration(child.stdout_fd, 60.0);
  ASSERT_NE(log.find("\n   1 "), std::string::npos) << log;
  ASSERT_EQ(kill(child.pid, SIGINT), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_EQ(kill(child.pid, SIGINT), 0);
  const int code = wait_exit(child.pid, 30.0);
  close(child.stdout_fd);
  ASSERT_NE(code, -1) << log;
  EXPECT_EQ(code, 130);
  // Either no result (it quit before writing) or a complete one: never a truncated file.
  if (std::ifstream(result_path).good()) {
    EXPECT_NO_THROW(io::read_result_json(result_path));
  }
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

// `tron run all --solver tron --solver tron_paper --verbose`: the lasso's TRON runs first
// (milliseconds), then the diff drive's TRON (tens of milliseconds, too short to interrupt
// reliably) and its tron_paper run (the paper's fixed eta: about a hundred outer iterations,
// over a second). SIGINT goes once tron_paper's iteration row 1 has been printed (--verbose
// flushes every row), so the run is then in the middle of that solve: it must stop there,
// write diffdrive/tron_paper.json with status interrupted, keep the finished
// diffdrive/tron.json, start neither needle nor satellite, write summary.md and exit with 130.
TEST(Sigint, RunWritesTheRunningSolversBestResultAndStartsNoMoreTasks) {
  const std::string dir = fresh_dir("sigint_run");
  Child child = start_cli({"run", "all", "--solver", "tron", "--solver", "tron_paper",
                           "--verbose", "--no-figures", "--out", dir});
  ASSERT_GT(child.pid, 0);
  const std::string log = read_until(
      child.stdout_fd,
      [](const std::string& text) {
        const std::size_t run = text.find("diffdrive  tron_paper");
        return run != std::string::npos && text.find("\n   1 ", run) != std::string::npos;
      },
      120.0);
  ASSERT_NE(log.find("diffdrive  tron_paper"), std::string::npos) << log;
  ASSERT_EQ(kill(child.pid, SIGINT), 0);
  const std::string rest = read_until(child.stdout_fd, [](const std::string&) { return false; }, 120.0);
  const int code = wait_exit(child.pid, 60.0);
  close(child.stdout_fd);
  ASSERT_NE(code, -1) << "tron run did not stop within 60 s of SIGINT; log:\n" << log << rest;
  EXPECT_EQ(code, 130) << log << rest;
  EXPECT_NE(rest.find("interrupted"), std::string::npos) << rest;

  // The runs that finished before are complete; the running one interrupted (below); the
  // later tasks absent.
  EXPECT_TRUE(exists(dir + "/lasso/tron.json"));
  const experiments::DiffDriveTask task;
  const io::ResultFile finished = io::read_result_json(dir + "/diffdrive/tron.json");
  EXPECT_NE(finished.result.status, core::Status::kInterrupted);
  EXPECT_FALSE(exists(dir + "/needle/tron.json"));
  EXPECT_FALSE(exists(dir + "/satellite/tron.json"));
  std::ifstream summary_file(dir + "/summary.md");
  ASSERT_TRUE(summary_file.good());
  const std::string summary((std::istreambuf_iterator<char>(summary_file)),
                            std::istreambuf_iterator<char>());
  EXPECT_NE(summary.find("interrupted"), std::string::npos) << summary;
  EXPECT_EQ(summary.find("needle"), std::string::npos) << summary;

  expect_interrupted_result(io::read_result_json(dir + "/diffdrive/tron_paper.json"),
                            task.problem(), task.paper_tron_options().max_iterations);
}

}  // namespace
}  // namespace tron::robustness
