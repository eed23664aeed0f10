// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The ocp hot paths (step, linearize, cost values and derivatives, piece values and Jacobians,
// rollout and objective) allocate nothing: checked with a counting malloc.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>

#include "alloc_counter.hpp"
#include "tron/ocp/linear_dynamics.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/ocp/quadratic_cost.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TRON_COUNT_ALLOCATIONS 0
#else
#define TRON_COUNT_ALLOCATIONS 1
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
inline void note_allocation() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

#if TRON_COUNT_ALLOCATIONS
// glibc exports its allocator under these names; the definitions below interpose malloc for
// the whole binary (operator new and Eigen's aligned_malloc both end in malloc).
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void __libc_free(void* pointer);

void* malloc(std::size_t size) {
  note_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  note_allocation();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  note_allocation();
  return __libc_realloc(pointer, size);
}
void free(void* pointer) { __libc_free(pointer); }
}
#endif

namespace tron::testing_support {

bool allocation_counting_available() { return TRON_COUNT_ALLOCATIONS != 0; }

void start_counting_allocations() {
  g_allocations.store(0);
  g_counting.store(true);
}

long stop_counting_allocations() {
  g_counting.store(false);
  return g_allocations.load();
}

}  // namespace tron::testing_support

namespace tron::ocp {
namespace {

using testing_support::allocation_counting_available;
using testing_support::start_counting_allocations;
using testing_support::stop_counting_allocations;

TEST(AllocationCounter, SeesAllocations) {
  if (!allocation_counting_available()) GTEST_SKIP() << "not available under sanitizers";
  start_counting_allocations();
  Eigen::VectorXd v(100);
  v.setZero();
  auto* p = new int(3);
  // Let the pointers escape, so the compiler cannot elide the allocations.
  asm volatile("" : : "g"(v.data()), "g"(p) : "memory");
  delete p;
  EXPECT_GE(stop_counting_allocations(), 2);
}

Problem make_linear_problem(int n, int m, int horizon) {
  std::srand(7);
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n) + 0.1 * Eigen::MatrixXd::Random(n, n);
  Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, m);
  Cost stage;
  auto quad = std::make_unique<QuadraticCost>(Eigen::MatrixXd::Identity(n, n),
                                              Eigen::MatrixXd::Identity(m, m));
  quad->set_state_reference(Eigen::MatrixXd::Random(n, horizon + 1))
      .set_cross(0.1 * Eigen::MatrixXd::Random(m, n))
      .set_linear(Eigen::VectorXd::Random(n), Eigen::VectorXd::Random(m));
  stage.set_smooth(std::move(quad));
  stage.add_max_terms(l1_controls(Eigen::VectorXd::Ones(m)));
  stage.add_max_term(hinge(Eigen::VectorXd::Ones(n), Eigen::VectorXd::Ones(m), -1.0));
  Cost terminal;
  terminal.set_smooth(std::make_unique<QuadraticCost>(Eigen::MatrixXd::Identity(n, n)));
  terminal.add_max_terms(l1_states(Eigen::VectorXd::Ones(n)));
  return Problem(horizon, Eigen::VectorXd::Random(n), std::make_unique<LinearDynamics>(A, B),
                 std::move(stage), std::move(terminal));
}

TEST(NoAllocation, LinearModelHotPaths) {
  if (!allocation_counting_available()) GTEST_SKIP() << "not available under sanitizers";
  const int n = 6, m = 3, horizon = 20;
  const Problem problem = make_linear_problem(n, m, horizon);
  const Eigen::MatrixXd u = Eigen::MatrixXd::Random(m, horizon);
  Eigen::MatrixXd x(n, horizon + 1);
  Eigen::VectorXd next(n), lx(n), lu(m), g(2), none;
  Eigen::MatrixXd fx(n, n), fu(n, m), lxx(n, n), lux(m, n), luu(m, m), gx(n, 2), gu(m, 2);
  Eigen::MatrixXd gu_terminal(0, 2);
  ASSERT_TRUE(problem.rollout(u, x));  // warm-up

  start_counting_allocations();
  double sink = 0.0;
  bool ok = problem.rollout(u, x);
  sink += problem.objective(x, u) + problem.objective(u);
  for (int t = 0; t < horizon; ++t) {
    problem.dynamics().step(t, x.col(t), u.col(t), next);
    problem.dynamics().linearize(t, x.col(t), u.col(t), next, fx, fu);
    const SmoothCost& smooth = *problem.stage_cost().smooth();
    sink += smooth.value(t, x.col(t), u.col(t));
    sink += smooth.add_derivatives(t, x.col(t), u.col(t), lx, lu, lxx, lux, luu);
    for (int i = 0; i < problem.stage_cost().num_max_terms(); ++i) {
      const MaxTerm& term = problem.stage_cost().max_term(i);
      term.values(t, x.col(t), u.col(t), g);
      term.jacobians(t, x.col(t), u.col(t), g, gx, gu);
      term.add_weighted_hessians(t, x.col(t), u.col(t), g, lxx, lux, luu);
      sink += g.sum();
    }
  }
  for (int i = 0; i < problem.terminal_cost().num_max_terms(); ++i) {
    problem.terminal_cost().max_term(i).jacobians(horizon, x.col(horizon), none, g, gx,
                                                  gu_terminal);
  }
  sink += problem.terminal_cost().smooth()->value(horizon, x.col(horizon), none);
  const long allocations = stop_counting_allocations();
  EXPECT_TRUE(ok);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace tron::ocp
