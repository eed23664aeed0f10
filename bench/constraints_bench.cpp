// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Control bounds: the satellite with thrust limits |u_i| <= 5e-3 against the unlimited
// satellite, for TRON (certificate on, the task's settings), TRON without the certificate and
// iLQR on the smooth part only (l1_weight = 0: a box-constrained LQ problem). Target: the
// bounds cost less than 2x the unconstrained solve (docs/benchmarks.md, "Control bounds").
#include <benchmark/benchmark.h>

#include <cstdio>

#include "experiments/satellite_limited.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace {

using namespace tron;

ocp::Problem satellite(bool limited, double l1_weight) {
  experiments::SatelliteLimitedTask task;
  task.l1_weight = l1_weight;
  return limited ? task.problem() : static_cast<const experiments::SatelliteTask&>(task).problem();
}

void tron_satellite(benchmark::State& state) {
  const bool limited = state.range(0) != 0;
  const bool certify = state.range(1) != 0;
  const experiments::SatelliteLimitedTask task;
  const ocp::Problem problem = satellite(limited, task.l1_weight);
  solvers::TronIlqrOptions options = task.tron_options();
  options.certify = certify;
  solvers::TronIlqr solver(problem, options);
  const ocp::ControlTrajectory u0 = task.initial_controls();
  solvers::TrajectoryResult r;
  for (auto _ : state) {
    solver.solve(u0, r);
    benchmark::DoNotOptimize(r.objective);
  }
  char label[128];
  const double objective = problem.objective(r.u), gap = r.gap;
  std::snprintf(label, sizeof(label), "objective %.8g, %d outer / %d inner, gap %.2g", objective,
                r.iterations, r.inner_iterations, gap);
  state.SetLabel(label);
}

void ilqr_smooth_satellite(benchmark::State& state) {
  const bool limited = state.range(0) != 0;
  const experiments::SatelliteLimitedTask task;
  const ocp::Problem problem = satellite(limited, 0.0);
  solvers::IlqrOptions options = task.ilqr_options();
  options.verbosity = 0;
  solvers::Ilqr solver(problem, options);
  const ocp::ControlTrajectory u0 = task.initial_controls();
  solvers::TrajectoryResult r;
  for (auto _ : state) {
    solver.solve(u0, r);
    benchmark::DoNotOptimize(r.objective);
  }
  char label[128];
  const double objective = problem.objective(r.u);
  std::snprintf(label, sizeof(label), "objective %.8g, %d iterations", objective, r.iterations);
  state.SetLabel(label);
}

}  // namespace

BENCHMARK(tron_satellite)->Name("Constraints/Satellite/tron/free")->Args({0, 1})->Unit(benchmark::kMillisecond);
BENCHMARK(tron_satellite)->Name("Constraints/Satellite/tron/limited")->Args({1, 1})->Unit(benchmark::kMillisecond);
BENCHMARK(tron_satellite)->Name("Constraints/Satellite/tron_uncertified/free")->Args({0, 0})->Unit(benchmark::kMillisecond);
BENCHMARK(tron_satellite)->Name("Constraints/Satellite/tron_uncertified/limited")->Args({1, 0})->Unit(benchmark::kMillisecond);
BENCHMARK(ilqr_smooth_satellite)->Name("Constraints/SatelliteLq/ilqr/free")->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(ilqr_smooth_satellite)->Name("Constraints/SatelliteLq/ilqr/limited")->Arg(1)->Unit(benchmark::kMillisecond);
