// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// SIGINT handling of `tron solve` (apps/interrupt.hpp): build/tron is started on a long
// problem, interrupted once it is solving, and must stop at the end of
// the current iteration, write the best result so far with status "interrupted" (its objective
// the true objective of its controls) and exit with code 130. A second SIGINT exits at once.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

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

// Starts `tron solve problem --out result --tolerance 1e-300 --max-iterations 100000` with stdout on
// a pipe.
Child start_solve(const std::string& problem, const std::string& result) {
  int pipe_fds[2];
  EXPECT_EQ(pipe(pipe_fds), 0);
  Child child;
  child.pid = fork();
  if (child.pid == 0) {
    dup2(pipe_fds[1], STDOUT_FILENO);
    close(pipe_fds[0]);
    close(pipe_fds[1]);
    execl(TRON_CLI, TRON_CLI, "solve", problem.c_str(), "--out", result.c_str(), "--tolerance",
          "1e-300", "--max-iterations", "100000", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(pipe_fds[1]);
  child.stdout_fd = pipe_fds[0];
  return child;
}

// Reads the child's stdout until it contains `marker` (the header `tron solve ...`, flushed
// before the solve starts) or `timeout_s` passed, then gives the solve `settle_s` seconds to
// run its first iterations (the iteration rows themselves sit in stdout's pipe buffer).
std::string wait_for_start(int fd, const std::string& marker, double timeout_s, double settle_s) {
  std::string out;
  const Clock::time_point start = Clock::now();
  fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
  while (out.find(marker) == std::string::npos &&
         std::chrono::duration<double>(Clock::now() - start).count() < timeout_s) {
    char buffer[4096];
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n > 0) {
      out.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0) {
      break;  // the child closed stdout (exited)
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(settle_s));
  return out;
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

TEST(Sigint, SolveWritesTheBestResultWithStatusInterrupted) {
  const std::string dir = fresh_dir("sigint_once");
  const std::string problem_path = dir + "/problem.json";
  const std::string result_path = dir + "/result.json";
  std::ofstream(problem_path) << long_problem_json();

  Child child = start_solve(problem_path, result_path);
  ASSERT_GT(child.pid, 0);
  const std::string log = wait_for_start(child.stdout_fd, "tron solve", 60.0, 1.5);
  ASSERT_EQ(kill(child.pid, SIGINT), 0);
  const int code = wait_exit(child.pid, 60.0);
  close(child.stdout_fd);
  ASSERT_NE(code, -1) << "tron solve did not stop within 60 s of SIGINT; log:\n" << log;
  EXPECT_EQ(code, 130) << log;

  const io::ResultFile file = io::read_result_json(result_path);
  EXPECT_EQ(file.result.status, core::Status::kInterrupted);
  ASSERT_TRUE(std::isfinite(file.result.objective));
  EXPECT_GE(file.result.iterations, 1);
  EXPECT_LT(file.result.iterations, 100000);
  // The objective written is the true objective of the controls written.
  const ocp::Problem problem = io::to_problem(io::read_linear_problem(problem_path));
  const double recomputed = problem.objective(file.result.u);
  EXPECT_LE(std::abs(recomputed - file.result.objective), 1e-9 * std::max(1.0, std::abs(recomputed)));
  EXPECT_LE(file.result.objective, file.result.initial_objective);
}

TEST(Sigint, SecondInterruptExitsAtOnce) {
  const std::string dir = fresh_dir("sigint_twice");
  const std::string problem_path = dir + "/problem.json";
  const std::string result_path = dir + "/result.json";
  std::ofstream(problem_path) << long_problem_json();

  Child child = start_solve(problem_path, result_path);
  ASSERT_GT(child.pid, 0);
  const std::string log = wait_for_start(child.stdout_fd, "tron solve", 60.0, 1.0);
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

}  // namespace
}  // namespace tron::robustness
