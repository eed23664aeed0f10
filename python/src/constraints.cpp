// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// tron.Constraint and the C++ side constraints exposed to Python (LinearConstraint,
// state_bounds, control_bounds), and the methods of tron.Problem that attach them: a problem
// with constraints is solved by the augmented Lagrangian (tron.solve).
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "holders.hpp"
#include "pickling.hpp"

namespace tron::python {

namespace {

std::shared_ptr<ConstraintHolder> hold(std::unique_ptr<ocp::Constraint> constraint) {
  auto holder = std::make_shared<ConstraintHolder>();
  holder->constraint = std::move(constraint);
  return holder;
}

// An empty matrix (no columns) for None, else a matrix with any number of rows and columns
// (the rows are checked against d by LinearConstraint, the columns against the problem when
// the constraint is added).
Eigen::MatrixXd coefficients(py::handle v, const std::string& name) {
  return v.is_none() ? Eigen::MatrixXd() : to_matrix(v, name, kAnySize, kAnySize);
}

}  // namespace

void ProblemHolder::add_constraint(const ocp::Constraint& constraint, bool terminal, int first_step) {
  ocp::Constraints updated = constraints ? *constraints : ocp::Constraints();
  if (terminal) {
    updated.add_terminal(constraint.clone());
  } else {
    updated.add_stage(constraint.clone(), first_step);
  }
  const std::string reason = updated.validate(*problem);
  if (!reason.empty()) throw py::value_error(reason);
  constraints = std::make_shared<const ocp::Constraints>(std::move(updated));
}

void bind_constraints(py::module_& m) {
  py::class_<ConstraintHolder, std::shared_ptr<ConstraintHolder>>(m, "Constraint", R"doc(
A side constraint of `dim` rows at one step: c(t, x, u) <= 0 (inequality) or h(t, x, u) = 0
(equality). Built by tron.LinearConstraint, tron.state_bounds or tron.control_bounds; attach it
with Problem.add_stage_constraint / add_terminal_constraint.)doc")
      .def_property_readonly("dim", [](const ConstraintHolder& c) { return c.constraint->dim(); })
      .def_property_readonly("equality", [](const ConstraintHolder& c) {
             return c.constraint->kind() == ocp::ConstraintKind::kEquality;
           })
      .def("values", [](const ConstraintHolder& c, int t, py::handle x, py::handle u) {
             const Eigen::VectorXd xv = to_vector(x, "x", kAnySize);
             const Eigen::VectorXd uv = to_vector(u, "u", kAnySize);
             const std::string reason = c.constraint->validate(static_cast<int>(xv.size()),
                                                               static_cast<int>(uv.size()));
             if (!reason.empty()) throw py::value_error(reason);
             Eigen::VectorXd out(c.constraint->dim());
             c.constraint->values(t, xv, uv, out);
             return vector_to_numpy(out);
           }, py::arg("t"), py::arg("x"), py::arg("u"),
           "The rows c(t, x, u) (u of shape (0,) at the terminal step).")
      .def("jacobians", [](const ConstraintHolder& c, int t, py::handle x, py::handle u) {
             const Eigen::VectorXd xv = to_vector(x, "x", kAnySize);
             const Eigen::VectorXd uv = to_vector(u, "u", kAnySize);
             const std::string reason = c.constraint->validate(static_cast<int>(xv.size()),
                                                               static_cast<int>(uv.size()));
             if (!reason.empty()) throw py::value_error(reason);
             const int p = c.constraint->dim();
             Eigen::VectorXd out(p);
             Eigen::MatrixXd cx(p, xv.size()), cu(p, uv.size());
             c.constraint->jacobians(t, xv, uv, out, cx, cu);
             return py::make_tuple(vector_to_numpy(out), matrix_to_numpy(cx), matrix_to_numpy(cu));
           }, py::arg("t"), py::arg("x"), py::arg("u"), "(c (p,), cx (p, n), cu (p, m)) as the solvers see them.")
      .def("weighted_hessians", [](const ConstraintHolder& c, int t, py::handle x, py::handle u, py::handle w) {
             const Eigen::VectorXd xv = to_vector(x, "x", kAnySize);
             const Eigen::VectorXd uv = to_vector(u, "u", kAnySize);
             const Eigen::VectorXd wv = to_vector(w, "w", c.constraint->dim());
             const std::string reason = c.constraint->validate(static_cast<int>(xv.size()),
                                                               static_cast<int>(uv.size()));
             if (!reason.empty()) throw py::value_error(reason);
             const Eigen::Index n = xv.size(), nu = uv.size();
             Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(n, n), lux = Eigen::MatrixXd::Zero(nu, n),
                             luu = Eigen::MatrixXd::Zero(nu, nu);
             c.constraint->add_weighted_hessians(t, xv, uv, wv, lxx, lux, luu);
             return py::make_tuple(matrix_to_numpy(lxx), matrix_to_numpy(lux), matrix_to_numpy(luu));
           }, py::arg("t"), py::arg("x"), py::arg("u"), py::arg("w"),
           "(lxx, lux, luu) = sum_r w_r hess c_r as the solvers see them.")
      .def(py::pickle([](const ConstraintHolder& c) { return constraint_state(c); },
                      [](const py::dict& state) { return constraint_from_state(state); }));

  m.def("LinearConstraint", [](py::handle cx, py::handle cu, py::handle d, bool equality) {
          return hold(std::make_unique<ocp::LinearConstraint>(
              coefficients(cx, "cx"), coefficients(cu, "cu"), to_vector(d, "d", kAnySize),
              equality ? ocp::ConstraintKind::kEquality : ocp::ConstraintKind::kInequality));
        }, py::arg("cx"), py::arg("cu"), py::arg("d"), py::arg("equality") = false, R"doc(
Rows cx x + cu u <= d (or = d with equality=True): cx (p, <= n) and cu (p, <= m) (missing
columns are zero; None: no dependence), d (p,). Wrong shapes or non-finite entries raise
ValueError naming the argument.)doc");
  m.def("exact_penalty", [](const ConstraintHolder& c, int row, double weight, int first_step) {
          auto holder = std::make_shared<MaxTermHolder>();
          try {
            holder->term = ocp::exact_penalty(*c.constraint, row, weight, first_step);
          } catch (const std::invalid_argument& e) {
            throw py::value_error(e.what());
          }
          return holder;
        }, py::arg("constraint"), py::arg("row"), py::arg("weight"), py::arg("first_step") = 0, R"doc(
The exact penalty of one row of a constraint as a max-term: weight * max(0, c_row) for an
inequality, weight * |h_row| for an equality, zero before first_step (the C++
ocp::exact_penalty). With a weight above the row's multiplier the minimisers satisfy the
constraint exactly; TRON smooths the term like any other. ValueError for a bad row or weight.)doc");
  m.def("exact_penalties", [](const ConstraintHolder& c, double weight, int first_step) {
          std::vector<std::shared_ptr<MaxTermHolder>> terms;
          for (int row = 0; row < c.constraint->dim(); ++row) {
            auto holder = std::make_shared<MaxTermHolder>();
            try {
              holder->term = ocp::exact_penalty(*c.constraint, row, weight, first_step);
            } catch (const std::invalid_argument& e) {
              throw py::value_error(e.what());
            }
            terms.push_back(std::move(holder));
          }
          return terms;
        }, py::arg("constraint"), py::arg("weight"), py::arg("first_step") = 0,
        "exact_penalty of every row of the constraint, a list of max-terms.");
  m.def("state_bounds", [](py::handle x_min, py::handle x_max) {
          return hold(ocp::state_bounds(to_vector(x_min, "x_min", kAnySize, false),
                                        to_vector(x_max, "x_max", kAnySize, false)));
        }, py::arg("x_min"), py::arg("x_max"), R"doc(
x_min <= x <= x_max as a constraint with one row per finite bound (entries may be +-inf). Sizes
that differ, a NaN, x_min[i] > x_max[i] or no finite bound raise ValueError.)doc");
  m.def("control_bounds", [](py::handle u_min, py::handle u_max) {
          return hold(ocp::control_bounds(to_vector(u_min, "u_min", kAnySize, false),
                                          to_vector(u_max, "u_max", kAnySize, false)));
        }, py::arg("u_min"), py::arg("u_max"), R"doc(
u_min <= u <= u_max as an ordinary constraint (for the augmented Lagrangian; Problem's
set_control_bounds keeps a box exactly in every solver instead).)doc");
}

}  // namespace tron::python
