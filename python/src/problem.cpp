// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// tron.Problem: horizon, x0, dynamics, stage and terminal cost, a default initial guess and the
// per-solver option overrides tron.solve applies.
#include <pybind11/stl.h>

#include <cmath>
#include <limits>

#include "arrays.hpp"
#include "callbacks.hpp"
#include "holders.hpp"

namespace tron::python {

std::shared_ptr<ProblemHolder> make_problem_holder(ocp::Problem problem, std::string name) {
  auto holder = std::make_shared<ProblemHolder>();
  holder->u0 = Eigen::MatrixXd::Zero(problem.control_dim(), problem.horizon());
  holder->problem = std::make_shared<const ocp::Problem>(std::move(problem));
  holder->name = std::move(name);
  return holder;
}

std::pair<Eigen::VectorXd, Eigen::VectorXd> check_control_box(py::handle u_min, py::handle u_max,
                                                               Eigen::Index m) {
  const double inf = std::numeric_limits<double>::infinity();
  // +-inf are allowed (no bound on that side); NaN is refused below, by name and index.
  Eigen::VectorXd lo = u_min.is_none() ? Eigen::VectorXd::Constant(m, -inf)
                                       : to_vector(u_min, "u_min", m, false);
  Eigen::VectorXd hi = u_max.is_none() ? Eigen::VectorXd::Constant(m, inf)
                                       : to_vector(u_max, "u_max", m, false);
  for (Eigen::Index i = 0; i < m; ++i) {
    const std::string at = "[" + std::to_string(i) + "]";
    if (std::isnan(lo[i])) throw py::value_error("u_min" + at + ": must not be NaN");
    if (std::isnan(hi[i])) throw py::value_error("u_max" + at + ": must not be NaN");
    if (lo[i] == inf) throw py::value_error("u_min" + at + ": must be < +inf");
    if (hi[i] == -inf) throw py::value_error("u_max" + at + ": must be > -inf");
    if (lo[i] > hi[i]) {
      throw py::value_error("u_min" + at + " = " + std::string(py::str(py::float_(lo[i]))) +
                            " > u_max" + at + " = " + std::string(py::str(py::float_(hi[i]))) +
                            ": the box is empty (no control satisfies both bounds)");
    }
  }
  return {std::move(lo), std::move(hi)};
}

void ProblemHolder::set_control_bounds(const Eigen::VectorXd& u_min, const Eigen::VectorXd& u_max) {
  auto copy = std::make_shared<ocp::Problem>(*problem);
  copy->set_control_bounds(u_min, u_max);
  problem = std::move(copy);
}

namespace {

void set_u0(ProblemHolder& p, py::handle u0) {
  p.u0 = trajectory_from_numpy(u0, "u0", p.problem->horizon(), p.problem->control_dim());
}

void set_bounds(ProblemHolder& p, py::handle u_min, py::handle u_max) {
  const auto box = check_control_box(u_min, u_max, p.problem->control_dim());
  p.set_control_bounds(box.first, box.second);
}

// A copy of the problem with new dynamics and costs (the horizon, x0 and control bounds kept):
// how tron.symbolic sets new parameter values. The holder's constraints are left as they are.
void replace_model(ProblemHolder& p, const DynamicsHolder& dynamics, std::shared_ptr<CostHolder> stage,
                   std::shared_ptr<CostHolder> terminal) {
  const ocp::Problem& old = *p.problem;
  if (dynamics.model->state_dim() != old.state_dim() || dynamics.model->control_dim() != old.control_dim()) {
    throw py::value_error("dynamics: sizes differ from the problem's");
  }
  auto copy = std::make_shared<ocp::Problem>(old.horizon(), old.x0(), dynamics.model->clone(),
                                             stage ? stage->cost : ocp::Cost(),
                                             terminal ? terminal->cost : ocp::Cost());
  if (old.has_control_bounds()) copy->set_control_bounds(old.control_min(), old.control_max());
  p.problem = std::move(copy);
  p.python = dynamics.python || (stage && stage->python) || (terminal && terminal->python);
}

void set_x0(ProblemHolder& p, py::handle x0) {
  auto copy = std::make_shared<ocp::Problem>(*p.problem);
  copy->set_x0(to_vector(x0, "x0", copy->state_dim()));
  p.problem = std::move(copy);
}

py::object control_bounds(const ProblemHolder& p) {
  if (!p.problem->has_control_bounds()) return py::none();
  return py::make_tuple(vector_to_numpy(p.problem->control_min()),
                        vector_to_numpy(p.problem->control_max()));
}

}  // namespace

void bind_problem(py::module_& m) {
  py::class_<ProblemHolder, std::shared_ptr<ProblemHolder>>(m, "Problem", R"doc(
A trajectory problem: minimise sum_{t<T} l_t(x_t, u_t) + l_T(x_T) subject to
x_{t+1} = F_t(x_t, u_t), x_0 = x0, with each cost a smooth part plus max-terms.

Problem(horizon, x0, dynamics, stage_cost, terminal_cost=None, u0=None, name="")
  dynamics: tron.Dynamics; stage_cost, terminal_cost: tron.Cost (terminal costs see u of shape
  (0,)); u0: (T, m) default initial controls for tron.solve (zeros if None); u_min, u_max:
  control bounds u_min <= u_t <= u_max (m,) at every step, entries +-inf for no bound, None
  for no bound on that side (see set_control_bounds).)doc")
      .def(py::init([](int horizon, py::handle x0, std::shared_ptr<DynamicsHolder> dynamics,
                       std::shared_ptr<CostHolder> stage, std::shared_ptr<CostHolder> terminal,
                       py::handle u0, std::string name, py::handle u_min, py::handle u_max) {
             if (!dynamics) throw py::type_error("dynamics: expected a tron.Dynamics, got None");
             if (horizon < 1) throw py::value_error("horizon: must be >= 1, got " + std::to_string(horizon));
             const Eigen::VectorXd x0v = to_vector(x0, "x0", dynamics->model->state_dim());
             ocp::Cost stage_cost = stage ? stage->cost : ocp::Cost();
             ocp::Cost terminal_cost = terminal ? terminal->cost : ocp::Cost();
             auto holder = make_problem_holder(
                 ocp::Problem(horizon, x0v, dynamics->model->clone(), std::move(stage_cost),
                              std::move(terminal_cost)),
                 std::move(name));
             holder->python = dynamics->python || (stage && stage->python) ||
                              (terminal && terminal->python);
             if (!u0.is_none()) set_u0(*holder, u0);
             if (!u_min.is_none() || !u_max.is_none()) set_bounds(*holder, u_min, u_max);
             return holder;
           }),
           py::arg("horizon"), py::arg("x0"), py::arg("dynamics"), py::arg("stage_cost") = nullptr,
           py::arg("terminal_cost") = nullptr, py::arg("u0") = py::none(), py::arg("name") = "",
           py::kw_only(), py::arg("u_min") = py::none(), py::arg("u_max") = py::none())
      .def_property_readonly("horizon", [](const ProblemHolder& p) { return p.problem->horizon(); })
      .def_property_readonly("state_dim", [](const ProblemHolder& p) { return p.problem->state_dim(); })
      .def_property_readonly("control_dim", [](const ProblemHolder& p) { return p.problem->control_dim(); })
      .def_property("x0", [](const ProblemHolder& p) { return vector_to_numpy(p.problem->x0()); }, &set_x0,
                    "The initial state (n,); setting it copies the problem (a running solve keeps its own).")
      .def_property("u0", [](const ProblemHolder& p) { return trajectory_to_numpy(p.u0); }, &set_u0,
                    "Default initial controls (T, m) used by tron.solve when none are given.")
      .def_property_readonly("name", [](const ProblemHolder& p) { return p.name; })
      .def_property_readonly("is_python", [](const ProblemHolder& p) { return p.python; },
                             "True when a part of the problem calls back into Python.")
      .def_readwrite("solver_options", &ProblemHolder::solver_options,
                     "Per-solver option overrides applied by tron.solve, e.g. {'tron': {'schedule': {'eta_initial': 0.1}}}.")
      .def("set_control_bounds", &set_bounds, py::arg("u_min") = py::none(),
           py::arg("u_max") = py::none(), R"doc(
Bounds u_min <= u_t <= u_max (arrays of shape (m,)) on the controls of every step, kept exactly
by every solver (a box-constrained QP in the backward pass, feasible iterates, initial controls
projected onto the box). Entries may be -inf / +inf (no bound); None leaves that side unbounded;
u_min[i] == u_max[i] fixes a component; with no finite entry the bounds are removed. A wrong
shape, a NaN, u_min[i] = +inf, u_max[i] = -inf or u_min[i] > u_max[i] (an empty box) raises
ValueError naming the argument.)doc")
      .def("clear_control_bounds", [](ProblemHolder& p) { set_bounds(p, py::none(), py::none()); },
           "Removes the control bounds.")
      .def_property_readonly("control_bounds", &control_bounds,
                             "(u_min, u_max) as arrays (m,), or None when the controls are unbounded.")
      .def_property_readonly("has_constraints", [](const ProblemHolder& p) { return p.constraints != nullptr; },
                             "True when the problem has side constraints (solved by the augmented Lagrangian).")
      .def_property_readonly("num_constraints", [](const ProblemHolder& p) {
             return p.constraints ? py::make_tuple(p.constraints->num_stage(), p.constraints->num_terminal())
                                  : py::make_tuple(0, 0);
           }, "(number of stage constraints, number of terminal constraints).")
      .def("add_stage_constraint", [](ProblemHolder& p, const ConstraintHolder& c, int first_step) {
             p.add_constraint(*c.constraint, false, first_step);
           }, py::arg("constraint"), py::arg("first_step") = 0, R"doc(
Adds a tron.Constraint on (x_t, u_t) at t = first_step..T-1 (first_step=1 for state
constraints: x_0 is fixed). tron.solve then runs the augmented Lagrangian. A constraint that
does not fit the problem's sizes or a first_step outside [0, T) raises ValueError.)doc")
      .def("add_terminal_constraint", [](ProblemHolder& p, const ConstraintHolder& c) {
             p.add_constraint(*c.constraint, true, 0);
           }, py::arg("constraint"), "Adds a tron.Constraint on x_T (it must not depend on u).")
      .def("clear_constraints", [](ProblemHolder& p) { p.clear_constraints(); },
           "Removes the side constraints added with add_stage_constraint / add_terminal_constraint.")
      .def("_replace_model", &replace_model, py::arg("dynamics"), py::arg("stage_cost"),
           py::arg("terminal_cost"),
           "Replaces dynamics and costs by new ones of the same sizes (tron.symbolic's set_parameters).")
      .def("is_convex_linear", [](const ProblemHolder& p) { return p.problem->is_convex_linear(); })
      .def("rollout", [](const ProblemHolder& p, py::handle u) {
             const Eigen::MatrixXd uc = trajectory_from_numpy(u, "u", p.problem->horizon(), p.problem->control_dim());
             Eigen::MatrixXd x;
             CallbackError::Scope scope;
             p.problem->rollout(uc, x);
             CallbackError::rethrow_if_pending();
             return trajectory_to_numpy(x);
           }, py::arg("u"), "States x (T+1, n) from rolling controls u (T, m) out from x0.")
      .def("objective", [](const ProblemHolder& p, py::handle u) {
             const Eigen::MatrixXd uc = trajectory_from_numpy(u, "u", p.problem->horizon(), p.problem->control_dim());
             CallbackError::Scope scope;
             const double f = p.problem->objective(uc);
             CallbackError::rethrow_if_pending();
             return f;
           }, py::arg("u"), "True non-smooth objective of controls u (T, m) (rolled out from x0).")
      .def("__repr__", [](const ProblemHolder& p) {
             return "<tron.Problem" + (p.name.empty() ? std::string() : " '" + p.name + "'") +
                    " T=" + std::to_string(p.problem->horizon()) + " n=" +
                    std::to_string(p.problem->state_dim()) + " m=" +
                    std::to_string(p.problem->control_dim()) + ">";
           });
}

}  // namespace tron::python
