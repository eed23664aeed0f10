// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The C++ objects behind the module's Python classes, and the functions that register them.
// Models and costs are immutable once built; a Problem copies (clones) what it is given.
#pragma once

#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>

#include "tron/ocp/constraints.hpp"
#include "tron/ocp/cost.hpp"
#include "tron/ocp/dynamics.hpp"
#include "tron/ocp/problem.hpp"

namespace tron::solvers {
struct IlqrOptions;
struct TronIlqrOptions;
struct AdmmOptions;
}  // namespace tron::solvers

namespace tron::python {

namespace py = pybind11;

/// tron.Dynamics and the C++ models exposed to Python.
struct DynamicsHolder {
  std::shared_ptr<const ocp::Dynamics> model;
  bool python = false;  ///< calls back into Python
};

/// tron.SmoothCost and the C++ smooth costs exposed to Python.
struct SmoothCostHolder {
  std::shared_ptr<const ocp::SmoothCost> cost;
  bool python = false;
};

/// tron.MaxTerm and the C++ max-terms exposed to Python.
struct MaxTermHolder {
  std::shared_ptr<const ocp::MaxTerm> term;
  bool python = false;
};

/// tron.Constraint: a C++ side constraint (LinearConstraint, state_bounds, control_bounds).
struct ConstraintHolder {
  std::shared_ptr<const ocp::Constraint> constraint;
};

/// tron.Cost: a smooth part (possibly a sum) plus max-terms.
struct CostHolder {
  ocp::Cost cost;
  bool python = false;
};

/// tron.Problem: the C++ problem plus what a Python user wants next to it: a default initial
/// guess and per-solver option overrides (the experiments' settings). `problem` and
/// `constraints` are replaced, never changed in place (a solve in another thread keeps its own).
struct ProblemHolder {
  virtual ~ProblemHolder() = default;
  std::shared_ptr<const ocp::Problem> problem;
  /// Side constraints (null: none); tron.solve then runs the augmented Lagrangian.
  std::shared_ptr<const ocp::Constraints> constraints;
  /// Replaces `problem` by a copy with the box u_min <= u_t <= u_max (entries +-inf: no bound;
  /// all unbounded: no bounds). The arguments are checked (check_control_box).
  virtual void set_control_bounds(const Eigen::VectorXd& u_min, const Eigen::VectorXd& u_max);
  /// Replaces `constraints` by a copy with a clone of `constraint` added (a stage constraint
  /// from first_step, or a terminal one); ValueError when it does not fit the problem (then
  /// nothing changes).
  virtual void add_constraint(const ocp::Constraint& constraint, bool terminal, int first_step);
  virtual void clear_constraints() { constraints = nullptr; }
  bool python = false;      ///< some part calls back into Python: solves keep the GIL
  Eigen::MatrixXd u0;       ///< m x T initial controls (zeros unless set)
  py::dict solver_options;  ///< {"tron": {...}, "ilqr": {...}} overrides used by tron.solve
  std::string name;
};

void bind_models(py::module_& m);
void bind_problem(py::module_& m);
void bind_solve(py::module_& m);
void bind_linear(py::module_& m);
void bind_experiments(py::module_& m);
void bind_testing(py::module_& m);
void bind_run(py::module_& m);
void bind_constraints(py::module_& m);
void bind_compiled(py::module_& m);
void bind_options(py::module_& m);

/// Options structs as dicts of their Python-settable fields (log and callback left out): what
/// problem.solver_options holds for the experiments.
py::dict options_dict(const solvers::TronIlqrOptions& options);
py::dict options_dict(const solvers::IlqrOptions& options);
py::dict options_dict(const solvers::AdmmOptions& options);

/// u_min and u_max (each None = unbounded on that side) as vectors of `m` entries; ValueError
/// naming the argument on a wrong shape or dtype, a NaN, u_min[i] = +inf, u_max[i] = -inf, or
/// an empty box u_min[i] > u_max[i].
std::pair<Eigen::VectorXd, Eigen::VectorXd> check_control_box(py::handle u_min, py::handle u_max,
                                                               Eigen::Index m);

/// Builds a ProblemHolder from a C++ problem (no Python callbacks).
std::shared_ptr<ProblemHolder> make_problem_holder(ocp::Problem problem, std::string name);

}  // namespace tron::python
