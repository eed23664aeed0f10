// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// tron.experiments: the paper's trajectory tasks (experiments/*.hpp) as ready problems, with
// the task's initial controls as problem.u0 and its per-solver settings (EXPERIMENTS.md) as
// problem.solver_options, so tron.solve(tron.experiments.satellite()) runs the paper's setting.
#include <pybind11/stl.h>

#include "holders.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/tron_ilqr.hpp"

#include "experiments/diffdrive.hpp"
#include "experiments/needle.hpp"
#include "experiments/satellite.hpp"

namespace tron::python {

namespace {

template <typename Task>
std::shared_ptr<ProblemHolder> task_problem(const Task& task, const char* name) {
  auto holder = make_problem_holder(task.problem(), name);
  holder->u0 = task.initial_controls();
  holder->solver_options["tron"] = options_dict(task.tron_options());
  holder->solver_options["ilqr"] = options_dict(task.ilqr_options());
  return holder;
}

}  // namespace

void bind_experiments(py::module_& m) {
  auto e = m.def_submodule("_experiments", "The paper's trajectory tasks as ready problems.");
  e.def("satellite", [](int horizon, int iterations) {
         experiments::SatelliteTask task;
         task.horizon = horizon;
         task.iterations = iterations;
         auto holder = task_problem(task, "satellite");
         holder->solver_options["admm"] = options_dict(task.admm_options());
         return holder;
       }, py::arg("horizon") = experiments::SatelliteTask{}.horizon,
       py::arg("iterations") = experiments::SatelliteTask{}.iterations,
       "Satellite rendezvous (EXPERIMENTS.md section 4): Clohessy-Wiltshire, T = 100, "
       "1/2|u|^2 + 100|u|_1, convex. u0 = (1, 1, 1); TRON: eta 100, times 0.35 per dual update "
       "down to 1e-4, inner tolerance 30 times 0.6 per update, stop at the certified gap 1e-6 "
       "(the paper's fixed eta 0.1 is the tron_paper run), duals 0.5.");
  e.def("needle", [](int horizon, int iterations) {
         experiments::NeedleTask task;
         task.horizon = horizon;
         task.iterations = iterations;
         auto holder = task_problem(task, "needle");
         holder->solver_options["admm"] = options_dict(task.admm_options());
         return holder;
       }, py::arg("horizon") = experiments::NeedleTask{}.horizon,
       py::arg("iterations") = experiments::NeedleTask{}.iterations,
       "Steerable needle on SE(3) (EXPERIMENTS.md section 3): T = 100, 10|w_t| on the spin rate.");
  e.def("diffdrive", [](int horizon, int iterations) {
         experiments::DiffDriveTask task;
         task.horizon = horizon;
         task.iterations = iterations;
         return task_problem(task, "diffdrive");
       }, py::arg("horizon") = experiments::DiffDriveTask{}.horizon,
       py::arg("iterations") = experiments::DiffDriveTask{}.iterations,
       "Differential drive among 11 obstacles and 4 walls (EXPERIMENTS.md section 2): T = 150, "
       "hinge costs on signed distances.");
}

}  // namespace tron::python
