// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Problem's control bounds: validation, projection and the violation measure.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "tron/ocp/linear_dynamics.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/ocp/quadratic_cost.hpp"

namespace tron::ocp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// n = 2, m = 2, T = 3: x+ = x + u.
Problem small_problem() {
  Cost stage;
  stage.set_smooth(std::make_unique<QuadraticCost>(Eigen::MatrixXd::Identity(2, 2),
                                                   Eigen::MatrixXd::Identity(2, 2)));
  Cost terminal;
  terminal.set_smooth(std::make_unique<QuadraticCost>(Eigen::MatrixXd::Identity(2, 2)));
  return Problem(3, Eigen::Vector2d(1.0, -1.0),
                 std::make_unique<LinearDynamics>(Eigen::Matrix2d::Identity(),
                                                  Eigen::Matrix2d::Identity(),
                                                  Eigen::Vector2d::Zero()),
                 std::move(stage), std::move(terminal));
}

void expect_throw_naming(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "expected std::invalid_argument mentioning " << needle;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(ControlBounds, NoneByDefault) {
  const Problem p = small_problem();
  EXPECT_FALSE(p.has_control_bounds());
  ASSERT_EQ(p.control_min().size(), 2);
  EXPECT_EQ(p.control_min()[0], -kInf);
  EXPECT_EQ(p.control_max()[1], kInf);
  Eigen::MatrixXd u = Eigen::MatrixXd::Constant(2, 3, 1e300);
  EXPECT_TRUE(p.controls_within_bounds(u));
  EXPECT_EQ(p.project_controls(u), 0);
  EXPECT_EQ(u(0, 0), 1e300);
}

TEST(ControlBounds, SetGetAndCopy) {
  Problem p = small_problem();
  p.set_control_bounds(Eigen::Vector2d(-1.0, -kInf), Eigen::Vector2d(2.0, 0.5));
  EXPECT_TRUE(p.has_control_bounds());
  EXPECT_EQ(p.control_min()[0], -1.0);
  EXPECT_EQ(p.control_min()[1], -kInf);
  EXPECT_EQ(p.control_max()[0], 2.0);
  EXPECT_EQ(p.control_max()[1], 0.5);
  const Problem copy(p);
  EXPECT_TRUE(copy.has_control_bounds());
  EXPECT_EQ(copy.control_max()[1], 0.5);
  Problem assigned = small_problem();
  assigned = p;
  EXPECT_EQ(assigned.control_min()[0], -1.0);
  p.clear_control_bounds();
  EXPECT_FALSE(p.has_control_bounds());
  EXPECT_TRUE(copy.has_control_bounds());
  // An all-infinite box is no bound at all.
  p.set_control_bounds(Eigen::Vector2d(-kInf, -kInf), Eigen::Vector2d(kInf, kInf));
  EXPECT_FALSE(p.has_control_bounds());
  // A fixed component is allowed.
  p.set_control_bounds(Eigen::Vector2d(0.3, -1.0), Eigen::Vector2d(0.3, 1.0));
  EXPECT_TRUE(p.has_control_bounds());
}

TEST(ControlBounds, ValidationNamesTheArgument) {
  Problem p = small_problem();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_throw_naming([&] { p.set_control_bounds(Eigen::VectorXd::Zero(3), Eigen::Vector2d(1, 1)); },
                      "u_min has size 3");
  expect_throw_naming([&] { p.set_control_bounds(Eigen::Vector2d(0, 0), Eigen::VectorXd::Ones(1)); },
                      "u_max has size 1");
  expect_throw_naming([&] { p.set_control_bounds(Eigen::Vector2d(0, nan), Eigen::Vector2d(1, 1)); },
                      "u_min(1)");
  expect_throw_naming([&] { p.set_control_bounds(Eigen::Vector2d(0, 0), Eigen::Vector2d(nan, 1)); },
                      "u_max(0)");
  expect_throw_naming([&] { p.set_control_bounds(Eigen::Vector2d(0, 2), Eigen::Vector2d(1, 1)); },
                      "empty");
  expect_throw_naming([&] { p.set_control_bounds(Eigen::Vector2d(kInf, 0), Eigen::Vector2d(kInf, 1)); },
                      "u_min(0)");
  expect_throw_naming([&] { p.set_control_bounds(Eigen::Vector2d(0, -kInf), Eigen::Vector2d(1, -kInf)); },
                      "u_max(1)");
  // A failed call leaves the problem as it was.
  EXPECT_FALSE(p.has_control_bounds());
}

TEST(ControlBounds, ProjectionAndViolation) {
  Problem p = small_problem();
  p.set_control_bounds(Eigen::Vector2d(-1.0, -kInf), Eigen::Vector2d(2.0, 0.5));
  Eigen::MatrixXd u(2, 3);
  u << -3.0, 0.0, 2.5,   //
      -1e9, 0.5, 0.75;
  EXPECT_FALSE(p.controls_within_bounds(u));
  EXPECT_DOUBLE_EQ(p.control_bound_violation(u), 2.0);  // -3 below -1
  EXPECT_TRUE(p.controls_within_bounds(u, 2.0));
  Eigen::MatrixXd projected = u;
  EXPECT_EQ(p.project_controls(projected), 3);
  Eigen::MatrixXd expected(2, 3);
  expected << -1.0, 0.0, 2.0,  //
      -1e9, 0.5, 0.5;
  EXPECT_EQ(projected, expected);
  EXPECT_TRUE(p.controls_within_bounds(projected));
  EXPECT_EQ(p.control_bound_violation(projected), 0.0);
  // Projection is idempotent, and check_controls does not reject out-of-box controls.
  EXPECT_EQ(p.project_controls(projected), 0);
  EXPECT_NO_THROW(p.check_controls(u));
  // Wrong sizes are reported by the usual check.
  Eigen::MatrixXd wrong(2, 2);
  wrong.setZero();
  EXPECT_THROW(p.control_bound_violation(wrong), std::invalid_argument);
}

}  // namespace
}  // namespace tron::ocp
