// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The smoothing kernel's cost per call: smoothed value with weights, value only, dual update
// and the curvature term, for K pieces (and n variables for the curvature).
#include <benchmark/benchmark.h>

#include <cmath>

#include "tron/core/smoothing.hpp"

namespace {

Eigen::VectorXd pieces(int k) {
  Eigen::VectorXd g(k);
  for (int j = 0; j < k; ++j) g[j] = std::sin(1.0 + j) * 0.3;
  return g;
}

void BM_SmoothMax(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  const Eigen::VectorXd g = pieces(k);
  const Eigen::VectorXd log_theta = Eigen::VectorXd::Constant(k, -std::log(double(k)));
  Eigen::VectorXd lambda(k);
  for (auto _ : state) {
    benchmark::DoNotOptimize(tron::core::smooth_max(g, log_theta, 1e-3, lambda));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_SmoothMax)->Arg(2)->Arg(3)->Arg(16);

void BM_SmoothMaxValue(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  const Eigen::VectorXd g = pieces(k);
  const Eigen::VectorXd log_theta = Eigen::VectorXd::Constant(k, -std::log(double(k)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(tron::core::smooth_max_value(g, log_theta, 1e-3));
  }
}
BENCHMARK(BM_SmoothMaxValue)->Arg(2)->Arg(16);

void BM_DualUpdate(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  const Eigen::VectorXd g = pieces(k) * 1e-6;  // small, so repeated updates stay moderate
  Eigen::VectorXd log_theta = Eigen::VectorXd::Constant(k, -std::log(double(k)));
  for (auto _ : state) {
    tron::core::dual_update(g, 1e-3, log_theta);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_DualUpdate)->Arg(2)->Arg(16);

void BM_SmoothingCurvature(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int k = 2;
  Eigen::MatrixXd G(n, k);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) G(i, j) = std::cos(i + 3.0 * j);
  const Eigen::VectorXd lambda = Eigen::Vector2d(0.3, 0.7);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n), scratch(n, k);
  for (auto _ : state) {
    tron::core::add_smoothing_curvature(lambda, G, 1e-3, H, scratch);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_SmoothingCurvature)->Arg(2)->Arg(6)->Arg(50);

}  // namespace
