// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// tron.run(experiment, ...): runs the paper's experiments through the registry behind
// `tron run` (experiments/registry.hpp), writing the same files, and returns the summary rows.
#include <pybind11/stl.h>

#include <cmath>
#include <stdexcept>

#include "holders.hpp"
#include "python_stream.hpp"

#include "experiments/registry.hpp"

namespace tron::python {

namespace {

py::dict row_to_dict(const experiments::SummaryRow& row) {
  py::dict d;
  d["task"] = row.task;
  d["solver"] = row.solver;
  d["status"] = row.status;
  d["objective"] = row.objective;
  d["time_s"] = row.time_s;
  d["outer_iterations"] = row.outer_iterations;
  d["inner_iterations"] = row.inner_iterations;
  if (row.sparsity) {
    py::dict s;
    s["below_1e-8"] = row.sparsity->below_1e8;
    s["below_1e-6"] = row.sparsity->below_1e6;
    s["below_1e-4"] = row.sparsity->below_1e4;
    s["total"] = row.sparsity->total;
    d["sparsity"] = s;
  } else {
    d["sparsity"] = py::none();
  }
  d["min_clearance"] = row.min_clearance;
  d["goal_distance"] = row.goal_distance;
  return d;
}

py::list run(const std::string& experiment, std::vector<std::string> solvers, const std::string& out,
             bool quick, const std::string& data, bool figures, py::handle progress, py::handle log) {
  std::vector<const experiments::Experiment*> selected;
  try {
    selected = experiments::select_experiments(experiment, solvers);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string("tron.run: ") + e.what());
  }
  LogSink progress_sink, log_sink;
  progress_sink.set(progress, "progress");
  log_sink.set(log, "log");
  experiments::RunOptions options;
  options.out_dir = out;
  options.solvers = std::move(solvers);
  options.quick = quick;
  options.data_path = data;
  options.figures = figures;
  options.progress = progress_sink.stream.get();
  options.log = log_sink.stream.get();
  // Ctrl-C (and an error in a Python log) stops the running solver at the end of its
  // iteration and the run starts nothing more; the KeyboardInterrupt is then raised here.
  const bool main_thread = on_python_main_thread();
  options.stop_requested = [main_thread] {
    return CallbackError::pending() || !check_python_signals(main_thread);
  };
  const std::vector<experiments::SummaryRow> rows =
      call_cpp(true, {&progress_sink, &log_sink},
               [&] { return experiments::run_experiments(selected, options); });
  py::list out_rows;
  for (const auto& row : rows) out_rows.append(row_to_dict(row));
  return out_rows;
}

}  // namespace

void bind_run(py::module_& m) {
  m.def("run", &run, py::arg("experiment"), py::arg("solvers") = std::vector<std::string>{},
        py::arg("out") = "results", py::arg("quick") = false, py::arg("data") = "",
        py::arg("figures") = true, py::arg("progress") = true, py::arg("log") = false, R"doc(
Runs a paper experiment ('lasso', 'diffdrive', 'needle', 'satellite' or 'all') as `tron run`
does: writes out/<experiment>/<solver>.json, the figures (figures=True) and out/summary.md, and
returns the summary rows as dicts (task, solver, status, objective, time_s, outer_iterations,
inner_iterations, sparsity, min_clearance, goal_distance). solvers: only these (default all);
quick: shorter runs; data: data file override (lasso CSV); progress / log: True for
sys.stdout, a file-like object, or False. Ctrl-C stops the running solver at the end of its
iteration (its result is written with status 'interrupted'), starts nothing more and raises
KeyboardInterrupt. Unknown experiments or solvers raise ValueError.)doc");
}

}  // namespace tron::python
