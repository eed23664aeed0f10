// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Automatic derivatives of dynamics, smooth costs and max-term pieces against central
// differences, at random points and near ties of max pieces.
#include "tron/ocp/autodiff.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "models.hpp"
#include "tron/ocp/integrators.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/testing/derivative_check.hpp"

namespace tron::ocp {
namespace {

using testing::check_gradient;
using testing::check_hessian_from_gradient;
using testing::check_jacobian;

Eigen::VectorXd random_vector(int n, unsigned seed) {
  std::srand(seed);
  return Eigen::VectorXd::Random(n);
}

// Checks dynamics Jacobians at (x, u) against central differences of step().
void expect_dynamics_jacobians(const Dynamics& dynamics,
                               int t,
                               const Eigen::VectorXd& x,
                               const Eigen::VectorXd& u,
                               const std::string& name) {
  const int n = dynamics.state_dim(), m = dynamics.control_dim();
  Eigen::VectorXd next(n), next_lin(n);
  Eigen::MatrixXd fx(n, n), fu(n, m);
  dynamics.step(t, x, u, next);
  dynamics.linearize(t, x, u, next_lin, fx, fu);
  EXPECT_NEAR((next - next_lin).norm(), 0.0, 1e-14 * (1.0 + next.norm())) << name;
  auto in_x = [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd out(n);
    dynamics.step(t, y, u, out);
    return out;
  };
  auto in_u = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd out(n);
    dynamics.step(t, x, v, out);
    return out;
  };
  const auto rx = check_jacobian(in_x, fx, x, name + " fx");
  const auto ru = check_jacobian(in_u, fu, u, name + " fu");
  EXPECT_TRUE(rx.ok) << rx.log;
  EXPECT_TRUE(ru.ok) << ru.log;
}

TEST(AutoDiffDynamics, DiscreteMapJacobiansMatchCentralDifferences) {
  const AutoDiffDynamics<test_models::WildMap, 3, 2> dynamics;
  EXPECT_EQ(dynamics.state_dim(), 3);
  EXPECT_EQ(dynamics.control_dim(), 2);
  EXPECT_FALSE(dynamics.is_linear());
  for (unsigned seed = 1; seed <= 20; ++seed) {
    expect_dynamics_jacobians(dynamics, static_cast<int>(seed % 7), random_vector(3, seed),
                              random_vector(2, 100 + seed), "wild map");
  }
  const std::unique_ptr<Dynamics> copy = dynamics.clone();
  expect_dynamics_jacobians(*copy, 3, random_vector(3, 5), random_vector(2, 6), "clone");
}

TEST(AutoDiffDynamics, StepMatchesTheFunctorOnDoubles) {
  const AutoDiffDynamics<test_models::WildMap, 3, 2> dynamics;
  const Eigen::Vector3d x(0.1, -0.4, 0.7);
  const Eigen::Vector2d u(0.3, -1.1);
  Eigen::Vector3d direct;
  test_models::WildMap()(4, x, u, direct);
  Eigen::VectorXd next(3);
  dynamics.step(4, x, u, next);
  EXPECT_EQ(next, Eigen::VectorXd(direct));
}

TEST(AutoDiffSmoothCost, GradientAndHessianMatchCentralDifferences) {
  const AutoDiffSmoothCost<test_models::WildCost, 3, 2> cost;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const int t = static_cast<int>(seed % 5);
    const Eigen::VectorXd z = random_vector(5, seed);
    auto value = [&](const Eigen::VectorXd& y) { return cost.value(t, y.head(3), y.tail(2)); };
    auto gradient = [&](const Eigen::VectorXd& y) {
      Eigen::VectorXd lx = Eigen::VectorXd::Zero(3), lu = Eigen::VectorXd::Zero(2);
      Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(3, 3), lux = Eigen::MatrixXd::Zero(2, 3);
      Eigen::MatrixXd luu = Eigen::MatrixXd::Zero(2, 2);
      cost.add_derivatives(t, y.head(3), y.tail(2), lx, lu, lxx, lux, luu);
      Eigen::VectorXd g(5);
      g << lx, lu;
      return g;
    };
    Eigen::VectorXd lx = Eigen::VectorXd::Zero(3), lu = Eigen::VectorXd::Zero(2);
    Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(3, 3), lux = Eigen::MatrixXd::Zero(2, 3);
    Eigen::MatrixXd luu = Eigen::MatrixXd::Zero(2, 2);
    const double f = cost.add_derivatives(t, z.head(3), z.tail(2), lx, lu, lxx, lux, luu);
    EXPECT_NEAR(f, value(z), 1e-14 * (1.0 + std::abs(f)));
    Eigen::VectorXd g(5);
    g << lx, lu;
    Eigen::MatrixXd H(5, 5);
    H << lxx, lux.transpose(), lux, luu;
    const auto rg = check_gradient(value, g, z, "wild cost gradient");
    const auto rh = check_hessian_from_gradient(gradient, H, z, "wild cost Hessian");
    EXPECT_TRUE(rg.ok) << rg.log;
    EXPECT_TRUE(rh.ok) << rh.log;
    EXPECT_TRUE(H.isApprox(H.transpose(), 1e-14));
  }
}

