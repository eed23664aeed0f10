// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// One benchmark per trajectory task: TRON with the task's full iteration count from its own
// initial controls (solve() only; the solver is built once, as a user re-solving would), and the
// baselines for comparison. Targets on one core: diff drive < 20 ms, needle < 10 ms, satellite
// < 5 ms (docs/benchmarks.md).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "experiments/diffdrive.hpp"
#include "experiments/needle.hpp"
#include "experiments/satellite.hpp"
#include "tron/solvers/admm.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace {

using namespace tron;

// benchmark::DoNotOptimize(double&) of this Google Benchmark (1.7.1, GCC) takes a "+m,r"
// operand and writes garbage back into a double lvalue (a stack address, 6.95e-310, or 0 was
// read back as the objective); the const overload is an input operand only.
void keep(const double& value) { benchmark::DoNotOptimize(value); }

// The reported objective must be the returned controls' (recomputed by an independent
// rollout); a mismatch fails the benchmark instead of printing a wrong label.
bool consistent(const ocp::Problem& problem, const solvers::TrajectoryResult& r,
                benchmark::State& state) {
  const double recomputed = problem.objective(r.u);
  if (std::abs(recomputed - r.objective) <= 1e-9 * std::max(1.0, std::abs(recomputed))) {
    return true;
  }
  char text[128];
  std::snprintf(text, sizeof(text), "reported objective %.10g != recomputed %.10g", r.objective,
                recomputed);
  state.SkipWithError(text);
  return false;
}

// TRON on `task` with its own settings, the solver built once outside the timed loop.
template <class Task>
void run_tron(benchmark::State& state, const Task& task) {
  const ocp::Problem problem = task.problem();
  solvers::TronIlqr solver(problem, task.tron_options());
  const ocp::ControlTrajectory u0 = task.initial_controls();
  solvers::TrajectoryResult r;
  for (auto _ : state) {
    solver.solve(u0, r);
    keep(r.objective);
  }
  if (!consistent(problem, r, state)) return;
  char label[128];
  std::snprintf(label, sizeof(label), "objective %.8g, %d outer / %d inner, %s", r.objective,
                r.iterations, r.inner_iterations, std::string(core::to_string(r.status)).c_str());
  state.SetLabel(label);
}

template <class Task>
void tron_task(benchmark::State& state) {
  run_tron(state, Task());
}

// A baseline solver built once from `options`, solving from the task's initial controls.
template <class Solver, class Options>
void run_baseline(benchmark::State& state, const ocp::Problem& problem, const Options& options,
                  const ocp::ControlTrajectory& u0) {
  Solver solver(problem, options);
  double objective = 0.0;
  for (auto _ : state) {
    objective = solver.solve(u0).objective;
    keep(objective);
  }
  char label[64];
  std::snprintf(label, sizeof(label), "objective %.8g", objective);
  state.SetLabel(label);
}

template <class Task>
void ilqr_task(benchmark::State& state) {
  const Task task;
  run_baseline<solvers::Ilqr>(state, task.problem(), task.ilqr_options(), task.initial_controls());
}

template <class Task>
void admm_task(benchmark::State& state) {
  const Task task;
  run_baseline<solvers::Admm>(state, task.problem(), task.admm_options(), task.initial_controls());
}

// The needle with autodiff Jacobians of NeedleModel instead of NeedleDynamics' closed forms.
void needle_tron_autodiff(benchmark::State& state) {
  experiments::NeedleTask task;
  task.analytic_jacobians = false;
  run_tron(state, task);
}

