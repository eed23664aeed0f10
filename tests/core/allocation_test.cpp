// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// No heap allocation inside the iteration loops: a counting global operator new shows that
// Newton allocates nothing and that a TRON solve allocates the same whatever its iteration count
// (the result's storage is sized once, before the loop).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "tests/core/lasso_reference.hpp"
#include "tron/core/newton.hpp"
#include "tron/core/tron.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// The replacements are kept out of line (as the standard requires them to be non-inline):
// inlined into a caller, the delete's free() would meet an operator new there, which GCC
// reports as a mismatched pair (-Wmismatched-new-delete, seen with the sanitizers). The
// library's array forms call these.
[[gnu::noinline]] void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace tron::core {
namespace {

using testing_support::LassoInstance;

TEST(Allocation, NewtonMinimizeAllocatesNothing) {
  const LassoInstance lasso = LassoInstance::random(40, 6, 3);
  const StructuredObjective F = lasso.objective_function();
  SmoothedObjective L(F);
  const Eigen::VectorXd log_theta = Eigen::VectorXd::Constant(F.total_pieces(), std::log(0.5));
  L.set_duals(1e-3, log_theta);
  Newton newton(F.dimension());
  Eigen::VectorXd y = Eigen::VectorXd::Constant(F.dimension(), 0.3);
  const long before = g_allocations.load();
  const NewtonReport r = newton.minimize(L, y, 1e-12);
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(r.iterations, 1);
}

TEST(Allocation, TronSolveAllocatesIndependentlyOfItsIterationCount) {
  const LassoInstance lasso = LassoInstance::random(40, 6, 3);
  const StructuredObjective F = lasso.objective_function();
  auto allocations_for = [&](int iterations) {
    TronOptions o;
    o.max_iterations = iterations;
    o.stationarity_tolerance = 0.0;
    Tron tron(F, o);
    const Eigen::VectorXd y0 = Eigen::VectorXd::Zero(F.dimension());
    tron.solve(y0);  // warm-up
    const long before = g_allocations.load();
    const SolveResult r = tron.solve(y0);
    EXPECT_EQ(r.iterations, iterations);
    return g_allocations.load() - before;
  };
  EXPECT_EQ(allocations_for(5), allocations_for(60));
}

}  // namespace
}  // namespace tron::core
