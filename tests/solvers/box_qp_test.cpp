// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The box QP against brute force: on small random strictly convex instances, enumerate every
// assignment of each component to {lower bound, upper bound, free}, solve the reduced linear
// system and keep the feasible assignment satisfying the KKT conditions (it is unique).
#include "tron/solvers/box_qp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace tron::solvers {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Instance {
  Eigen::MatrixXd H;
  Eigen::VectorXd g, lo, hi;
};

Instance random_instance(std::mt19937& rng, int n, bool infinite_sides) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Instance p;
  Eigen::MatrixXd L(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) L(i, j) = N(rng);
  p.H = L * L.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
  p.g.resize(n);
  p.lo.resize(n);
  p.hi.resize(n);
  for (int i = 0; i < n; ++i) {
    p.g[i] = 3.0 * N(rng);
    const double a = N(rng), b = N(rng);
    p.lo[i] = std::min(a, b);
    p.hi[i] = std::max(a, b);
    if (infinite_sides && U(rng) < 0.25) p.lo[i] = -kInf;
    if (infinite_sides && U(rng) < 0.25) p.hi[i] = kInf;
    if (U(rng) < 0.1) {  // a fixed component
      const double v = std::isfinite(p.lo[i]) ? p.lo[i] : (std::isfinite(p.hi[i]) ? p.hi[i] : a);
      p.lo[i] = p.hi[i] = v;
    }
  }
  return p;
}

// The KKT point by enumeration of 3^n active sets.
Eigen::VectorXd brute_force(const Instance& p, int* solutions) {
  const int n = static_cast<int>(p.g.size());
  int count = 1;
  for (int i = 0; i < n; ++i) count *= 3;
  Eigen::VectorXd best;
  *solutions = 0;
  for (int code = 0; code < count; ++code) {
    // state 0: at lo, 1: at hi, 2: free.
    Eigen::VectorXi state(n);
    int c = code;
    bool possible = true;
    for (int i = 0; i < n; ++i) {
      state[i] = c % 3;
      c /= 3;
      if ((state[i] == 0 && !std::isfinite(p.lo[i])) || (state[i] == 1 && !std::isfinite(p.hi[i])))
        possible = false;
    }
    if (!possible) continue;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    std::vector<int> free;
    for (int i = 0; i < n; ++i) {
      if (state[i] == 0) x[i] = p.lo[i];
      if (state[i] == 1) x[i] = p.hi[i];
      if (state[i] == 2) free.push_back(i);
    }
    if (!free.empty()) {
      const int f = static_cast<int>(free.size());
      Eigen::MatrixXd Hff(f, f);
      Eigen::VectorXd rhs(f);
      for (int a = 0; a < f; ++a) {
        rhs[a] = -p.g[free[a]];
        for (int i = 0; i < n; ++i) {
          if (state[i] != 2) rhs[a] -= p.H(free[a], i) * x[i];
        }
        for (int b = 0; b < f; ++b) Hff(a, b) = p.H(free[a], free[b]);
      }
      const Eigen::VectorXd xf = Hff.ldlt().solve(rhs);
      for (int a = 0; a < f; ++a) x[free[a]] = xf[a];
    }
    const Eigen::VectorXd grad = p.H * x + p.g;
    const double tol = 1e-10;
    bool kkt = true;
    for (int i = 0; i < n && kkt; ++i) {
      if (x[i] < p.lo[i] - tol || x[i] > p.hi[i] + tol) kkt = false;
      if (state[i] == 0 && grad[i] < -tol && p.lo[i] < p.hi[i]) kkt = false;
      if (state[i] == 1 && grad[i] > tol && p.lo[i] < p.hi[i]) kkt = false;
    }
    if (kkt) {
      ++*solutions;
      best = x;
    }
  }
  return best;
}

double value(const Instance& p, const Eigen::VectorXd& x) {
  return 0.5 * x.dot(p.H * x) + p.g.dot(x);
}