TEST(AutoDiffSmoothCost, TerminalCostOfStateAlone) {
  const AutoDiffSmoothCost<test_models::TerminalCost, 3, 0> cost;
  EXPECT_EQ(cost.validate(3, 0, 10), "");
  EXPECT_EQ(cost.validate(3, 2, 10), "");  // Nu = 0: a stage cost that ignores u
  EXPECT_NE(cost.validate(4, 0, 10), "");
  const Eigen::VectorXd none;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const Eigen::VectorXd x = random_vector(3, seed);
    auto value = [&](const Eigen::VectorXd& y) { return cost.value(7, y, none); };
    auto gradient = [&](const Eigen::VectorXd& y) {
      Eigen::VectorXd lx = Eigen::VectorXd::Zero(3), lu;
      Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(3, 3), lux(0, 3), luu(0, 0);
      cost.add_derivatives(7, y, none, lx, lu, lxx, lux, luu);
      return lx;
    };
    Eigen::VectorXd lx = Eigen::VectorXd::Zero(3), lu;
    Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(3, 3), lux(0, 3), luu(0, 0);
    cost.add_derivatives(7, x, none, lx, lu, lxx, lux, luu);
    const auto rg = check_gradient(value, lx, x);
    const auto rh = check_hessian_from_gradient(gradient, lxx, x);
    EXPECT_TRUE(rg.ok) << rg.log;
    EXPECT_TRUE(rh.ok) << rh.log;
  }
}

TEST(AutoDiffSmoothCost, SizeMismatchIsReportedByTheProblem) {
  Cost stage;
  stage.set_smooth(std::make_unique<AutoDiffSmoothCost<test_models::WildCost, 3, 2>>());
  EXPECT_THROW(Problem(3, Eigen::Vector3d::Zero(),
                       make_continuous_dynamics<3, 2>(test_models::UnicycleOde(), 0.1), Cost(),
                       stage),  // as a terminal cost it would need u
               std::invalid_argument);
  EXPECT_NO_THROW(Problem(3, Eigen::Vector3d::Zero(),
                          make_continuous_dynamics<3, 2>(test_models::UnicycleOde(), 0.1), stage,
                          Cost()));
}

// Checks piece Jacobians and weighted Hessians of a max-term at (x, u) with weights w.
template <class Term>
void expect_max_term_derivatives(const Term& term,
                                 int t,
                                 const Eigen::VectorXd& x,
                                 const Eigen::VectorXd& u,
                                 const Eigen::VectorXd& w,
                                 const std::string& name) {
  const int n = static_cast<int>(x.size()), m = static_cast<int>(u.size());
  const int k = term.num_pieces();
  Eigen::VectorXd z(n + m);
  z << x, u;
  Eigen::VectorXd g(k), g2(k);
  Eigen::MatrixXd gx(n, k), gu(m, k);
  term.values(t, x, u, g);
  term.jacobians(t, x, u, g2, gx, gu);
  EXPECT_NEAR((g - g2).norm(), 0.0, 1e-14) << name;
  auto pieces = [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd out(k);
    term.values(t, y.head(n), y.tail(m), out);
    return out;
  };
  Eigen::MatrixXd J(k, n + m);
  J << gx.transpose(), gu.transpose();
  const auto rj = check_jacobian(pieces, J, z, name + " Jacobian");
  EXPECT_TRUE(rj.ok) << rj.log;
  // The weighted Hessian is the Jacobian of the weighted gradient sum_j w_j grad g_j.
  auto weighted_gradient = [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd gy(k);
    Eigen::MatrixXd gxy(n, k), guy(m, k);
    term.jacobians(t, y.head(n), y.tail(m), gy, gxy, guy);
    Eigen::VectorXd out(n + m);
    out << gxy * w, guy * w;
    return out;
  };
  Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(n, n), lux = Eigen::MatrixXd::Zero(m, n);
  Eigen::MatrixXd luu = Eigen::MatrixXd::Zero(m, m);
  term.add_weighted_hessians(t, x, u, w, lxx, lux, luu);
  Eigen::MatrixXd H(n + m, n + m);
  H << lxx, lux.transpose(), lux, luu;
  const auto rh = check_hessian_from_gradient(weighted_gradient, H, z, name + " weighted Hessian");
  EXPECT_TRUE(rh.ok) << rh.log;
}

