// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Pickle states of results, dual weights and linear constraints (see pickling.hpp). Matrices
// travel as NumPy arrays of the same bits, so an unpickled result equals the original exactly.
#include "pickling.hpp"

#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "arrays.hpp"
#include "tron/ocp/constraints.hpp"
#include "tron/ocp/linear_dynamics.hpp"
#include "tron/ocp/max_terms.hpp"

namespace tron::python {

namespace {

constexpr int kStateVersion = 1;

// A member-for-member copy of TrajectoryResult: its size changes when the struct gains a field,
// and then this check asks for the field to be pickled too.
struct ResultMirror {
  core::Status status;
  std::string message, solver;
  double objective, initial_objective;
  int iterations, inner_iterations, line_search_steps, rejected_steps, certificates;
  double time_s, setup_time_s;
  solvers::TimeBreakdown times;
  std::vector<core::IterationRecord> history;
  ocp::StateTrajectory x;
  ocp::ControlTrajectory u;
  ocp::DualWeights duals;
  double lower_bound, gap, stationarity, complementarity;
  std::string certificate_note;
  solvers::ProblemSize problem_size;
  double final_eta;
  int best_iteration;
  double cost_scale, max_violation;
};
static_assert(sizeof(ResultMirror) == sizeof(solvers::TrajectoryResult),
              "python/src/pickling.cpp: TrajectoryResult changed: pickle its new field");
struct RecordMirror {
  int iteration;
  double objective, eta, stationarity;
  int inner_iterations;
  double step_norm, time_s, lower_bound, gap, rho, max_violation;
};
static_assert(sizeof(RecordMirror) == sizeof(core::IterationRecord),
              "python/src/pickling.cpp: IterationRecord changed: pickle its new field");

void check_version(const py::dict& state, const char* what) {
  if (!state.contains("version") || state["version"].cast<int>() != kStateVersion) {
    throw py::value_error(std::string(what) + ": a pickle of another tron version (state " +
                          "version " + std::to_string(kStateVersion) + " expected)");
  }
}

py::array_t<double> matrix_state(const Eigen::MatrixXd& m) { return matrix_to_numpy(m); }

Eigen::MatrixXd matrix_from(py::handle value) {
  const py::array_t<double, py::array::c_style | py::array::forcecast> a =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a || a.ndim() != 2) throw py::value_error("pickle state: expected a 2-d array");
  Eigen::MatrixXd m(a.shape(0), a.shape(1));
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) m(i, j) = a.data()[i * m.cols() + j];
  }
  return m;
}

template <typename T>
T get(const py::dict& state, const char* key) {
  if (!state.contains(key)) throw py::value_error(std::string("pickle state: missing '") + key + "'");
  return state[key].cast<T>();
}

py::tuple record_state(const core::IterationRecord& r) {
  return py::make_tuple(r.iteration, r.objective, r.eta, r.stationarity, r.inner_iterations,
                        r.step_norm, r.time_s, r.lower_bound, r.gap, r.rho, r.max_violation);
}

core::IterationRecord record_from(const py::tuple& t) {
  core::IterationRecord r;
  r.iteration = t[0].cast<int>();
  r.objective = t[1].cast<double>();
  r.eta = t[2].cast<double>();
  r.stationarity = t[3].cast<double>();
  r.inner_iterations = t[4].cast<int>();
  r.step_norm = t[5].cast<double>();
  r.time_s = t[6].cast<double>();
  r.lower_bound = t[7].cast<double>();
  r.gap = t[8].cast<double>();
  r.rho = t[9].cast<double>();
  r.max_violation = t[10].cast<double>();
  return r;
}

// A problem whose cost has max-terms of the given piece counts: what DualWeights is laid out
// from (DualWeights has no other constructor).
ocp::Problem layout_problem(int horizon, const std::vector<int>& stage, const std::vector<int>& terminal) {
  auto cost_with = [](const std::vector<int>& pieces) {
    ocp::Cost cost;
    for (int k : pieces) {
      cost.add_max_term(std::make_unique<ocp::AffineMaxTerm>(Eigen::MatrixXd(0, k), Eigen::MatrixXd(0, k),
                                                             Eigen::VectorXd::Zero(k)));
    }
    return cost;
  };
  return ocp::Problem(horizon, Eigen::VectorXd::Zero(1),
                      std::make_unique<ocp::LinearDynamics>(Eigen::MatrixXd::Identity(1, 1),
                                                            Eigen::MatrixXd::Identity(1, 1)),
                      cost_with(stage), cost_with(terminal));
}

}  // namespace

py::dict dual_weights_state(const ocp::DualWeights& duals) {
  std::vector<int> stage, terminal;
  for (int i = 0; i < duals.num_stage_terms(); ++i) stage.push_back(duals.horizon() > 0 ? duals.num_pieces(0, i) : 0);
  for (int i = 0; i < duals.num_terminal_terms(); ++i) terminal.push_back(duals.num_pieces(duals.horizon(), i));
  py::dict state;
  state["version"] = kStateVersion;
  state["horizon"] = duals.horizon();
  state["stage_pieces"] = stage;
  state["terminal_pieces"] = terminal;
  state["log_theta"] = vector_to_numpy(duals.flat());
  return state;
}

