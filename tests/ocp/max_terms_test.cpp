// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
#include "tron/ocp/max_terms.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace tron::ocp {
namespace {

TEST(AffineMaxTerm, ValuesAndJacobians) {
  Eigen::MatrixXd ax(3, 3), au(2, 3);
  ax << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  au << -1, 0, 1, 0.5, 0.25, 0;
  const Eigen::Vector3d b(0.1, 0.2, 0.3);
  AffineMaxTerm term(ax, au, b);
  EXPECT_EQ(term.num_pieces(), 3);
  EXPECT_TRUE(term.is_affine());
  const Eigen::Vector3d x(1.0, -1.0, 2.0);
  const Eigen::Vector2d u(0.5, 4.0);
  Eigen::VectorXd g(3), g2(3);
  term.values(0, x, u, g);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(g[j], ax.col(j).dot(x) + au.col(j).dot(u) + b[j], 1e-15);
  }
  Eigen::MatrixXd gx(3, 3), gu(2, 3);
  term.jacobians(0, x, u, g2, gx, gu);
  EXPECT_EQ(g2, g);
  EXPECT_EQ(gx, ax);
  EXPECT_EQ(gu, au);
  // Weighted Hessians of affine pieces are zero: nothing is added.
  Eigen::MatrixXd lxx = Eigen::MatrixXd::Ones(3, 3), lux = Eigen::MatrixXd::Ones(2, 3);
  Eigen::MatrixXd luu = Eigen::MatrixXd::Ones(2, 2);
  term.add_weighted_hessians(0, x, u, Eigen::Vector3d(0.2, 0.3, 0.5), lxx, lux, luu);
  EXPECT_EQ(lxx, Eigen::MatrixXd::Ones(3, 3));
  EXPECT_FALSE(term.is_control_l1(nullptr, nullptr));
}

TEST(AffineMaxTerm, MissingRowsAreZero) {
  // ax gives only x_0; the problem has n = 3, m = 2.
  Eigen::MatrixXd ax(1, 2);
  ax << 2.0, -2.0;
  AffineMaxTerm term(ax, Eigen::MatrixXd(), Eigen::Vector2d(0.0, 1.0));
  const Eigen::Vector3d x(1.5, 7.0, 8.0);
  const Eigen::Vector2d u(3.0, 4.0);
  Eigen::VectorXd g(2);
  Eigen::MatrixXd gx = Eigen::MatrixXd::Constant(3, 2, 9.0), gu = Eigen::MatrixXd::Constant(2, 2, 9.0);
  term.jacobians(0, x, u, g, gx, gu);
  EXPECT_EQ(g, Eigen::Vector2d(3.0, -2.0));
  Eigen::MatrixXd expected_gx = Eigen::MatrixXd::Zero(3, 2);
  expected_gx.row(0) = ax;
  EXPECT_EQ(gx, expected_gx);
  EXPECT_EQ(gu, Eigen::MatrixXd::Zero(2, 2));
  EXPECT_EQ(term.validate(3, 2, 10), "");
  EXPECT_EQ(term.validate(3, 0, 10), "");  // no u: fine as a terminal term
  EXPECT_EQ(term.validate(1, 0, 10), "");
  // Terminal evaluation with u of size 0.
  Eigen::VectorXd none;
  Eigen::MatrixXd gu0(0, 2);
  term.jacobians(0, x, none, g, gx, gu0);
  EXPECT_EQ(g, Eigen::Vector2d(3.0, -2.0));
}

TEST(AffineMaxTerm, ValidateNamesTheField) {
  AffineMaxTerm term(Eigen::MatrixXd::Ones(3, 2), Eigen::MatrixXd::Ones(2, 2), Eigen::Vector2d(0, 0));
  EXPECT_NE(term.validate(2, 2, 0).find("ax"), std::string::npos);
  EXPECT_NE(term.validate(3, 1, 0).find("au"), std::string::npos);
  EXPECT_NE(term.validate(3, 0, 0).find("terminal"), std::string::npos);
  EXPECT_EQ(term.validate(3, 2, 0), "");
  // A zero au block (e.g. from a dense file) is accepted in a terminal cost.
  AffineMaxTerm zero_au(Eigen::MatrixXd::Ones(3, 2), Eigen::MatrixXd::Zero(2, 2), Eigen::Vector2d(0, 0));
  EXPECT_EQ(zero_au.validate(3, 0, 0), "");
}

