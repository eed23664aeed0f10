// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The ocp hot paths (step, linearize, cost values and derivatives, piece values and Jacobians,
// rollout and objective) allocate nothing: checked with a counting malloc.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>

#include "alloc_counter.hpp"
#include "models.hpp"
#include "tron/ocp/autodiff.hpp"
#include "tron/ocp/integrators.hpp"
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

TEST(NoAllocation, AutoDiffHotPaths) {
  if (!allocation_counting_available()) GTEST_SKIP() << "not available under sanitizers";
  const auto rk4 = make_continuous_dynamics<3, 2>(test_models::UnicycleOde(), 0.1);
  const auto rk3 = make_continuous_dynamics<2, 1>(test_models::PendulumOde(), 0.1,
                                                  Integrator::kRk3);
  const AutoDiffDynamics<test_models::WildMap, 3, 2> wild;  // exp, log, sqrt, atan2, tanh
  const AutoDiffSmoothCost<test_models::WildCost, 3, 2> cost;
  const AutoDiffSmoothCost<test_models::TerminalCost, 3, 0> terminal;
  const AutoDiffMaxTerm<test_models::ThreePieces, 3, 2, 3> pieces;
  const AutoDiffMaxTerm<test_models::DiscObstacle, 3, 0, 2> hinge_term;
  const AutoDiffDynamics<test_models::NeedleStep, 6, 3> needle;  // so3_exp, so3_log, V
  const Eigen::VectorXd x6 = (Eigen::VectorXd(6) << 0.1, 0.2, -0.3, 0.0, 0.0, 0.0).finished();
  const Eigen::VectorXd x6b = (Eigen::VectorXd(6) << 0.1, 0.2, -0.3, 2.5, 0.4, -1.0).finished();
  const Eigen::VectorXd u3 = Eigen::Vector3d(0.9, 0.5, 1.0);
  Eigen::VectorXd next6(6);
  Eigen::MatrixXd fx6(6, 6), fu6(6, 3);
  const Eigen::VectorXd x = Eigen::Vector3d(0.1, -0.3, 0.5), u = Eigen::Vector2d(0.7, -0.2);
  const Eigen::VectorXd x2 = Eigen::Vector2d(0.4, 0.1), u1 = Eigen::VectorXd::Constant(1, 0.3);
  const Eigen::VectorXd w3 = Eigen::Vector3d(0.2, 0.3, 0.5), w2 = Eigen::Vector2d(0.4, 0.6);
  const Eigen::VectorXd none;
  Eigen::VectorXd next(3), next2(2), lx(3), lu(2), g3(3), g2(2), lu0;
  Eigen::MatrixXd fx(3, 3), fu(3, 2), fx2(2, 2), fu2(2, 1), lxx(3, 3), lux(2, 3), luu(2, 2);
  Eigen::MatrixXd gx3(3, 3), gu3(2, 3), gx2(3, 2), gu2(2, 2), lux0(0, 3), luu0(0, 0);
  lx.setZero();
  lu.setZero();
  lxx.setZero();
  lux.setZero();
  luu.setZero();
  rk4->linearize(0, x, u, next, fx, fu);  // warm-up

  start_counting_allocations();
  double sink = 0.0;
  for (int t = 0; t < 5; ++t) {
    rk4->step(t, x, u, next);
    rk4->linearize(t, x, u, next, fx, fu);
    rk3->linearize(t, x2, u1, next2, fx2, fu2);
    wild.step(t, x, u, next);
    wild.linearize(t, x, u, next, fx, fu);
    sink += cost.value(t, x, u) + cost.add_derivatives(t, x, u, lx, lu, lxx, lux, luu);
    sink += terminal.value(t, x, none);
    sink += terminal.add_derivatives(t, x, none, lx, lu0, lxx, lux0, luu0);
    pieces.values(t, x, u, g3);
    pieces.jacobians(t, x, u, g3, gx3, gu3);
    pieces.add_weighted_hessians(t, x, u, w3, lxx, lux, luu);
    hinge_term.jacobians(t, x, u, g2, gx2, gu2);
    hinge_term.add_weighted_hessians(t, x, u, w2, lxx, lux, luu);
    needle.linearize(t, x6, u3, next6, fx6, fu6);
    needle.linearize(t, x6b, u3, next6, fx6, fu6);
    sink += fx6.sum();
    sink += g3.sum() + g2.sum() + next.sum() + fx.sum() + fx2.sum();
  }
  const long allocations = stop_counting_allocations();
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace tron::ocp
