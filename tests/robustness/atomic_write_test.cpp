// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Result files are written atomically: a write that fails half-way (file size limit, as on a
// full disk), a target that cannot be replaced, or a writer killed mid-write never leaves a
// truncated result; the previous file stays intact and readable.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Core>
#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tron/io/result_json.hpp"
#include "tron/solvers/trajectory_result.hpp"

namespace tron::robustness {
namespace {

solvers::TrajectoryResult result_of_size(int T, double value) {
  solvers::TrajectoryResult r;
  r.status = core::Status::kConverged;
  r.message = "test";
  r.solver = "tron";
  r.objective = value;
  r.initial_objective = 2 * value;
  r.x = Eigen::MatrixXd::Constant(6, T + 1, value);
  r.u = Eigen::MatrixXd::Constant(3, T, -value);
  return r;
}

std::string fresh_dir(const std::string& name) {
  const std::string dir = std::string(TRON_BINARY_DIR) + "/robustness_tmp/" + name;
  std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str());
  return dir;
}

std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> names;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string name = e->d_name;
      if (name != "." && name != "..") names.push_back(name);
    }
    closedir(d);
  }
  return names;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A write that fails half-way (RLIMIT_FSIZE in a child: write() returns EFBIG, as on a full
// disk) throws, keeps the previous file byte for byte and leaves no temporary file behind.
TEST(AtomicWrite, FailedWriteKeepsThePreviousFile) {
  const std::string dir = fresh_dir("failed_write");
  const std::string path = dir + "/result.json";
  io::write_result_json(path, result_of_size(5, 1.0));
  const std::string before = slurp(path);
  ASSERT_FALSE(before.empty());

  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    signal(SIGXFSZ, SIG_IGN);
    rlimit limit{};
    limit.rlim_cur = limit.rlim_max = 4096;  // far less than the new result needs
    setrlimit(RLIMIT_FSIZE, &limit);
    try {
      io::write_result_json(path, result_of_size(2000, 7.0));
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      _exit(what.find(path) != std::string::npos ? 0 : 3);  // the message names the path
    }
    _exit(4);  // the write did not fail: the test is void
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << "3: message without the path, 4: the write succeeded";

  EXPECT_EQ(slurp(path), before);
  EXPECT_EQ(entries(dir), std::vector<std::string>{"result.json"});
  EXPECT_EQ(io::read_result_json(path).result.objective, 1.0);
}

// A target that cannot be replaced (a directory of that name) and a missing directory both
// throw std::runtime_error naming the path; nothing is created.
TEST(AtomicWrite, UnwritableTargetsThrowAndLeaveNothing) {
  const std::string dir = fresh_dir("unwritable");
  ASSERT_EQ(mkdir((dir + "/result.json").c_str(), 0755), 0);
  EXPECT_THROW(io::write_result_json(dir + "/result.json", result_of_size(3, 1.0)), std::runtime_error);
  EXPECT_EQ(entries(dir), std::vector<std::string>{"result.json"});
  EXPECT_THROW(io::write_result_json(dir + "/missing/result.json", result_of_size(3, 1.0)),
               std::runtime_error);
  EXPECT_EQ(entries(dir), std::vector<std::string>{"result.json"});
}

// A writer killed at random moments while it rewrites the same file over and over: the file
// is always a complete result (the old one or a new one), never a truncated one.
TEST(AtomicWrite, KilledWriterNeverLeavesATruncatedFile) {
  const std::string dir = fresh_dir("killed_writer");
  const std::string path = dir + "/result.json";
  io::write_result_json(path, result_of_size(2000, 0.0));
  for (int round = 0; round < 5; ++round) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      for (int k = 1;; ++k) io::write_result_json(path, result_of_size(2000, k));
    }
    usleep(20000 + 15000 * round);
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    const io::ResultFile file = io::read_result_json(path);  // throws on a truncated file
    EXPECT_EQ(file.result.x.cols(), 2001);
    EXPECT_EQ(file.result.u.cols(), 2000);
    EXPECT_EQ(file.result.u(0, 0), -file.result.objective);
  }
  // Only the result and at most the one temporary file of the killed writer remain.
  for (const std::string& name : entries(dir)) {
    EXPECT_TRUE(name == "result.json" || name.rfind(".result.json.tmp.", 0) == 0) << name;
  }
}

}  // namespace
}  // namespace tron::robustness
