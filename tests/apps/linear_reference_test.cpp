// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The independent references of the CLI tests checked against each other: on an L1 problem the
// weak-duality bound of the duals read off FISTA's solution equals FISTA's objective (strong
// duality), and the condensed objective equals the problem's own on random controls.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "linear_reference.hpp"
#include "tron/io/linear_problem.hpp"

namespace tron {
namespace {

namespace ref = testing_reference;

TEST(LinearReference, FistaOptimumHasAZeroDualityGap) {
  const io::LinearProblemSpec spec = io::read_linear_problem(TRON_SOURCE_DIR "/tests/data/linear_l1.json");
  const ref::CondensedProblem c = ref::condense(spec);
  const Eigen::VectorXd U = ref::fista_l1_controls(spec);
  const Eigen::MatrixXd H = c.M.transpose() * c.W * c.M;
  const Eigen::VectorXd grad = 2.0 * H * U + 2.0 * c.M.transpose() * (c.W * (c.z0 - c.zr));
  // Duals of |w u_i| = max(w u_i, -w u_i): theta_1 - theta_2 = sign(u_i), or -grad_i / w_i at 0.
  std::vector<std::vector<Eigen::VectorXd>> stage(static_cast<std::size_t>(spec.horizon));
  for (int t = 0; t < spec.horizon; ++t) {
    for (int i = 0; i < spec.control_dim(); ++i) {
      const Eigen::Index k = static_cast<Eigen::Index>(t) * spec.control_dim() + i;
      const double w = spec.stage.l1_u(i);
      double s = U(k) > 0 ? 1.0 : U(k) < 0 ? -1.0 : -grad(k) / w;
      s = std::clamp(s, -1.0, 1.0);
      stage[static_cast<std::size_t>(t)].push_back(Eigen::Vector2d(0.5 * (1 + s), 0.5 * (1 - s)));
    }
  }
  const double optimum = ref::objective(c, U);
  const double bound = ref::dual_lower_bound(c, stage, {});
  EXPECT_NEAR(bound, optimum, 1e-9 * optimum);
  // Any other duals give a lower bound below the optimum.
  for (auto& step : stage) {
    for (auto& theta : step) theta = Eigen::Vector2d(0.5, 0.5);
  }
  EXPECT_LT(ref::dual_lower_bound(c, stage, {}), optimum);
}

TEST(LinearReference, CondensedObjectiveEqualsTheProblemObjective) {
  const io::LinearProblemSpec spec =
      io::read_linear_problem(TRON_SOURCE_DIR "/tests/data/linear_example.json");
  const ref::CondensedProblem c = ref::condense(spec);
  const ocp::Problem problem = io::to_problem(spec);
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::MatrixXd u = Eigen::MatrixXd::NullaryExpr(1, spec.horizon, [&] { return normal(rng); });
    const double expected = ref::objective(c, ref::stack(u));
    EXPECT_NEAR(problem.objective(u), expected, 1e-11 * std::abs(expected));
  }
}

}  // namespace
}  // namespace tron
