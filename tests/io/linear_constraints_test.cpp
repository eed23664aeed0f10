// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The "constraints" object of the linear format: the documented example is the test file and
// parses; validate() names the field of every broken rule (NaN, order of bounds, sizes); and
// to_constraints() gives the rows of the formulas in the documented order.
#include <gtest/gtest.h>

#include <cmath>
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

TEST(LinearConstraintsDoc, ExampleIsTheTestFileAndParses) {
  const std::string doc = slurp(TRON_SOURCE_DIR "/docs/problem-format.md");
  const std::string marker = "<!-- example: tests/data/linear_constrained.json -->\n```json\n";
  const auto start = doc.find(marker);
  ASSERT_NE(start, std::string::npos);
  const auto begin = start + marker.size();
  const std::string example = doc.substr(begin, doc.find("```\n", begin) - begin);
  EXPECT_EQ(example, slurp(TRON_SOURCE_DIR "/tests/data/linear_constrained.json"));
  const LinearProblemSpec spec = parse_linear_problem(example);
  EXPECT_EQ(spec.constraints.u_min, Eigen::VectorXd::Constant(1, -1.0));
  EXPECT_TRUE(std::isinf(spec.constraints.x_min[0]) && spec.constraints.x_min[0] < 0);
  EXPECT_EQ(spec.constraints.x_min[1], -0.4);
  EXPECT_TRUE(std::isinf(spec.constraints.x_max[1]) && spec.constraints.x_max[1] > 0);
  ASSERT_EQ(spec.constraints.linear.size(), 1u);
  EXPECT_EQ(spec.constraints.linear[0].d, 1.2);
  EXPECT_FALSE(spec.constraints.only_control_bounds());
}

LinearProblemSpec base() {
  return parse_linear_problem(slurp(TRON_SOURCE_DIR "/tests/data/linear_constrained.json"));
}

TEST(LinearConstraints, ValidateNamesTheBrokenRule) {
  LinearProblemSpec s = base();
  s.constraints.u_max[0] = NAN;
  EXPECT_EQ(s.validate(), "constraints.u_max[0]: NaN bound");
  s = base();
  s.constraints.x_min = Eigen::Vector2d(0.0, 3.0);
  EXPECT_EQ(s.validate(), "") << "x_max[1] is +inf: no conflict";
  s.constraints.x_max = Eigen::Vector2d(2.0, 1.0);
  EXPECT_EQ(s.validate().rfind("constraints.x_min[1]: 3 > constraints.x_max[1] = 1", 0), 0u)
      << s.validate();
  s = base();
  s.constraints.linear[0].cu = Eigen::Vector2d(1.0, 2.0);
  EXPECT_EQ(s.validate(), "constraints.linear[0].cu: expected 1 number, got 2");
  s = base();
  s.constraints.linear[0].d = INFINITY;
  EXPECT_EQ(s.validate(), "constraints.linear[0].d: not a finite number");
  s = base();
  s.constraints.u_min = Eigen::Vector2d(0, 0);
  EXPECT_EQ(s.validate(), "constraints.u_min: expected 1 number, got 2");
  EXPECT_THROW(to_constraints(s), std::invalid_argument);
}

TEST(LinearConstraints, ToConstraintsGivesTheFormulasRowsInTheDocumentedOrder) {
  const LinearProblemSpec s = base();
  const ocp::Constraints cs = to_constraints(s, true);
  const ocp::Problem problem = to_problem(s);
  ASSERT_EQ(cs.validate(problem), "");
  ASSERT_EQ(cs.num_stage(), 3);     // u bounds, linear rows, x bounds on x_1..x_{T-1}
  ASSERT_EQ(cs.num_terminal(), 1);  // x bounds on x_T
  EXPECT_EQ(cs.stage_first_step(0), 0);
  EXPECT_EQ(cs.stage_first_step(1), 0);
  EXPECT_EQ(cs.stage_first_step(2), 1);
  const Eigen::Vector2d x(2.5, -0.9);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, -1.5);
  Eigen::VectorXd c(2);
  cs.stage(0).values(3, x, u, c);  // u - 1 <= 0, -1 - u <= 0
  EXPECT_EQ(c, Eigen::Vector2d(-2.5, 0.5));
  Eigen::VectorXd l(1);
  cs.stage(1).values(3, x, u, l);  // x_0 + x_1 - 1.2 <= 0
  EXPECT_NEAR(l[0], 2.5 - 0.9 - 1.2, 1e-15);
  cs.stage(2).values(3, x, u, c);  // x_0 - 2 <= 0, -0.4 - x_1 <= 0
  EXPECT_EQ(c, Eigen::Vector2d(0.5, 0.5));
  cs.terminal(0).values(s.horizon, x, Eigen::VectorXd(), c);
  EXPECT_EQ(c, Eigen::Vector2d(0.5, 0.5));
  // Without the control bounds (kept by the solver's backward pass instead).
  EXPECT_EQ(to_constraints(s, false).num_stage(), 2);
}

}  // namespace
}  // namespace tron::io
