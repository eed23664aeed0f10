// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// DiscHinge: values against the formula written out, Jacobians and piece Hessians against
// central differences (inside, outside, in a state with other components, with gu filled by
// garbage beforehand), the same term through AutoDiffMaxTerm, and the input checks.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <stdexcept>

#include "tron/ocp/autodiff.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/testing/derivative_check.hpp"

namespace tron::ocp {
namespace {

// The hinge on a 4-state, 2-control step, the point being (x_3, x_1).
const Eigen::Vector2d kCentre(1.5, -2.0);
constexpr double kRadius = 2.5, kWeight = 7.0;

DiscHinge term() { return DiscHinge(3, 1, kCentre, kRadius, kWeight); }

double formula(const Eigen::VectorXd& x) {
  return kWeight * (kRadius - std::hypot(x[3] - kCentre[0], x[1] - kCentre[1]));
}

TEST(DiscHinge, ValuesJacobiansAndHessiansMatchDifferences) {
  const DiscHinge h = term();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Eigen::VectorXd u = Eigen::Vector2d(0.3, -0.4);
  int inside = 0;
  for (int trial = 0; trial < 40; ++trial) {
    // Points from 0.2 to 2 radii from the centre, both inside and outside the disc.
    const double angle = 3.2 * unit(rng), rho = kRadius * (1.1 + 0.9 * unit(rng));
    Eigen::VectorXd x(4);
    x << unit(rng), kCentre[1] + rho * std::sin(angle), unit(rng), kCentre[0] + rho * std::cos(angle);
    inside += rho < kRadius;
    Eigen::VectorXd g(2), g2(2);
    Eigen::MatrixXd gx = Eigen::MatrixXd::Constant(4, 2, 99.0);
    Eigen::MatrixXd gu = Eigen::MatrixXd::Constant(2, 2, -99.0);
    h.jacobians(0, x, u, g, gx, gu);
    h.values(0, x, u, g2);
    EXPECT_EQ(g[0], 0.0);
    EXPECT_NEAR(g[1], formula(x), 1e-12 * kWeight * kRadius);
    EXPECT_EQ(g, g2);
    EXPECT_NEAR(h.clearance(x), -formula(x) / kWeight, 1e-12);
    EXPECT_TRUE(gu.isZero(0.0));
    EXPECT_TRUE(gx.col(0).isZero(0.0));
    auto piece = [&](const Eigen::VectorXd& v) {
      Eigen::VectorXd out(2);
      h.values(0, v, u, out);
      return out;
    };
    auto cj = testing::check_jacobian(piece, gx.transpose(), x, "gx");
    EXPECT_TRUE(cj.ok) << cj.log;
    // sum_j w_j hess g_j (only the x block is non-zero) against differences of the gradient.
    const Eigen::Vector2d w(0.4, 0.6);
    auto weighted_gradient = [&](const Eigen::VectorXd& v) {
      Eigen::VectorXd gv(2);
      Eigen::MatrixXd gxv(4, 2), guv(2, 2);
      h.jacobians(0, v, u, gv, gxv, guv);
      return Eigen::VectorXd(gxv * w);
    };
    Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(4, 4), lux = Eigen::MatrixXd::Zero(2, 4),
                    luu = Eigen::MatrixXd::Zero(2, 2);
    h.add_weighted_hessians(0, x, u, w, lxx, lux, luu);
    auto ch = testing::check_hessian_from_gradient(weighted_gradient, lxx, x, "lxx");
    EXPECT_TRUE(ch.ok) << ch.log;
    EXPECT_TRUE(lux.isZero(0.0));
    EXPECT_TRUE(luu.isZero(0.0));
    // The piece is concave: its weighted Hessian is negative semi-definite.
    EXPECT_LE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(lxx).eigenvalues().maxCoeff(), 1e-12);
  }
  EXPECT_GT(inside, 5);
  EXPECT_LT(inside, 35);
}

TEST(DiscHinge, AgreesWithTheAutodiffTerm) {
  const DiscHinge h = term();
  auto reference = make_autodiff_max_term<4, 2, 2>([](const auto& x, const auto&, auto& g) {
    using std::sqrt;
    using S = typename std::decay_t<decltype(g)>::Scalar;
    const S dx = x[3] - kCentre[0], dy = x[1] - kCentre[1];
    g[0] = S(0.0);
    g[1] = kWeight * (kRadius - sqrt(dx * dx + dy * dy));
  });
  const Eigen::VectorXd x = (Eigen::VectorXd(4) << 0.2, -1.1, 5.0, 2.9).finished();
  const Eigen::VectorXd u = Eigen::Vector2d(1.0, 2.0);
  Eigen::VectorXd g(2), ga(2);
  Eigen::MatrixXd gx(4, 2), gu(2, 2), gxa(4, 2), gua(2, 2);
  h.jacobians(0, x, u, g, gx, gu);
  reference->jacobians(0, x, u, ga, gxa, gua);
  EXPECT_LT((g - ga).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((gx - gxa).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((gu - gua).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::Vector2d w(0.25, 0.75);
  Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(4, 4), lux = Eigen::MatrixXd::Zero(2, 4),
                  luu = Eigen::MatrixXd::Zero(2, 2);
  Eigen::MatrixXd lxxa = lxx, luxa = lux, luua = luu;
  h.add_weighted_hessians(0, x, u, w, lxx, lux, luu);
  reference->add_weighted_hessians(0, x, u, w, lxxa, luxa, luua);
  EXPECT_LT((lxx - lxxa).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(DiscHinge, TerminalUseAndChecks) {
  const DiscHinge h = term();
  // As a terminal term: u and gu of size 0.
  const Eigen::VectorXd x = (Eigen::VectorXd(4) << 0.0, -2.0, 0.0, 1.5 + 1.0).finished();
  Eigen::VectorXd g(2);
  Eigen::MatrixXd gx(4, 2), gu(0, 2);
  h.jacobians(0, x, Eigen::VectorXd(), g, gx, gu);
  EXPECT_NEAR(g[1], kWeight * (kRadius - 1.0), 1e-12);
  EXPECT_NEAR(gx(3, 1), -kWeight, 1e-12);
  EXPECT_EQ(gx(1, 1), 0.0);
  EXPECT_TRUE(h.validate(4, 0, 10).empty());
  EXPECT_NE(h.validate(3, 2, 10).find("state has size 3"), std::string::npos);
  // At the centre the distance has no gradient: zero, and nothing added to the Hessian.
  Eigen::VectorXd c = Eigen::VectorXd::Zero(4);
  c[3] = kCentre[0];
  c[1] = kCentre[1];
  h.jacobians(0, c, Eigen::VectorXd(), g, gx, gu);
  EXPECT_EQ(g[1], kWeight * kRadius);
  EXPECT_TRUE(gx.isZero(0.0));
  Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(4, 4), none(0, 4), none2(0, 0);
  h.add_weighted_hessians(0, c, Eigen::VectorXd(), Eigen::Vector2d(0.5, 0.5), lxx, none, none2);
  EXPECT_TRUE(lxx.allFinite());
  EXPECT_TRUE(lxx.isZero(0.0));
  EXPECT_FALSE(h.is_affine());
  EXPECT_EQ(h.num_pieces(), 2);
  const auto copy = h.clone();
  Eigen::VectorXd g1(2), g2(2);
  h.values(0, x, Eigen::VectorXd(), g1);
  copy->values(0, x, Eigen::VectorXd(), g2);
  EXPECT_EQ(g1, g2);

  EXPECT_THROW(DiscHinge(-1, 0, kCentre, 1.0), std::invalid_argument);
  EXPECT_THROW(DiscHinge(1, 1, kCentre, 1.0), std::invalid_argument);
  EXPECT_THROW(DiscHinge(0, 1, Eigen::Vector2d(NAN, 0.0), 1.0), std::invalid_argument);
  EXPECT_THROW(DiscHinge(0, 1, kCentre, -1.0), std::invalid_argument);
  EXPECT_THROW(DiscHinge(0, 1, kCentre, 1.0, -2.0), std::invalid_argument);
  try {
    disc_hinge(0, 1, kCentre, INFINITY);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tron::ocp