// One linearisation of the needle's dynamics per step along the initial rollout (100 steps
// per benchmark iteration): argument 1 = analytic (NeedleDynamics), 0 = autodiff.
void needle_linearize(benchmark::State& state) {
  experiments::NeedleTask task;
  task.analytic_jacobians = state.range(0) != 0;
  const ocp::Problem problem = task.problem();
  ocp::ControlTrajectory u = task.initial_controls();
  for (int t = 0; t < task.horizon; ++t) {  // some spin and curvature: every branch is general
    u(1, t) = 0.5 * std::sin(0.1 * t);
    u(2, t) = 0.8;
  }
  ocp::StateTrajectory x;
  problem.rollout(u, x);
  Eigen::VectorXd next(6);
  Eigen::MatrixXd fx(6, 6), fu(6, 3);
  const ocp::Dynamics& dynamics = problem.dynamics();
  for (auto _ : state) {
    for (int t = 0; t < task.horizon; ++t) {
      dynamics.linearize(t, x.col(t), u.col(t), next, fx, fu);
      benchmark::DoNotOptimize(fx.data());
      benchmark::DoNotOptimize(fu.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * task.horizon);
}

// sum_i lambda_i d2F_i (what DDP adds) per step along the same trajectory as needle_linearize,
// lambda = ones (100 steps per benchmark iteration): argument 1 = the closed form
// (NeedleModel::add_second_order_analytic, what NeedleDynamics gives DDP), 0 = the autodiff
// reference (NeedleModel::add_second_order).
void needle_second_order(benchmark::State& state) {
  const bool analytic = state.range(0) != 0;
  const experiments::NeedleTask task;
  const ocp::Problem problem = task.problem();
  ocp::ControlTrajectory u = task.initial_controls();
  for (int t = 0; t < task.horizon; ++t) {
    u(1, t) = 0.5 * std::sin(0.1 * t);
    u(2, t) = 0.8;
  }
  ocp::StateTrajectory x;
  problem.rollout(u, x);
  const experiments::NeedleModel model{task.dt};
  const Eigen::Matrix<double, 6, 1> lambda = Eigen::Matrix<double, 6, 1>::Ones();
  Eigen::Matrix<double, 6, 6> hxx;
  Eigen::Matrix<double, 3, 6> hux;
  Eigen::Matrix3d huu;
  for (auto _ : state) {
    hxx.setZero();
    hux.setZero();
    huu.setZero();
    for (int t = 0; t < task.horizon; ++t) {
      if (analytic) {
        model.add_second_order_analytic(x.col(t), u.col(t), lambda, hxx, hux, huu);
      } else {
        model.add_second_order(x.col(t), u.col(t), lambda, hxx, hux, huu);
      }
    }
    benchmark::DoNotOptimize(hxx.data());
    benchmark::DoNotOptimize(hux.data());
    benchmark::DoNotOptimize(huu.data());
  }
  state.SetItemsProcessed(state.iterations() * task.horizon);
}

using experiments::DiffDriveTask;
using experiments::NeedleTask;
using experiments::SatelliteTask;

BENCHMARK_TEMPLATE(tron_task, DiffDriveTask)->Name("Experiments/DiffDrive/tron")->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(tron_task, NeedleTask)->Name("Experiments/Needle/tron")->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(tron_task, SatelliteTask)->Name("Experiments/Satellite/tron")->Unit(benchmark::kMillisecond);
BENCHMARK(needle_tron_autodiff)->Name("Experiments/Needle/tron_autodiff")->Unit(benchmark::kMillisecond);
BENCHMARK(needle_linearize)->Name("Experiments/Needle/linearize")->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);
BENCHMARK(needle_second_order)->Name("Experiments/Needle/second_order")->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(ilqr_task, DiffDriveTask)->Name("Experiments/DiffDrive/ilqr")->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(ilqr_task, NeedleTask)->Name("Experiments/Needle/ilqr")->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(ilqr_task, SatelliteTask)->Name("Experiments/Satellite/ilqr")->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(admm_task, NeedleTask)->Name("Experiments/Needle/admm")->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(admm_task, SatelliteTask)->Name("Experiments/Satellite/admm")->Unit(benchmark::kMillisecond);

}  // namespace