TEST(BoxQp, MatchesBruteForceOnRandomInstances) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 6;
    const Instance p = random_instance(rng, n, trial % 2 == 1);
    int solutions = 0;
    const Eigen::VectorXd truth = brute_force(p, &solutions);
    ASSERT_GE(solutions, 1) << "trial " << trial;
    // Warm starts: none, the truth itself, and a random point far away.
    for (int start = 0; start < 3; ++start) {
      Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n);
      if (start == 1) x0 = truth;
      if (start == 2) x0 = 10.0 * Eigen::VectorXd::Random(n);
      const BoxQpResult r = solve_box_qp(p.H, p.g, p.lo, p.hi, x0);
      ASSERT_TRUE(r.status == BoxQpStatus::kConverged || r.status == BoxQpStatus::kAllClamped)
          << "trial " << trial << " start " << start << ": " << box_qp_status_name(r.status);
      EXPECT_LE((r.x - truth).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + truth.cwiseAbs().maxCoeff()))
          << "trial " << trial << " start " << start;
      EXPECT_LE(value(p, r.x), value(p, truth) + 1e-12 * (1.0 + std::abs(value(p, truth))));
      EXPECT_TRUE(((r.x - p.lo).array() >= 0.0).all() && ((p.hi - r.x).array() >= 0.0).all());
      // Free set: components not held at a bound by an outward gradient.
      const Eigen::VectorXd grad = p.H * r.x + p.g;
      for (int i = 0; i < n; ++i) {
        if (!r.free[i]) {
          EXPECT_TRUE((r.x[i] == p.lo[i] && grad[i] > 0.0) || (r.x[i] == p.hi[i] && grad[i] < 0.0));
        }
      }
    }
  }
}

TEST(BoxQp, FixedSizeMatchesDynamicAndGivesTheFreeFactor) {
  std::mt19937 rng(11);
  BoxQp<3> qp(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Instance p = random_instance(rng, 3, false);
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    const Eigen::Matrix3d H = p.H;
    const Eigen::Vector3d g = p.g, lo = p.lo, hi = p.hi;
    const BoxQpStatus status = qp.solve(H, g, lo, hi, x);
    const BoxQpResult r = solve_box_qp(p.H, p.g, p.lo, p.hi);
    ASSERT_EQ(status, r.status);
    EXPECT_LE((x - r.x).cwiseAbs().maxCoeff(), 1e-12);
    if (qp.has_factor()) {
      // The factor inverts H on the free set and is the identity on the clamped one.
      Eigen::Matrix3d expected = Eigen::Matrix3d::Identity();
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (qp.free_set()[i] && qp.free_set()[j]) expected(i, j) = H(i, j);
          else if (i != j) expected(i, j) = 0.0;
      const Eigen::Matrix3d rebuilt = qp.free_factor().reconstructedMatrix();
      EXPECT_LE((rebuilt - expected).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
}

TEST(BoxQp, UnboundedIsPlainNewtonAndIndefiniteIsReported) {
  const Eigen::Matrix2d H = (Eigen::Matrix2d() << 2.0, 0.5, 0.5, 1.0).finished();
  const Eigen::Vector2d g(1.0, -2.0);
  const Eigen::Vector2d lo(-kInf, -kInf), hi(kInf, kInf);
  const BoxQpResult r = solve_box_qp(H, g, lo, hi);
  EXPECT_EQ(r.status, BoxQpStatus::kConverged);
  EXPECT_LE((r.x - H.ldlt().solve(-g)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LE(r.iterations, 1);
  // Indefinite on the free set.
  const Eigen::Matrix2d bad = (Eigen::Matrix2d() << 1.0, 2.0, 2.0, 1.0).finished();
  EXPECT_EQ(solve_box_qp(bad, g, lo, hi).status, BoxQpStatus::kNotPositiveDefinite);
  // ... but fine once the box clamps the direction of negative curvature away: x = (1, 1) is
  // a corner with an outward gradient.
  const Eigen::Vector2d g2(-10.0, -10.0), lo2(0.0, 0.0), hi2(1.0, 1.0);
  const BoxQpResult corner = solve_box_qp(bad, g2, lo2, hi2, Eigen::Vector2d(1.0, 1.0));
  EXPECT_EQ(corner.status, BoxQpStatus::kAllClamped);
  EXPECT_EQ(corner.x, Eigen::Vector2d(1.0, 1.0));
}

TEST(BoxQp, InvalidInputNamesTheArgument) {
  const Eigen::Matrix2d H = Eigen::Matrix2d::Identity();
  const Eigen::Vector2d g(1.0, 1.0), lo(0.0, 0.0), hi(1.0, 1.0);
  EXPECT_THROW(solve_box_qp(Eigen::MatrixXd::Identity(3, 3), g, lo, hi), std::invalid_argument);
  EXPECT_THROW(solve_box_qp(H, g, Eigen::VectorXd::Zero(3), hi), std::invalid_argument);
  EXPECT_THROW(solve_box_qp(H, g, hi, lo), std::invalid_argument);
  BoxQpOptions bad;
  bad.armijo = 2.0;
  EXPECT_NE(bad.validate().find("armijo"), std::string::npos);
  EXPECT_THROW(solve_box_qp(H, g, lo, hi, Eigen::VectorXd(), bad), std::invalid_argument);
}

}  // namespace
}  // namespace tron::solvers
