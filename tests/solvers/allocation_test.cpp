// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// No heap allocation inside the solvers' iteration loops: malloc, calloc and realloc of this
// test binary are interposed (glibc) and counted while a warmed-up solve runs. This catches
// Eigen's allocations too (they go through malloc, not operator new).
#include <gtest/gtest.h>

#include <cstddef>
#include <random>
#include <utility>
#include <vector>

#include "solvers/test_models.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/smoothed_objective.hpp"
#include "tron/solvers/tron_ilqr.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TRON_COUNT_MALLOC 0
#else
#define TRON_COUNT_MALLOC 1
#endif

#if TRON_COUNT_MALLOC
namespace {
bool g_counting = false;
long g_allocations = 0;
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);

void* malloc(std::size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_realloc(pointer, size);
}
}
#endif

namespace tron::solvers {
namespace {

// Counts the allocations made by `body`.
template <class F>
long allocations_in(F&& body) {
#if TRON_COUNT_MALLOC
  g_allocations = 0;
  g_counting = true;
  body();
  g_counting = false;
  return g_allocations;
#else
  body();
  return 0;
#endif
}

TEST(Allocation, CounterSeesEigenAndNew) {
#if !TRON_COUNT_MALLOC
  GTEST_SKIP() << "malloc interposition is off under sanitizers";
#endif
  const long count = allocations_in([] {
    Eigen::VectorXd v(100);
    v.setZero();
    std::vector<int> w(static_cast<std::size_t>(v.size()), 1);  // operator new
    EXPECT_EQ(v.sum() + static_cast<double>(w.size()), 100.0);
  });
  EXPECT_GE(count, 2);
}

TEST(Allocation, IlqrSolveAllocatesNothingOnceWarm) {
  std::mt19937 rng(3);
  const test::ConvexData d = test::random_convex(rng, 20, 4, 2, 1.0);
  const ocp::Problem problem = test::make_problem(d);
  IlqrOptions options;
  options.max_iterations = 30;
  Ilqr ilqr(problem, options);
  TrajectoryResult result;
  const Eigen::MatrixXd u0 = Eigen::MatrixXd::Constant(2, 20, 0.5);
  ilqr.solve(u0, result);  // warm-up: sizes the result
  ASSERT_GT(result.iterations, 1) << result.message;
  const long count = allocations_in([&] { ilqr.solve(u0, result); });
  EXPECT_EQ(count, 0);
  EXPECT_GT(result.iterations, 1);
}

TEST(Allocation, IlqrMinimizeOnTheSmoothedObjectiveAllocatesNothing) {
  std::mt19937 rng(4);
  const test::ConvexData d = test::random_convex(rng, 20, 4, 2, 1.0);
  const ocp::Problem problem = test::make_problem(d);
  ocp::DualWeights duals(problem);
  SmoothedObjective smoothed(problem, duals, 0.1);
  Ilqr ilqr(problem, smoothed);
  Eigen::MatrixXd u = Eigen::MatrixXd::Constant(2, 20, 0.5);
  Eigen::MatrixXd x(4, 21);
  double gradient = 0.0;
  core::Status status = core::Status::kNotRun;
  int iterations = 0;
  const long count = allocations_in(
      [&] { iterations = ilqr.minimize(u, x, 1e-10, 50, &gradient, &status); });
  EXPECT_EQ(count, 0);
  EXPECT_GT(iterations, 1);
}

}  // namespace
}  // namespace tron::solvers

namespace tron::solvers {
namespace {

TEST(Allocation, TronSolveWithCertificateAllocatesNothingOnceWarm) {
  std::mt19937 rng(6);
  const test::ConvexData d = test::random_convex(rng, 15, 3, 2, 1.0);
  const ocp::Problem problem = test::make_problem(d);
  TronIlqr tron(problem);
  ASSERT_TRUE(tron.certifies());
  TrajectoryResult result;
  const Eigen::MatrixXd u0 = Eigen::MatrixXd::Zero(2, 15);
  tron.solve(u0, result);  // warm-up: sizes the result
  ASSERT_GT(result.iterations, 2) << result.message;
  const long count = allocations_in([&] { tron.solve(u0, result); });
  EXPECT_EQ(count, 0);
  EXPECT_EQ(result.status, core::Status::kConverged);
}

}  // namespace
}  // namespace tron::solvers

namespace tron::solvers {
namespace {

// Control bounds: box QPs in the backward pass, the projected forward pass and the box
// certificate allocate nothing either (fixed-size 3x2 and dynamic 5x3 workspaces).
TEST(Allocation, BoundedTronSolveWithCertificateAllocatesNothingOnceWarm) {
  for (const auto& size : {std::pair<int, int>{3, 2}, std::pair<int, int>{5, 3}}) {
    std::mt19937 rng(8);
    const int n = size.first, m = size.second;
    const test::ConvexData d = test::random_convex(rng, 15, n, m, 1.0);
    ocp::Problem problem = test::make_problem(d);
    problem.set_control_bounds(Eigen::VectorXd::Constant(m, -0.2),
                               Eigen::VectorXd::Constant(m, 0.2));
    TronIlqr tron(problem);
    ASSERT_TRUE(tron.certifies());
    TrajectoryResult result;
    const Eigen::MatrixXd u0 = Eigen::MatrixXd::Constant(m, 15, 1.0);  // outside the box
    tron.solve(u0, result);  // warm-up: sizes the result
    ASSERT_GT(result.iterations, 1) << result.full_report();
    const long count = allocations_in([&] { tron.solve(u0, result); });
    EXPECT_EQ(count, 0);
    EXPECT_EQ(problem.control_bound_violation(result.u), 0.0);
  }
}

}  // namespace
}  // namespace tron::solvers
