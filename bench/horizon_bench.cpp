// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Cost against the horizon on the satellite task (6 states, 3 controls, L1 on the controls,
// Clohessy-Wiltshire by RK4, experiments/satellite.hpp): TRON-iLQR and iLQR do a fixed amount
// of work per solve (a fixed number of outer and inner iterations, stopping rules off), so the
// time per step and iteration (counter `s_per_step_iter`) must stay flat from T = 100 to 10000
// if the cost grows linearly with the horizon. Results: docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include "experiments/satellite.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/trajectory_result.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace {

using tron::experiments::SatelliteTask;

SatelliteTask task_with_horizon(int horizon) {
  SatelliteTask task;
  task.horizon = horizon;  // dt stays 6000/99 s: a longer mission, not a finer grid
  return task;
}

// Per-step-and-iteration time: the counter is inverted seconds per (T x inner iterations).
void report(benchmark::State& state, int horizon, long long inner_iterations) {
  state.counters["T"] = horizon;
  state.counters["inner_per_solve"] =
      benchmark::Counter(static_cast<double>(inner_iterations), benchmark::Counter::kAvgIterations);
  state.counters["s_per_step_iter"] = benchmark::Counter(
      static_cast<double>(inner_iterations) * horizon,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// TRON-iLQR: 5 outer iterations (dual updates and certificates) of 3 inner iLQR iterations.
void BM_TronIlqrSatelliteHorizon(benchmark::State& state) {
  const int horizon = static_cast<int>(state.range(0));
  const SatelliteTask task = task_with_horizon(horizon);
  const tron::ocp::Problem problem = task.problem();
  tron::solvers::TronIlqrOptions options = task.tron_options();
  options.max_iterations = 5;
  options.max_inner_iterations = 3;
  options.gap_tolerance = 0.0;
  options.stationarity_tolerance = 0.0;
  options.schedule.inner_tolerance_initial = 0.0;
  options.schedule.inner_tolerance_min = 0.0;
  options.inner.relative_decrease_tolerance = 0.0;
  tron::solvers::TronIlqr solver(problem, options);
  const tron::ocp::ControlTrajectory u0 = task.initial_controls();
  long long inner = 0;
  for (auto _ : state) {
    const tron::solvers::TrajectoryResult r = solver.solve(u0);
    inner += r.inner_iterations;
    benchmark::DoNotOptimize(r.objective);
  }
  report(state, horizon, inner);
}
BENCHMARK(BM_TronIlqrSatelliteHorizon)
    ->Arg(100)->Arg(300)->Arg(1000)->Arg(3000)->Arg(10000)
    ->Unit(benchmark::kMillisecond);

// iLQR (active-piece baseline): 10 iterations.
void BM_IlqrSatelliteHorizon(benchmark::State& state) {
  const int horizon = static_cast<int>(state.range(0));
  const SatelliteTask task = task_with_horizon(horizon);
  const tron::ocp::Problem problem = task.problem();
  tron::solvers::IlqrOptions options = task.ilqr_options();
  options.max_iterations = 10;
  options.gradient_tolerance = 0.0;
  options.relative_decrease_tolerance = 0.0;
  tron::solvers::Ilqr solver(problem, options);
  const tron::ocp::ControlTrajectory u0 = task.initial_controls();
  long long inner = 0;
  for (auto _ : state) {
    const tron::solvers::TrajectoryResult r = solver.solve(u0);
    inner += r.inner_iterations;
    benchmark::DoNotOptimize(r.objective);
  }
  report(state, horizon, inner);
}
BENCHMARK(BM_IlqrSatelliteHorizon)
    ->Arg(100)->Arg(300)->Arg(1000)->Arg(3000)->Arg(10000)
    ->Unit(benchmark::kMillisecond);

}  // namespace