TEST(AutoDiffMaxTerm, PieceDerivativesMatchCentralDifferences) {
  const AutoDiffMaxTerm<test_models::ThreePieces, 3, 2, 3> term;
  EXPECT_EQ(term.num_pieces(), 3);
  EXPECT_FALSE(term.is_affine());
  for (unsigned seed = 1; seed <= 20; ++seed) {
    Eigen::VectorXd w = random_vector(3, 50 + seed).cwiseAbs();
    w /= w.sum();
    expect_max_term_derivatives(term, static_cast<int>(seed % 4), random_vector(3, seed),
                                random_vector(2, 200 + seed), w, "three pieces");
  }
}

TEST(AutoDiffMaxTerm, StateOnlyHingeNearItsTie) {
  // Points on the obstacle's boundary circle (the tie of max(0, r - d)) and just inside and out.
  const test_models::DiscObstacle disc;
  const AutoDiffMaxTerm<test_models::DiscObstacle, 3, 0, 2> term(disc);
  const Eigen::Vector2d u(0.4, -0.3);  // a stage term of x alone, with m = 2
  EXPECT_EQ(term.validate(3, 2, 5), "");
  for (int k = 0; k < 12; ++k) {
    const double angle = 0.5 * k;
    for (double offset : {-1e-7, 0.0, 1e-7, 0.3}) {
      const double d = disc.radius + offset;
      const Eigen::Vector3d x(disc.cx + d * std::cos(angle), disc.cy + d * std::sin(angle), 0.2);
      expect_max_term_derivatives(term, 0, x, u, Eigen::Vector2d(0.3, 0.7), "disc hinge");
      Eigen::VectorXd g(2);
      Eigen::MatrixXd gx(3, 2), gu = Eigen::MatrixXd::Ones(2, 2);
      term.jacobians(0, x, u, g, gx, gu);
      EXPECT_NEAR(g[1], -offset, 1e-12);
      EXPECT_EQ(gu, Eigen::MatrixXd::Zero(2, 2));  // no dependence on u
    }
  }
}

TEST(AutoDiffMaxTerm, NearTiesOfNonlinearPieces) {
  // Move along u_0 until pieces 0 and 2 tie, then check derivatives there.
  const AutoDiffMaxTerm<test_models::ThreePieces, 3, 2, 3> term;
  const Eigen::Vector3d x(0.4, 0.8, -0.5);
  Eigen::Vector2d u(0.0, 0.6);
  auto gap = [&](double v) {
    Eigen::VectorXd g(3);
    term.values(0, x, Eigen::Vector2d(v, u[1]), g);
    return g[0] - g[2];
  };
  double lo = -3.0, hi = 3.0;
  ASSERT_LT(gap(lo) * gap(hi), 0.0);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (gap(lo) * gap(mid) <= 0.0 ? hi : lo) = mid;
  }
  u[0] = 0.5 * (lo + hi);
  EXPECT_NEAR(gap(u[0]), 0.0, 1e-12);
  expect_max_term_derivatives(term, 0, x, u, Eigen::Vector3d(0.5, 0.0, 0.5), "tie");
  expect_max_term_derivatives(term, 0, x, u, Eigen::Vector3d(1.0, 0.0, 0.0), "tie, one-hot");
}

