// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
#include "tron/ocp/dual_weights.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "tron/ocp/linear_dynamics.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/problem.hpp"

namespace tron::ocp {
namespace {

// Stage terms with K = 2, 3, 2 pieces, terminal terms with K = 2, 4.
Problem make_problem(int horizon) {
  Cost stage;
  stage.add_max_term(abs_control(0));
  stage.add_max_term(std::make_unique<AffineMaxTerm>(Eigen::MatrixXd::Ones(2, 3),
                                                     Eigen::MatrixXd(), Eigen::Vector3d(0, 1, 2)));
  stage.add_max_term(abs_state(1));
  Cost terminal;
  terminal.add_max_term(abs_state(0));
  terminal.add_max_term(std::make_unique<AffineMaxTerm>(
      Eigen::MatrixXd::Ones(2, 4), Eigen::MatrixXd(), Eigen::Vector4d(0, 1, 2, 3)));
  return Problem(horizon, Eigen::Vector2d::Zero(),
                 std::make_unique<LinearDynamics>(Eigen::Matrix2d::Identity(),
                                                  Eigen::Vector2d(0.0, 1.0)),
                 stage, terminal);
}

TEST(DualWeights, LayoutIsStageMajorThenTerminal) {
  const int horizon = 4;
  DualWeights duals(make_problem(horizon));
  EXPECT_EQ(duals.horizon(), horizon);
  EXPECT_EQ(duals.num_stage_terms(), 3);
  EXPECT_EQ(duals.num_terminal_terms(), 2);
  EXPECT_EQ(duals.num_terms(0), 3);
  EXPECT_EQ(duals.num_terms(horizon - 1), 3);
  EXPECT_EQ(duals.num_terms(horizon), 2);
  ASSERT_EQ(duals.flat().size(), horizon * (2 + 3 + 2) + (2 + 4));
  // Every block is a distinct, contiguous window of the flat vector, in order.
  Eigen::Index expected_offset = 0;
  for (int t = 0; t <= horizon; ++t) {
    for (int i = 0; i < duals.num_terms(t); ++i) {
      Eigen::Ref<Eigen::VectorXd> block = duals.log_theta(t, i);
      EXPECT_EQ(block.size(), duals.num_pieces(t, i));
      EXPECT_EQ(block.data(), duals.flat().data() + expected_offset) << "t " << t << " i " << i;
      expected_offset += block.size();
    }
  }
  EXPECT_EQ(expected_offset, duals.flat().size());
  EXPECT_EQ(duals.num_pieces(0, 1), 3);
  EXPECT_EQ(duals.num_pieces(horizon, 1), 4);
}

TEST(DualWeights, StartUniformAndWriteThrough) {
  DualWeights duals(make_problem(2));
  for (int t = 0; t <= 2; ++t) {
    for (int i = 0; i < duals.num_terms(t); ++i) {
      const Eigen::VectorXd theta = duals.theta(t, i);
      const double k = static_cast<double>(theta.size());
      for (Eigen::Index j = 0; j < theta.size(); ++j) EXPECT_NEAR(theta[j], 1.0 / k, 1e-15);
    }
  }
  duals.log_theta(1, 2) << std::log(0.9), std::log(0.1);
  const DualWeights& view = duals;
  EXPECT_NEAR(view.theta(1, 2)[0], 0.9, 1e-15);
  EXPECT_NEAR(view.log_theta(1, 2)[1], std::log(0.1), 1e-15);
  EXPECT_NEAR(view.theta(0, 2)[0], 0.5, 1e-15);  // other steps untouched
  EXPECT_NEAR(view.theta(2, 0)[0], 0.5, 1e-15);  // the terminal term too
}

TEST(DualWeights, SetAllNormalisesAndChecksSizes) {
  Cost stage;
  stage.add_max_term(abs_control(0));
  stage.add_max_term(abs_state(0));
  Cost terminal;
  terminal.add_max_term(abs_state(1));
  Problem p(3, Eigen::Vector2d::Zero(),
            std::make_unique<LinearDynamics>(Eigen::Matrix2d::Identity(), Eigen::Vector2d(0, 1)),
            stage, terminal);
  DualWeights duals(p);
  duals.set_all(Eigen::Vector2d(9.0, 1.0));  // normalised to (0.9, 0.1)
  for (int t = 0; t <= 3; ++t) {
    for (int i = 0; i < duals.num_terms(t); ++i) {
      EXPECT_NEAR(duals.theta(t, i)[0], 0.9, 1e-15);
      EXPECT_NEAR(std::exp(duals.log_theta(t, i)[1]), 0.1, 1e-15);
    }
  }
  EXPECT_THROW(duals.set_all(Eigen::Vector3d(1, 1, 1)), std::invalid_argument);
  EXPECT_THROW(duals.set_all(Eigen::Vector2d(1.0, 0.0)), std::invalid_argument);
  DualWeights mixed(make_problem(2));
  EXPECT_THROW(mixed.set_all(Eigen::Vector2d(0.5, 0.5)), std::invalid_argument);
}

TEST(DualWeights, ProblemWithoutMaxTermsHasNoWeights) {
  Problem p(1, Eigen::Vector2d::Zero(),
            std::make_unique<LinearDynamics>(Eigen::Matrix2d::Identity(), Eigen::Vector2d(0, 1)),
            Cost(), Cost());
  DualWeights duals(p);
  EXPECT_EQ(duals.flat().size(), 0);
  EXPECT_EQ(duals.num_terms(0), 0);
  EXPECT_EQ(duals.num_terms(1), 0);
  EXPECT_NO_THROW(duals.set_all(Eigen::Vector2d(0.5, 0.5)));
}

}  // namespace
}  // namespace tron::ocp
