// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Cost of the ocp layer's per-step calls: dynamics linearisation by automatic differentiation
// through RK4, cost derivatives, piece Jacobians, and the true objective of a rollout.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "experiments/diffdrive.hpp"
#include "tests/ocp/models.hpp"
#include "tests/solvers/satellite_problem.hpp"
#include "tron/ocp/autodiff.hpp"
#include "tron/ocp/integrators.hpp"
#include "tron/ocp/linear_dynamics.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/ocp/quadratic_cost.hpp"
#include "tron/ocp/so3.hpp"

namespace {

using namespace tron::ocp;
// The models of the ocp tests and the experiments, timed here as they are used there.
using Unicycle = test_models::UnicycleOde;
using DiffDrive = tron::experiments::DiffDriveKinematics;
using test_models::NeedleStep;

template <class Model>
void linearize_benchmark(benchmark::State& state, Integrator integrator) {
  const std::unique_ptr<Dynamics> dynamics = make_continuous_dynamics<3, 2>(Model(), 0.1, integrator);
  Eigen::VectorXd x(3), u(2), next(3);
  x << 0.1, -0.2, 0.3;
  u << 1.0, 0.5;
  Eigen::MatrixXd fx(3, 3), fu(3, 2);
  for (auto _ : state) {
    dynamics->linearize(0, x, u, next, fx, fu);
    benchmark::DoNotOptimize(fx.data());
    benchmark::DoNotOptimize(fu.data());
    benchmark::ClobberMemory();
  }
}

void BM_UnicycleRk4Linearize(benchmark::State& state) {
  linearize_benchmark<Unicycle>(state, Integrator::kRk4);
}
BENCHMARK(BM_UnicycleRk4Linearize);

void BM_UnicycleEulerLinearize(benchmark::State& state) {
  linearize_benchmark<Unicycle>(state, Integrator::kEuler);
}
BENCHMARK(BM_UnicycleEulerLinearize);

void BM_DiffDriveRk4Linearize(benchmark::State& state) {
  linearize_benchmark<DiffDrive>(state, Integrator::kRk4);
}
BENCHMARK(BM_DiffDriveRk4Linearize);

void BM_UnicycleRk4Step(benchmark::State& state) {
  const std::unique_ptr<Dynamics> dynamics = make_continuous_dynamics<3, 2>(Unicycle(), 0.1);
  Eigen::VectorXd x(3), u(2), next(3);
  x << 0.1, -0.2, 0.3;
  u << 1.0, 0.5;
  for (auto _ : state) {
    dynamics->step(0, x, u, next);
    benchmark::DoNotOptimize(next.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_UnicycleRk4Step);

void BM_ObstacleHingeJacobians(benchmark::State& state) {
  const AutoDiffMaxTerm<test_models::DiscObstacle, 3, 0, 2> term;
  Eigen::VectorXd x(3), u(2), g(2);
  x << 0.1, -0.2, 0.3;
  u << 1.0, 0.5;
  Eigen::MatrixXd gx(3, 2), gu(2, 2);
  for (auto _ : state) {
    term.jacobians(0, x, u, g, gx, gu);
    benchmark::DoNotOptimize(gx.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ObstacleHingeJacobians);

void BM_ObstacleHingeWeightedHessian(benchmark::State& state) {
  const AutoDiffMaxTerm<test_models::DiscObstacle, 3, 0, 2> term;
  Eigen::VectorXd x(3), u(2), w(2);
  x << 0.1, -0.2, 0.3;
  u << 1.0, 0.5;
  w << 0.3, 0.7;
  Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(3, 3), lux = Eigen::MatrixXd::Zero(2, 3);
  Eigen::MatrixXd luu = Eigen::MatrixXd::Zero(2, 2);
  for (auto _ : state) {
    term.add_weighted_hessians(0, x, u, w, lxx, lux, luu);
    benchmark::DoNotOptimize(lxx.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ObstacleHingeWeightedHessian);

struct TrackingCost {
  template <class S>
  S operator()(const Eigen::Matrix<S, 3, 1>& x, const Eigen::Matrix<S, 2, 1>& u) const {
    return 0.6 * (u[0] - 2.5) * (u[0] - 2.5) + 0.6 * (u[1] - 2.5) * (u[1] - 2.5) +
           0.1 * x.squaredNorm();
  }
};

void BM_AutoDiffCostDerivatives(benchmark::State& state) {
  const AutoDiffSmoothCost<TrackingCost, 3, 2> cost;
  Eigen::VectorXd x(3), u(2), lx(3), lu(2);
  x << 0.1, -0.2, 0.3;
  u << 1.0, 0.5;
  Eigen::MatrixXd lxx(3, 3), lux(2, 3), luu(2, 2);
  for (auto _ : state) {
    lx.setZero();
    lu.setZero();
    lxx.setZero();
    lux.setZero();
    luu.setZero();
    benchmark::DoNotOptimize(cost.add_derivatives(0, x, u, lx, lu, lxx, lux, luu));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_AutoDiffCostDerivatives);

void BM_QuadraticCostDerivatives6x3(benchmark::State& state) {
  QuadraticCost cost(Eigen::MatrixXd::Identity(6, 6), Eigen::MatrixXd::Identity(3, 3));
  cost.set_state_reference(Eigen::VectorXd::Ones(6));
  Eigen::VectorXd x = Eigen::VectorXd::Constant(6, 0.3), u = Eigen::VectorXd::Constant(3, 0.1);
  Eigen::VectorXd lx(6), lu(3);
  Eigen::MatrixXd lxx(6, 6), lux(3, 6), luu(3, 3);
  for (auto _ : state) {
    lx.setZero();
    lu.setZero();
    lxx.setZero();
    lux.setZero();
    luu.setZero();
    benchmark::DoNotOptimize(cost.add_derivatives(0, x, u, lx, lu, lxx, lux, luu));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_QuadraticCostDerivatives6x3);

void BM_LinearDynamicsLinearize6x3(benchmark::State& state) {
  LinearDynamics dynamics(Eigen::MatrixXd::Identity(6, 6), Eigen::MatrixXd::Ones(6, 3));
  Eigen::VectorXd x = Eigen::VectorXd::Constant(6, 0.3), u = Eigen::VectorXd::Constant(3, 0.1);
  Eigen::VectorXd next(6);
  Eigen::MatrixXd fx(6, 6), fu(6, 3);
  for (auto _ : state) {
    dynamics.linearize(0, x, u, next, fx, fu);
    benchmark::DoNotOptimize(fx.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_LinearDynamicsLinearize6x3);

// The steerable needle's exact SE(3) step (tests/ocp/models.hpp), state (p, r), control
// (v, w, k).
void BM_NeedleSe3Linearize(benchmark::State& state) {
  const AutoDiffDynamics<NeedleStep, 6, 3> dynamics;
  Eigen::VectorXd x(6), u(3), next(6);
  x << 0.1, -0.2, -2.5, 0.3, -0.1, 0.2;
  u << 0.9, 0.3, 1.0;
  Eigen::MatrixXd fx(6, 6), fu(6, 3);
  for (auto _ : state) {
    dynamics.linearize(0, x, u, next, fx, fu);
    benchmark::DoNotOptimize(fx.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_NeedleSe3Linearize);

// True objective of the satellite task (T = 100, 6 states, 3 controls, L1 controls; rollout
// included).
void BM_ObjectiveSatelliteShape(benchmark::State& state) {
  const Problem problem = tron::solvers::test::satellite_problem();
  const Eigen::MatrixXd u = Eigen::MatrixXd::Constant(3, 100, 0.01);
  for (auto _ : state) benchmark::DoNotOptimize(problem.objective(u));
}
BENCHMARK(BM_ObjectiveSatelliteShape);

}  // namespace
