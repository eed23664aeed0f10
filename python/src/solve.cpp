// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// tron.solve(problem, solver="tron", u0=None, duals=None, **options) -> tron.Result, the option
// tables of the solvers, tron.default_options, tron.Result and tron.DualWeights. The GIL is
// released during the C++ solve unless the problem calls back into Python.
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <ostream>
#include <streambuf>

#include "arrays.hpp"
#include "callbacks.hpp"
#include "holders.hpp"
#include "options.hpp"
#include "pickling.hpp"
#include "python_stream.hpp"
#include "tron/core/status.hpp"
#include "tron/ocp/dual_weights.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/trajectory_result.hpp"
#include "tron/io/result_json.hpp"
#include "tron/solvers/admm.hpp"
#include "tron/solvers/augmented_lagrangian.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace tron::python {

namespace {

// ---------------------------------------------------------------------------- log and callback

py::dict record_to_dict(const core::IterationRecord& r) {
  py::dict d;
  d["iter"] = r.iteration;
  d["objective"] = r.objective;
  d["eta"] = r.eta;
  d["stationarity"] = r.stationarity;
  d["inner_iterations"] = r.inner_iterations;
  d["step_norm"] = r.step_norm;
  d["time_s"] = r.time_s;
  d["lower_bound"] = r.lower_bound;
  d["gap"] = r.gap;
  d["rho"] = r.rho;
  d["max_violation"] = r.max_violation;
  return d;
}

/// The iteration callback every solve gets (built with the GIL held): stops the solve when a
/// Python callback failed or a signal handler raised (Ctrl-C: KeyboardInterrupt, checked once
/// per outer iteration on the main thread), and calls the user's callback(record: dict) ->
/// bool|None (False stops with status user_stop).
core::IterationCallback make_callback(py::object user) {
  const bool main_thread = on_python_main_thread();
  return [user = std::make_shared<py::object>(std::move(user)),
          main_thread](const core::IterationRecord& r) {
    GilProbe::record();
    if (CallbackError::pending()) return false;
    if (!check_python_signals(main_thread)) return false;
    if (user->is_none()) return true;
    bool keep_going = true;
    guarded_call([&] {
      const py::object answer = (*user)(record_to_dict(r));
      if (!answer.is_none() && !answer.cast<bool>()) keep_going = false;
    });
    return keep_going && !CallbackError::pending();
  };
}

const std::vector<std::string>& solver_names() {
  static const std::vector<std::string> names = {"tron", "ilqr", "admm"};
  return names;
}

void check_solver(const std::string& solver) {
  for (const auto& name : solver_names()) {
    if (name == solver) return;
  }
  std::string valid;
  for (const auto& name : solver_names()) valid += (valid.empty() ? "'" : ", '") + name + "'";
  throw py::value_error("solver: unknown solver '" + solver + "' (available: " + valid + ")");
}

// ---------------------------------------------------------------------------- results

/// tron.Result: a solve's TrajectoryResult with its arrays converted once.
struct PyResult {
  solvers::TrajectoryResult result;
  py::object x, u;
  py::list history;
  /// Problems with constraints: {"stage": [t][i] -> (rows,), "terminal": [i] -> (rows,)}.
  py::object multipliers = py::none();
};

/// The final multipliers in the layout of `tron solve --out` (stage entries at steps where a
/// constraint does not apply are 0).
py::dict multipliers_to_dict(const ocp::Constraints& constraints,
                             const ocp::ConstraintValues& multipliers) {
  const int T = multipliers.horizon();
  py::list stage;
  for (int t = 0; t < T; ++t) {
    py::list step;
    for (int i = 0; i < constraints.num_stage(); ++i) step.append(vector_to_numpy(multipliers.at(t, i)));
    stage.append(step);
  }
  py::list terminal;
  for (int i = 0; i < constraints.num_terminal(); ++i) terminal.append(vector_to_numpy(multipliers.at(T, i)));
  py::dict d;
  d["stage"] = stage;
  d["terminal"] = terminal;
  return d;
}

/// What the result file adds to the standard fields: the multipliers (if any), as
/// `tron solve --out` writes them.
io::ResultJsonExtras result_extras(const PyResult& r) {
  io::ResultJsonExtras extras;
  if (!r.multipliers.is_none()) {
    const py::module_ json = py::module_::import("json");
    const py::object to_list = py::module_::import("numpy").attr("ndarray").attr("tolist");
    py::list stage, terminal;
    for (auto step : r.multipliers["stage"]) {
      py::list rows;
      for (auto row : step) rows.append(to_list(row));
      stage.append(rows);
    }
    for (auto row : r.multipliers["terminal"]) terminal.append(to_list(row));
    py::dict m;
    m["stage"] = stage;
    m["terminal"] = terminal;
    py::dict doc;
    doc["multipliers"] = m;
    extras.json_object = json.attr("dumps")(doc).cast<std::string>();
  }
  return extras;
}

py::object duals_or_none(const solvers::TrajectoryResult& r) {
  if (r.duals.flat().size() == 0 && r.duals.horizon() == 0) return py::none();
  return py::cast(r.duals);
}

std::shared_ptr<PyResult> make_result(solvers::TrajectoryResult r) {
  auto out = std::make_shared<PyResult>();
  out->x = trajectory_to_numpy(r.x);
  out->u = trajectory_to_numpy(r.u);
  for (const auto& record : r.history) out->history.append(record_to_dict(record));
  out->result = std::move(r);
  return out;
}

template <typename Options>
Options build_options(const OptionTable<Options>& table, const ProblemHolder& problem,
                      const std::string& solver, const py::dict& kwargs) {
  Options options;
  const std::string what = "solve(solver='" + solver + "')";
  if (problem.solver_options.contains(solver)) {
    apply_options(table, options, py::reinterpret_borrow<py::dict>(problem.solver_options[py::str(solver)]),
                  "problem.solver_options['" + solver + "']");
  }
  apply_options(table, options, kwargs, what);
  return options;
}

/// `options` with the solve's log and iteration callback (make_callback) put in.
template <typename Options>
Options with_reporting(Options options, const SolveExtras& extras) {
  options.log = extras.log.stream.get();
  options.callback = make_callback(extras.callback);
  return options;
}

std::shared_ptr<PyResult> solve(const ProblemHolder& problem, const std::string& solver,
                                py::handle u0_arg, py::handle duals_arg, py::kwargs kwargs) {
  check_solver(solver);
  // Owned for the solve: another thread may replace the holder's problem meanwhile.
  const std::shared_ptr<const ocp::Problem> held = problem.problem;
  const std::shared_ptr<const ocp::Constraints> constraints = problem.constraints;
  const ocp::Problem& p = *held;
  const Eigen::MatrixXd u0 =
      u0_arg.is_none() ? problem.u0 : trajectory_from_numpy(u0_arg, "u0", p.horizon(), p.control_dim());
  const ocp::DualWeights* duals = nullptr;
  if (!duals_arg.is_none()) {
    if (solver != "tron") throw py::type_error("duals: only solver='tron' takes initial duals");
    if (constraints) {
      throw py::type_error("duals: not for problems with constraints (the augmented Lagrangian "
                           "starts from initial_theta)");
    }
    duals = &duals_arg.cast<const ocp::DualWeights&>();
  }

  SolveExtras extras;
  // Options are read with the GIL held; problems without Python parts then solve without it
  // (the log and callback adaptors take it when they call Python).
  const bool release_gil = !problem.python;
  solvers::TrajectoryResult result;
  if (constraints) {
    auto options = with_reporting(build_options(constrained_fields(&extras, solver), problem, solver, kwargs), extras);
    options.method = solver == "tron"   ? solvers::AugmentedLagrangianInner::kTron
                     : solver == "ilqr" ? solvers::AugmentedLagrangianInner::kIlqr
                                        : solvers::AugmentedLagrangianInner::kAdmm;
    std::optional<ocp::ConstraintValues> multipliers;
    result = call_cpp(release_gil, {&extras.log}, [&] {
      solvers::AugmentedLagrangian al(p, *constraints, std::move(options));
      solvers::TrajectoryResult r = al.solve(u0);
      multipliers = al.multipliers();
      return r;
    });
    auto out = make_result(std::move(result));
    out->multipliers = multipliers_to_dict(*constraints, *multipliers);
    return out;
  }
  if (solver == "tron") {
    auto options = with_reporting(build_options(tron_fields(&extras), problem, solver, kwargs), extras);
    result = call_cpp(release_gil, {&extras.log}, [&] {
      solvers::TronIlqr tron(p, std::move(options));
      return duals ? tron.solve(u0, *duals) : tron.solve(u0);
    });
  } else if (solver == "ilqr") {
    auto options = with_reporting(build_options(ilqr_fields(&extras), problem, solver, kwargs), extras);
    result = call_cpp(release_gil, {&extras.log}, [&] {
      solvers::Ilqr ilqr(p, std::move(options));
      return ilqr.solve(u0);
    });
  } else {
    auto options = with_reporting(build_options(admm_fields(&extras), problem, solver, kwargs), extras);
    result = call_cpp(release_gil, {&extras.log}, [&] {
      solvers::Admm admm(p, std::move(options));
      return admm.solve(u0);
    });
  }
  return make_result(std::move(result));
}

py::dict default_options(const std::string& solver, bool constrained) {
  check_solver(solver);
  if (constrained) {
    return options_to_dict(constrained_fields(nullptr, solver), solvers::AugmentedLagrangianOptions{});
  }
  if (solver == "tron") return options_to_dict(tron_fields(nullptr), solvers::TronIlqrOptions{});
  if (solver == "admm") return options_to_dict(admm_fields(nullptr), solvers::AdmmOptions{});
  return options_to_dict(ilqr_fields(nullptr), solvers::IlqrOptions{});
}

}  // namespace

