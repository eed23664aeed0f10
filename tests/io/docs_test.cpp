// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// docs/problem-format.md: its complete example is tests/data/linear_example.json, character for
// character, and it parses.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "tron/io/linear_problem.hpp"

namespace tron::io {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ProblemFormatDoc, ExampleIsTheTestFileAndParses) {
  const std::string doc = slurp(TRON_SOURCE_DIR "/docs/problem-format.md");
  const std::string marker = "<!-- example: tests/data/linear_example.json -->\n```json\n";
  const auto start = doc.find(marker);
  ASSERT_NE(start, std::string::npos) << "marker of the example missing";
  const auto begin = start + marker.size();
  const auto end = doc.find("```\n", begin);
  ASSERT_NE(end, std::string::npos);
  const std::string example = doc.substr(begin, end - begin);
  EXPECT_EQ(example, slurp(TRON_SOURCE_DIR "/tests/data/linear_example.json"));
  const LinearProblemSpec spec = parse_linear_problem(example);
  EXPECT_EQ(spec.horizon, 30);
  EXPECT_EQ(spec.stage.max_terms.size(), 2u);
  EXPECT_EQ(spec.terminal.max_terms.size(), 1u);
}

TEST(ProblemFormatDoc, EveryValidTestFileParses) {
  for (const char* name : {"linear_example.json", "linear_l1.json", "linear_tiny.json"}) {
    EXPECT_NO_THROW((void)read_linear_problem(std::string(TRON_SOURCE_DIR "/tests/data/") + name))
        << name;
  }
}

}  // namespace
}  // namespace tron::io
