// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The paper's lasso (EXPERIMENTS.md section 1): the full 100-iteration TRON solve (target
// < 0.5 ms on one core), the two baselines, one smoothed evaluation, and TRON on a random
// 200 x 50 lasso.
#include <benchmark/benchmark.h>

#include <random>

#include "experiments/lasso.hpp"
#include "tron/core/tron.hpp"

namespace {

using namespace tron;

const core::StructuredObjective& paper_lasso() {
  static const core::StructuredObjective F = experiments::make_lasso_objective(
      experiments::read_lasso_csv(experiments::default_lasso_data_path()), 0.05);
  return F;
}

void BM_LassoSolve(benchmark::State& state, const char* solver) {
  const core::StructuredObjective& F = paper_lasso();
  for (auto _ : state) {
    const core::SolveResult r = experiments::solve_lasso(F, solver, experiments::LassoSettings{});
    benchmark::DoNotOptimize(r.objective);
  }
}
BENCHMARK_CAPTURE(BM_LassoSolve, tron, "tron")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LassoSolve, newton, "newton")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LassoSolve, subgradient, "subgradient")->Unit(benchmark::kMicrosecond);

// The solve alone: the solver object (workspace) is built once, as a user re-solving would.
void BM_LassoTronSolveReusedSolver(benchmark::State& state) {
  const core::StructuredObjective& F = paper_lasso();
  core::TronOptions o;
  o.max_iterations = 100;
  o.schedule.eta_decrease = 0.9;
  o.initial_theta = Eigen::Vector2d(0.5, 0.5);
  o.stationarity_tolerance = 0.0;
  core::Tron tron(F, o);
  const Eigen::VectorXd w0 = Eigen::VectorXd::Constant(2, 0.01);
  for (auto _ : state) benchmark::DoNotOptimize(tron.solve(w0).objective);
}
BENCHMARK(BM_LassoTronSolveReusedSolver)->Unit(benchmark::kMicrosecond);

void BM_LassoSmoothedEvaluation(benchmark::State& state) {
  const core::StructuredObjective& F = paper_lasso();
  core::SmoothedObjective L(F);
  const Eigen::VectorXd log_theta = Eigen::VectorXd::Constant(4, std::log(0.5));
  L.set_duals(1e-2, log_theta);
  const Eigen::VectorXd w = Eigen::Vector2d(-5e-4, 1e-6);
  Eigen::VectorXd g(2);
  Eigen::MatrixXd H(2, 2);
  for (auto _ : state) benchmark::DoNotOptimize(L.evaluate(w, &g, &H));
}
BENCHMARK(BM_LassoSmoothedEvaluation);

void BM_RandomLassoTron200x50(benchmark::State& state) {
  std::mt19937 rng(1);
  std::normal_distribution<double> normal(0.0, 1.0);
  experiments::LassoData data;
  data.X.resize(200, 50);
  data.y.resize(200);
  for (int i = 0; i < 200; ++i) {
    for (int j = 0; j < 50; ++j) data.X(i, j) = normal(rng);
    data.y[i] = normal(rng);
  }
  const core::StructuredObjective F = experiments::make_lasso_objective(data, 0.1);
  core::TronOptions o;
  o.max_iterations = 100;
  core::Tron tron(F, o);
  const Eigen::VectorXd w0 = Eigen::VectorXd::Constant(50, 0.01);
  for (auto _ : state) benchmark::DoNotOptimize(tron.solve(w0).objective);
}
BENCHMARK(BM_RandomLassoTron200x50)->Unit(benchmark::kMillisecond);

}  // namespace