namespace {
py::dict without_reporting(py::dict d) {
  d.attr("pop")("log", py::none());
  d.attr("pop")("callback", py::none());
  return d;
}
}  // namespace

py::dict options_dict(const solvers::TronIlqrOptions& options) {
  return without_reporting(options_to_dict(tron_fields(nullptr), options));
}
py::dict options_dict(const solvers::IlqrOptions& options) {
  return without_reporting(options_to_dict(ilqr_fields(nullptr), options));
}
py::dict options_dict(const solvers::AdmmOptions& options) {
  return without_reporting(options_to_dict(admm_fields(nullptr), options));
}

void bind_solve(py::module_& m) {
  py::class_<ocp::DualWeights>(m, "DualWeights", R"doc(
TRON's dual weights theta_{t,i} (on the simplex) for every time step t = 0..T (t = T: terminal
terms) and max-term i, as returned in Result.duals; pass back as solve(..., duals=) to warm start.)doc")
      .def_property_readonly("horizon", &ocp::DualWeights::horizon)
      .def("num_terms", &ocp::DualWeights::num_terms, py::arg("t"))
      .def("theta", [](const ocp::DualWeights& d, int t, int i) {
             if (t < 0 || t > d.horizon() || i < 0 || i >= d.num_terms(t)) throw py::index_error("(t, i) out of range");
             return vector_to_numpy(d.theta(t, i));
           }, py::arg("t"), py::arg("i"), "Weights theta (K,) of term i at step t.")
      .def("log_theta", [](const ocp::DualWeights& d, int t, int i) {
             if (t < 0 || t > d.horizon() || i < 0 || i >= d.num_terms(t)) throw py::index_error("(t, i) out of range");
             return vector_to_numpy(d.log_theta(t, i));
           }, py::arg("t"), py::arg("i"))
      .def_property_readonly("flat", [](const ocp::DualWeights& d) { return vector_to_numpy(d.flat()); },
                             "All log-weights, stage steps first (t-major), then the terminal ones.")
      .def("to_list", [](const ocp::DualWeights& d) {
             py::list steps;
             for (int t = 0; t <= d.horizon(); ++t) {
               py::list terms;
               for (int i = 0; i < d.num_terms(t); ++i) terms.append(vector_to_numpy(d.theta(t, i)));
               steps.append(terms);
             }
             return steps;
           }, "[[theta (K,) for each term] for t in 0..T].")
      .def(py::pickle([](const ocp::DualWeights& d) { return dual_weights_state(d); },
                      [](const py::dict& state) { return dual_weights_from_state(state); }));

  py::class_<PyResult, std::shared_ptr<PyResult>>(m, "Result", R"doc(
The result of tron.solve: trajectory x (T+1, n), controls u (T, m), the true non-smooth objective,
status (a word such as 'converged'), message, counts, times, history and TRON's duals.)doc")
      .def_readonly("x", &PyResult::x)
      .def_readonly("u", &PyResult::u)
      .def_readonly("history", &PyResult::history, "One dict per outer iteration (row 0 = initial guess).")
      .def_property_readonly("status", [](const PyResult& r) { return std::string(core::to_string(r.result.status)); })
      .def_property_readonly("message", [](const PyResult& r) { return r.result.message; })
      .def_property_readonly("solver", [](const PyResult& r) { return r.result.solver; })
      .def_property_readonly("objective", [](const PyResult& r) { return r.result.objective; })
      .def_property_readonly("initial_objective", [](const PyResult& r) { return r.result.initial_objective; })
      .def_property_readonly("lower_bound", [](const PyResult& r) { return r.result.lower_bound; })
      .def_property_readonly("gap", [](const PyResult& r) { return r.result.gap; })
      .def_property_readonly("stationarity", [](const PyResult& r) { return r.result.stationarity; })
      .def_property_readonly("max_violation", [](const PyResult& r) { return r.result.max_violation; })
      .def_property_readonly("iterations", [](const PyResult& r) { return r.result.iterations; })
      .def_property_readonly("inner_iterations", [](const PyResult& r) { return r.result.inner_iterations; })
      .def_property_readonly("line_search_steps", [](const PyResult& r) { return r.result.line_search_steps; })
      .def_property_readonly("rejected_steps", [](const PyResult& r) { return r.result.rejected_steps; })
      .def_property_readonly("time_s", [](const PyResult& r) { return r.result.time_s; })
      .def_property_readonly("setup_time_s", [](const PyResult& r) { return r.result.setup_time_s; })
      .def_property_readonly("times", [](const PyResult& r) {
             py::dict d;
             d["derivatives_s"] = r.result.times.derivatives_s;
             d["backward_pass_s"] = r.result.times.backward_pass_s;
             d["line_search_s"] = r.result.times.line_search_s;
             d["dual_update_s"] = r.result.times.dual_update_s;
             return d;
           })
      .def_property_readonly("duals", [](const PyResult& r) { return duals_or_none(r.result); },
                             "TRON's final DualWeights (None for other solvers).")
      .def_readonly("multipliers", &PyResult::multipliers,
                    "Problems with constraints: the final multipliers {'stage': [t][i] -> (rows,), "
                    "'terminal': [i] -> (rows,)} (lambda >= 0 for inequalities) as in `tron solve "
                    "--out`; None otherwise.")
      .def_property_readonly("usable", [](const PyResult& r) { return r.result.usable(); })
      .def("to_json", [](const PyResult& r) { return io::result_to_json(r.result, result_extras(r)); },
           "The result as the JSON text `tron solve --out` writes.")
      .def("write_json", [](const PyResult& r, py::object path) {
             io::write_result_json(py::str(py::module_::import("os").attr("fspath")(path)), r.result,
                                   result_extras(r));
           }, py::arg("path"), "Writes to_json() to a file atomically, as `tron solve --out` does.")
      .def("brief_report", [](const PyResult& r) { return r.result.brief_report(); },
           "One line: solver, status, iterations, initial and final objective, time.")
      .def("full_report", [](const PyResult& r) { return r.result.full_report(); },
           "Several lines: problem size, objective initial/final, lower bound and gap, counts, "
           "time breakdown, termination and message.")
      .def("__repr__", [](const PyResult& r) { return "<tron.Result " + r.result.brief_report() + ">"; })
      .def(py::pickle(
          [](const PyResult& r) {
            py::dict state = result_state(r.result);
            state["multipliers"] = r.multipliers;
            return state;
          },
          [](const py::dict& state) {
            auto out = make_result(result_from_state(state));
            out->multipliers = state["multipliers"];
            return out;
          }));

  m.def("solve", &solve, py::arg("problem"), py::arg("solver") = "tron", py::arg("u0") = py::none(),
        py::arg("duals") = py::none(), R"doc(
Solves `problem` with `solver` ('tron', 'ilqr' or 'admm') from controls u0 (T, m) (default
problem.u0) and, for TRON, optional initial duals (a DualWeights from an earlier result).
Options are keyword arguments named as the C++ Options fields (see tron.default_options);
problem.solver_options[solver] supplies defaults first. Unknown names raise TypeError, invalid
values ValueError. log=True prints the iteration log to sys.stdout (or pass a file-like object);
callback(record: dict) returning False stops the solve. Exceptions raised in Python callbacks
stop the solve and are re-raised here. Control bounds set on the problem are kept by every
solver. A problem with constraints (problem.has_constraints, e.g. a LinearProblem with
constraints=) is solved by the augmented Lagrangian with `solver` inside, as `tron solve` does:
its options are then the fields of AugmentedLagrangianOptions (tron.default_options(solver,
constrained=True)), and Result.multipliers holds the final multipliers.)doc");
  m.def("default_options", &default_options, py::arg("solver") = "tron", py::arg("constrained") = false,
        "The default options of a solver as a dict (C++ field names); constrained=True: those of "
        "the augmented Lagrangian (problems with constraints).");
  m.attr("solvers") = py::cast(solver_names());
}

}  // namespace tron::python