TEST(AffineMaxTerm, RejectsBadConstruction) {
  EXPECT_THROW(AffineMaxTerm(Eigen::MatrixXd(), Eigen::MatrixXd(), Eigen::VectorXd::Zero(1)),
               std::invalid_argument);
  EXPECT_THROW(AffineMaxTerm(Eigen::MatrixXd::Ones(2, 3), Eigen::MatrixXd(), Eigen::Vector2d(0, 0)),
               std::invalid_argument);
  EXPECT_THROW(AffineMaxTerm(Eigen::MatrixXd(), Eigen::MatrixXd::Ones(2, 1), Eigen::Vector2d(0, 0)),
               std::invalid_argument);
  EXPECT_THROW(AffineMaxTerm(Eigen::MatrixXd(), Eigen::MatrixXd(), Eigen::Vector2d(0, std::nan(""))),
               std::invalid_argument);
}

TEST(MaxTermHelpers, AbsControlIsWeightedAbsoluteValueAndL1) {
  const std::unique_ptr<MaxTerm> term = abs_control(1, 2.5);
  int index = -1;
  double weight = 0.0;
  ASSERT_TRUE(term->is_control_l1(&index, &weight));
  EXPECT_EQ(index, 1);
  EXPECT_EQ(weight, 2.5);
  const Eigen::Vector2d x(3.0, 4.0);
  for (double v : {-1.5, 0.0, 0.75}) {
    Eigen::Vector3d u(9.0, v, -9.0);
    Eigen::VectorXd g(2);
    term->values(0, x, u, g);
    EXPECT_DOUBLE_EQ(g.maxCoeff(), 2.5 * std::abs(v));
  }
  EXPECT_THROW(abs_control(-1), std::invalid_argument);
  EXPECT_THROW(abs_control(0, -1.0), std::invalid_argument);
  const std::unique_ptr<MaxTerm> copy = term->clone();
  EXPECT_TRUE(copy->is_control_l1(&index, &weight));
}

TEST(MaxTermHelpers, AbsStateIsNotControlL1) {
  const std::unique_ptr<MaxTerm> term = abs_state(2, 3.0);
  EXPECT_FALSE(term->is_control_l1(nullptr, nullptr));
  Eigen::Vector3d x(1.0, 2.0, -4.0);
  Eigen::VectorXd g(2), none;
  term->values(0, x, none, g);
  EXPECT_DOUBLE_EQ(g.maxCoeff(), 12.0);
  EXPECT_EQ(term->validate(3, 0, 5), "");
  EXPECT_NE(term->validate(2, 0, 5), "");
}

TEST(MaxTermHelpers, L1NormsSkipZeroWeights) {
  const auto terms = l1_controls(Eigen::Vector3d(1.0, 0.0, 2.0));
  ASSERT_EQ(terms.size(), 2u);
  int index = -1;
  double weight = 0;
  ASSERT_TRUE(terms[1]->is_control_l1(&index, &weight));
  EXPECT_EQ(index, 2);
  EXPECT_EQ(weight, 2.0);
  const Eigen::Vector3d u(-1.0, 5.0, 0.5);
  double total = 0.0;
  for (const auto& term : terms) {
    Eigen::VectorXd g(2);
    term->values(0, Eigen::VectorXd::Zero(1), u, g);
    total += g.maxCoeff();
  }
  EXPECT_DOUBLE_EQ(total, 1.0 * 1.0 + 2.0 * 0.5);
  EXPECT_EQ(l1_states(Eigen::Vector2d(0.0, 3.0)).size(), 1u);
  try {
    l1_controls(Eigen::Vector3d(1.0, -2.0, 0.0));
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("weights(1)"), std::string::npos);
  }
}

TEST(MaxTermHelpers, HingeIsPositivePart) {
  const Eigen::Vector2d ax(1.0, -2.0);
  const Eigen::VectorXd au = Eigen::VectorXd::Constant(1, 0.5);
  const std::unique_ptr<MaxTerm> term = hinge(ax, au, -1.0, 3.0);
  EXPECT_TRUE(term->is_affine());
  EXPECT_FALSE(term->is_control_l1(nullptr, nullptr));
  for (double s : {-2.0, 0.0, 1.0, 4.0}) {
    const Eigen::Vector2d x(s, 0.25 * s);
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, s);
    Eigen::VectorXd g(2);
    term->values(0, x, u, g);
    const double h = ax.dot(x) + au.dot(u) - 1.0;
    EXPECT_DOUBLE_EQ(g.maxCoeff(), 3.0 * std::max(0.0, h));
  }
  EXPECT_THROW(hinge(ax, au, std::nan(""), 1.0), std::invalid_argument);
  EXPECT_THROW(hinge(ax, au, 0.0, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace tron::ocp
