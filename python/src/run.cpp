// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// tron.run(experiment, ...): runs the paper's experiments through the registry behind
// `tron run` (experiments/registry.hpp), writing the same files, and returns the summary rows.
#include <pybind11/stl.h>

#include <cmath>
#include <optional>

#include "holders.hpp"
#include "python_stream.hpp"

#if __has_include("experiments/registry.hpp")
#include "experiments/registry.hpp"
#define TRON_PYTHON_HAS_REGISTRY 1
#endif

namespace tron::python {

#ifdef TRON_PYTHON_HAS_REGISTRY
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
  std::string known;
  for (const experiments::Experiment& e : experiments::experiments()) known += e.name + ", ";
  if (experiment == "all") {
    for (const experiments::Experiment& e : experiments::experiments()) selected.push_back(&e);
  } else if (const experiments::Experiment* e = experiments::find_experiment(experiment)) {
    selected.push_back(e);
  } else {
    throw py::value_error("experiment: unknown experiment '" + experiment + "' (known: " + known + "all)");
  }
  for (const std::string& solver : solvers) {
    bool found = false;
    for (const experiments::Experiment* e : selected) {
      for (const std::string& s : e->solvers) found = found || s == solver;
    }
    if (!found) throw py::value_error("solvers: unknown solver '" + solver + "' for " + experiment);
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
  std::vector<experiments::SummaryRow> rows;
  {
    CallbackError::Scope scope;
    {
      py::gil_scoped_release release;
      rows = experiments::run_experiments(selected, options);
    }
    progress_sink = LogSink();
    log_sink = LogSink();
    CallbackError::rethrow_if_pending();
  }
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
sys.stdout, a file-like object, or False.)doc");
}
#else
void bind_run(py::module_&) {}
#endif

}  // namespace tron::python
