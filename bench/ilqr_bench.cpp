// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// iLQR and TRON-iLQR on the paper's satellite task (6 states, 3 controls, T = 100, L1 controls):
// one iLQR iteration on the smoothed objective, the certificate pass, and full TRON solves.
// Results and the machine are recorded in docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <cmath>

#include "experiments/diffdrive.hpp"
#include "experiments/needle.hpp"
#include "tests/solvers/satellite_problem.hpp"
#include "tron/ocp/dual_weights.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/lq_certificate.hpp"
#include "tron/solvers/smoothed_objective.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace {

using tron::solvers::test::satellite_problem;

// One minimize() call limited to one iteration, from the same controls each time: rollout,
// derivatives + adjoint gradient, backward pass, line search (one trial here), and the
// derivatives at the accepted point. So it is one iLQR iteration plus one derivative pass.
void BM_IlqrIteration_Satellite(benchmark::State& state) {
  const tron::ocp::Problem problem = satellite_problem();
  tron::ocp::DualWeights duals(problem);
  tron::solvers::SmoothedObjective smoothed(problem, duals, 0.1);
  tron::solvers::Ilqr ilqr(problem, smoothed);
  const Eigen::MatrixXd u_start = Eigen::MatrixXd::Constant(3, 100, 0.01);
  Eigen::MatrixXd u = u_start, x(6, 101);
  double gradient = 0.0;
  tron::core::Status status;
  for (auto _ : state) {
    u = u_start;
    benchmark::DoNotOptimize(ilqr.minimize(u, x, 0.0, 1, &gradient, &status));
  }
  const double calls = static_cast<double>(state.iterations());
  const tron::solvers::TimeBreakdown& times = ilqr.counters().times;
  state.counters["line_search_steps_per_call"] =
      static_cast<double>(ilqr.counters().line_search_steps) / calls;
  // Where the time goes (wall clock of each phase, microseconds per call): the derivative
  // passes (with their adjoint gradients), the backward pass and the line search's rollouts.
  state.counters["derivatives_us"] = 1e6 * times.derivatives_s / calls;
  state.counters["backward_us"] = 1e6 * times.backward_pass_s / calls;
  state.counters["line_search_us"] = 1e6 * times.line_search_s / calls;
}
BENCHMARK(BM_IlqrIteration_Satellite)->Unit(benchmark::kMicrosecond);

// The same for a task of experiments/: TRON's first inner iteration from the task's initial
// controls, duals and eta (smoothed objective; nonlinear dynamics, so the dynamics Jacobians are
// recomputed in every derivative pass).
template <class Task>
void ilqr_iteration_task(benchmark::State& state) {
  const Task task;
  const tron::ocp::Problem problem = task.problem();
  const tron::solvers::TronIlqrOptions options = task.tron_options();
  tron::ocp::DualWeights duals(problem);
  duals.set_all(options.initial_theta);
  tron::solvers::SmoothedObjective smoothed(problem, duals, options.schedule.eta_initial);
  tron::solvers::Ilqr ilqr(problem, smoothed, options.inner);
  const Eigen::MatrixXd u_start = task.initial_controls();
  Eigen::MatrixXd u = u_start, x;
  double gradient = 0.0;
  tron::core::Status status;
  for (auto _ : state) {
    u = u_start;
    ilqr.reset_regularization();
    benchmark::DoNotOptimize(ilqr.minimize(u, x, 0.0, 1, &gradient, &status));
  }
  state.counters["line_search_steps_per_call"] =
      static_cast<double>(ilqr.counters().line_search_steps) /
      static_cast<double>(state.iterations());
}
BENCHMARK_TEMPLATE(ilqr_iteration_task, tron::experiments::DiffDriveTask)
    ->Name("BM_IlqrIteration_DiffDrive")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(ilqr_iteration_task, tron::experiments::NeedleTask)
    ->Name("BM_IlqrIteration_Needle")
    ->Unit(benchmark::kMicrosecond);

// The certificate: derivatives of the Lagrangian, adjoint gradient, exact Riccati pass and the
// rollout of its minimiser.
void BM_Certificate_Satellite(benchmark::State& state) {
  const tron::ocp::Problem problem = satellite_problem();
  tron::ocp::DualWeights duals(problem);
  tron::solvers::LqCertificate certificate(problem);
  const Eigen::MatrixXd u = Eigen::MatrixXd::Constant(3, 100, 0.01);
  Eigen::MatrixXd x;
  problem.rollout(u, x);
  for (auto _ : state) benchmark::DoNotOptimize(certificate.evaluate(duals, x, u, true));
}
BENCHMARK(BM_Certificate_Satellite)->Unit(benchmark::kMicrosecond);

void run_tron(benchmark::State& state, const tron::solvers::TronIlqrOptions& options) {
  const tron::ocp::Problem problem = satellite_problem();
  tron::solvers::TronIlqr tron(problem, options);
  const Eigen::MatrixXd u0 = Eigen::MatrixXd::Ones(3, 100);
  tron::solvers::TrajectoryResult result;
  for (auto _ : state) tron.solve(u0, result);
  state.counters["objective"] = result.objective;
  state.counters["gap"] = result.gap;
  state.counters["outer"] = result.iterations;
  state.counters["inner"] = result.inner_iterations;
  state.counters["zeros_1e-8"] = static_cast<double>((result.u.array().abs() < 1e-8).count());
}

// TRON with its default options (eta 1, halved each outer iteration, floor 1e-6).
void BM_TronSatellite_Defaults(benchmark::State& state) { run_tron(state, {}); }
BENCHMARK(BM_TronSatellite_Defaults)->Unit(benchmark::kMillisecond);

// The paper's settings: eta = 0.1 fixed, duals 0.5, 300 outer iterations.
void BM_TronSatellite_PaperSettings(benchmark::State& state) {
  tron::solvers::TronIlqrOptions options;
  options.schedule.eta_initial = 0.1;
  options.schedule.eta_decrease = 1.0;
  options.initial_theta = Eigen::Vector2d(0.5, 0.5);
  run_tron(state, options);
}
BENCHMARK(BM_TronSatellite_PaperSettings)->Unit(benchmark::kMillisecond);

// eta starting at the paper's 0.1, then halved (floor 1e-6), duals 0.5.
void BM_TronSatellite_Eta01Halved(benchmark::State& state) {
  tron::solvers::TronIlqrOptions options;
  options.schedule.eta_initial = 0.1;
  options.initial_theta = Eigen::Vector2d(0.5, 0.5);
  run_tron(state, options);
}
BENCHMARK(BM_TronSatellite_Eta01Halved)->Unit(benchmark::kMillisecond);

// The baseline: iLQR on the non-smooth objective (active pieces), 300 iterations at most.
void BM_IlqrBaseline_Satellite(benchmark::State& state) {
  const tron::ocp::Problem problem = satellite_problem();
  tron::solvers::IlqrOptions options;
  options.max_iterations = 300;
  tron::solvers::Ilqr ilqr(problem, options);
  const Eigen::MatrixXd u0 = Eigen::MatrixXd::Ones(3, 100);
  tron::solvers::TrajectoryResult result;
  for (auto _ : state) ilqr.solve(u0, result);
  state.counters["objective"] = result.objective;
  state.counters["iterations"] = result.iterations;
}
BENCHMARK(BM_IlqrBaseline_Satellite)->Unit(benchmark::kMillisecond);

}  // namespace