TEST(AutoDiff, GenericLambdasWork) {
  auto dynamics = make_autodiff_dynamics<2, 1>([](const auto& x, const auto& u, auto& next) {
    using std::sin;
    next[0] = x[0] + 0.1 * x[1];
    next[1] = x[1] + 0.1 * (u[0] - sin(x[0]));
  });
  expect_dynamics_jacobians(*dynamics, 0, Eigen::Vector2d(0.3, -0.2), Eigen::VectorXd::Ones(1),
                            "lambda dynamics");
  auto cost = make_autodiff_cost<2, 1>([](int t, const auto& x, const auto& u) {
    using std::exp;
    return exp(x[0] * u[0]) + x[1] * x[1] * (1.0 + t);
  });
  Eigen::VectorXd lx = Eigen::VectorXd::Zero(2), lu = Eigen::VectorXd::Zero(1);
  Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(2, 2), lux = Eigen::MatrixXd::Zero(1, 2);
  Eigen::MatrixXd luu = Eigen::MatrixXd::Zero(1, 1);
  const Eigen::Vector2d x(0.5, 2.0);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.4);
  const double f = cost->add_derivatives(1, x, u, lx, lu, lxx, lux, luu);
  const double e = std::exp(0.2);
  EXPECT_NEAR(f, e + 8.0, 1e-14);
  EXPECT_NEAR(lx[0], 0.4 * e, 1e-14);
  EXPECT_NEAR(lx[1], 8.0, 1e-14);
  EXPECT_NEAR(lu[0], 0.5 * e, 1e-14);
  EXPECT_NEAR(lxx(0, 0), 0.16 * e, 1e-14);
  EXPECT_NEAR(lxx(1, 1), 4.0, 1e-14);
  EXPECT_NEAR(lux(0, 0), e + 0.2 * e, 1e-14);  // d/du (u e^{xu}) = e^{xu} + x u e^{xu}
  EXPECT_NEAR(luu(0, 0), 0.25 * e, 1e-14);
  auto term = make_autodiff_max_term<2, 1, 2>([](const auto& y, const auto& v, auto& g) {
    g[0] = y[0] * v[0];
    g[1] = -y[0] * v[0];
  });
  EXPECT_EQ(term->num_pieces(), 2);
}

// The time-varying barrier of docs/modeling.md: off at t = 0.
struct BoxBarrier {
  template <class S>
  S operator()(int t, const Eigen::Matrix<S, 6, 1>& x, const Eigen::Matrix<S, 3, 1>&) const {
    using std::exp;
    if (t == 0) return S(0.0);
    S b(0.0);
    for (int i = 0; i < 3; ++i) b += exp(-(x[i] + 3.0)) + exp(-(3.0 - x[i]));
    return b;
  }
};

TEST(AutoDiffSmoothCost, TimeVaryingBarrierOfTheGuide) {
  const AutoDiffSmoothCost<BoxBarrier, 6, 3> cost;
  const Eigen::VectorXd x = random_vector(6, 3), u = random_vector(3, 4);
  EXPECT_EQ(cost.value(0, x, u), 0.0);
  double expected = 0.0;
  for (int i = 0; i < 3; ++i) expected += std::exp(-(x[i] + 3.0)) + std::exp(-(3.0 - x[i]));
  EXPECT_NEAR(cost.value(5, x, u), expected, 1e-14);
  Eigen::VectorXd lx = Eigen::VectorXd::Zero(6), lu = Eigen::VectorXd::Zero(3);
  Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(6, 6), lux = Eigen::MatrixXd::Zero(3, 6);
  Eigen::MatrixXd luu = Eigen::MatrixXd::Zero(3, 3);
  cost.add_derivatives(5, x, u, lx, lu, lxx, lux, luu);
  for (int i = 0; i < 3; ++i) {
    const double second = std::exp(-(x[i] + 3.0)) + std::exp(-(3.0 - x[i]));
    EXPECT_NEAR(lxx(i, i), second, 1e-14);
    EXPECT_NEAR(lx[i], -std::exp(-(x[i] + 3.0)) + std::exp(-(3.0 - x[i])), 1e-14);
  }
  EXPECT_EQ(lxx.bottomRightCorner(3, 3), Eigen::MatrixXd::Zero(3, 3));
  EXPECT_EQ(lu, Eigen::VectorXd::Zero(3));
  EXPECT_EQ(lux, Eigen::MatrixXd::Zero(3, 6));
}

}  // namespace
}  // namespace tron::ocp