ocp::DualWeights dual_weights_from_state(const py::dict& state) {
  check_version(state, "DualWeights");
  const int horizon = get<int>(state, "horizon");
  const Eigen::VectorXd flat = to_vector(state["log_theta"], "DualWeights.log_theta", kAnySize, false);
  if (horizon == 0) return ocp::DualWeights();
  ocp::DualWeights duals(layout_problem(horizon, get<std::vector<int>>(state, "stage_pieces"),
                                        get<std::vector<int>>(state, "terminal_pieces")));
  if (duals.flat().size() != flat.size()) throw py::value_error("DualWeights: log_theta has the wrong size");
  duals.flat() = flat;
  return duals;
}

py::dict result_state(const solvers::TrajectoryResult& r) {
  py::dict s;
  s["version"] = kStateVersion;
  s["status"] = static_cast<int>(r.status);
  s["status_word"] = std::string(core::to_string(r.status));
  s["message"] = r.message;
  s["solver"] = r.solver;
  s["counts"] = py::make_tuple(r.iterations, r.inner_iterations, r.line_search_steps, r.rejected_steps,
                               r.certificates, r.best_iteration);
  s["numbers"] = py::make_tuple(r.objective, r.initial_objective, r.time_s, r.setup_time_s, r.lower_bound,
                                r.gap, r.stationarity, r.complementarity, r.final_eta, r.cost_scale,
                                r.max_violation);
  s["times"] = py::make_tuple(r.times.derivatives_s, r.times.backward_pass_s, r.times.line_search_s,
                              r.times.dual_update_s, r.times.certificate_s);
  const solvers::ProblemSize& p = r.problem_size;
  s["problem_size"] = py::make_tuple(p.horizon, p.state_dim, p.control_dim, p.stage_max_terms,
                                     p.terminal_max_terms, p.pieces);
  py::list history;
  for (const auto& record : r.history) history.append(record_state(record));
  s["history"] = history;
  s["x"] = matrix_state(r.x);
  s["u"] = matrix_state(r.u);
  s["duals"] = dual_weights_state(r.duals);
  s["certificate_note"] = r.certificate_note;
  return s;
}

solvers::TrajectoryResult result_from_state(const py::dict& s) {
  check_version(s, "Result");
  solvers::TrajectoryResult r;
  r.status = static_cast<core::Status>(get<int>(s, "status"));
  if (std::string(core::to_string(r.status)) != get<std::string>(s, "status_word")) {
    throw py::value_error("Result: the pickled status does not exist in this build");
  }
  r.message = get<std::string>(s, "message");
  r.solver = get<std::string>(s, "solver");
  const auto counts = get<py::tuple>(s, "counts");
  r.iterations = counts[0].cast<int>();
  r.inner_iterations = counts[1].cast<int>();
  r.line_search_steps = counts[2].cast<int>();
  r.rejected_steps = counts[3].cast<int>();
  r.certificates = counts[4].cast<int>();
  r.best_iteration = counts[5].cast<int>();
  const auto numbers = get<py::tuple>(s, "numbers");
  double* fields[] = {&r.objective, &r.initial_objective, &r.time_s, &r.setup_time_s,
                      &r.lower_bound, &r.gap, &r.stationarity, &r.complementarity,
                      &r.final_eta, &r.cost_scale, &r.max_violation};
  for (std::size_t k = 0; k < std::size(fields); ++k) *fields[k] = numbers[k].cast<double>();
  const auto times = get<py::tuple>(s, "times");
  r.times.derivatives_s = times[0].cast<double>();
  r.times.backward_pass_s = times[1].cast<double>();
  r.times.line_search_s = times[2].cast<double>();
  r.times.dual_update_s = times[3].cast<double>();
  r.times.certificate_s = times[4].cast<double>();
  const auto size = get<py::tuple>(s, "problem_size");
  r.problem_size = {size[0].cast<int>(), size[1].cast<int>(), size[2].cast<int>(),
                    size[3].cast<int>(), size[4].cast<int>(), size[5].cast<int>()};
  for (auto row : get<py::list>(s, "history")) r.history.push_back(record_from(row.cast<py::tuple>()));
  r.x = matrix_from(s["x"]);
  r.u = matrix_from(s["u"]);
  r.duals = dual_weights_from_state(get<py::dict>(s, "duals"));
  r.certificate_note = get<std::string>(s, "certificate_note");
  return r;
}

py::dict constraint_state(const ConstraintHolder& holder) {
  const auto* linear = dynamic_cast<const ocp::LinearConstraint*>(holder.constraint.get());
  if (!linear) {
    throw py::type_error("tron.Constraint: only linear constraints (LinearConstraint, state_bounds, "
                         "control_bounds) pickle; rebuild other constraints in the worker");
  }
  py::dict state;
  state["version"] = kStateVersion;
  state["cx"] = matrix_state(linear->cx());
  state["cu"] = matrix_state(linear->cu());
  state["d"] = vector_to_numpy(linear->d());
  state["equality"] = linear->kind() == ocp::ConstraintKind::kEquality;
  return state;
}

std::shared_ptr<ConstraintHolder> constraint_from_state(const py::dict& state) {
  check_version(state, "Constraint");
  auto holder = std::make_shared<ConstraintHolder>();
  holder->constraint = std::make_unique<ocp::LinearConstraint>(
      matrix_from(state["cx"]), matrix_from(state["cu"]), to_vector(state["d"], "d", kAnySize),
      get<bool>(state, "equality") ? ocp::ConstraintKind::kEquality : ocp::ConstraintKind::kInequality);
  return holder;
}

}  // namespace tron::python
