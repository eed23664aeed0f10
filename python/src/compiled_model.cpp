// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// tron._tron.CompiledLibrary and CompiledParameters: what tron.symbolic loads a generated model
// with, and the factories that wrap its blocks as the module's Dynamics, SmoothCost, MaxTerm
// and Constraint objects (no Python in them: problems made of them solve without the GIL).
#include <pybind11/stl.h>

#include <stdexcept>

#include "arrays.hpp"
#include "compiled_model.hpp"
#include "holders.hpp"

namespace tron::python {

namespace {

struct LibraryHolder {
  std::shared_ptr<const CompiledLibrary> library;
};

struct ParametersHolder {
  std::shared_ptr<const CompiledParameters> parameters;
};

void check_sizes(int nx, int nu, int rows) {
  if (nx < 1 || nu < 0 || rows < 1) {
    throw py::value_error("compiled block: sizes nx = " + std::to_string(nx) + ", nu = " + std::to_string(nu) +
                          ", rows = " + std::to_string(rows) + " are not valid");
  }
}

// Runs a factory, turning the library's lookup failures into ValueError.
template <typename F>
auto checked(F&& make) {
  try {
    return make();
  } catch (const std::runtime_error& e) {
    throw py::value_error(e.what());
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
}

}  // namespace

void bind_compiled(py::module_& m) {
  py::class_<ParametersHolder, std::shared_ptr<ParametersHolder>>(m, "CompiledParameters", R"doc(
Parameter values of a compiled model: constant (P,) and per_step (rows, Q), row t for step t
(steps past the last row use the last one). Immutable; used by tron.symbolic.)doc")
      .def(py::init([](py::handle constant, py::handle per_step) {
             auto p = std::make_shared<CompiledParameters>();
             const Eigen::VectorXd c = to_vector(constant, "parameters", kAnySize);
             p->constant.assign(c.data(), c.data() + c.size());
             if (!per_step.is_none()) {
               const Eigen::MatrixXd s = to_matrix(per_step, "per-step parameters", kAnySize, kAnySize);
               p->rows = static_cast<int>(s.rows());
               p->per_step_size = static_cast<int>(s.cols());
               for (Eigen::Index i = 0; i < s.rows(); ++i) {
                 for (Eigen::Index j = 0; j < s.cols(); ++j) p->per_step.push_back(s(i, j));
               }
             }
             auto holder = std::make_shared<ParametersHolder>();
             holder->parameters = std::move(p);
             return holder;
           }),
           py::arg("constant"), py::arg("per_step") = py::none());

  py::class_<LibraryHolder, std::shared_ptr<LibraryHolder>>(m, "CompiledLibrary", R"doc(
A generated model library (tron.symbolic), loaded with dlopen after its ABI version and key are
checked (ValueError otherwise). Its factories wrap blocks as Dynamics, SmoothCost, MaxTerm and
Constraint objects that call the generated functions directly.)doc")
      .def(py::init([](const std::string& path, const std::string& key) {
             auto holder = std::make_shared<LibraryHolder>();
             holder->library = checked([&] { return std::make_shared<const CompiledLibrary>(path, key); });
             return holder;
           }),
           py::arg("path"), py::arg("key"))
      .def_property_readonly("path", [](const LibraryHolder& l) { return l.library->path(); })
      .def("dynamics", [](const LibraryHolder& l, int nx, int nu, double dt, const ParametersHolder& parameters,
                          bool second_order, bool linear) {
             check_sizes(nx, nu, nx);
             if (nu < 1) throw py::value_error("dynamics: the control size must be >= 1");
             auto holder = std::make_shared<DynamicsHolder>();
             holder->model = checked([&] {
               return std::make_shared<CompiledDynamics>(l.library, nx, nu, parameters.parameters, dt,
                                                         second_order, linear);
             });
             return holder;
           }, py::arg("nx"), py::arg("nu"), py::arg("dt"), py::arg("parameters"), py::arg("second_order"),
           py::arg("linear") = false)
      .def("smooth_cost", [](const LibraryHolder& l, const std::string& name, int nx, int nu,
                             const ParametersHolder& parameters, bool convex_quadratic) {
             check_sizes(nx, nu, 1);
             auto holder = std::make_shared<SmoothCostHolder>();
             holder->cost = checked([&] {
               return std::make_shared<CompiledSmoothCost>(CompiledBlock(l.library, name, 1, nx, nu, false, true),
                                                           parameters.parameters, convex_quadratic);
             });
             return holder;
           }, py::arg("name"), py::arg("nx"), py::arg("nu"), py::arg("parameters"),
           py::arg("convex_quadratic") = false)
      .def("max_term", [](const LibraryHolder& l, const std::string& name, int nx, int nu, int pieces,
                          const ParametersHolder& parameters, bool affine, int l1_index, double l1_weight) {
             check_sizes(nx, nu, pieces);
             if (pieces < 2) throw py::value_error(name + ": a max-term needs at least 2 pieces");
             auto holder = std::make_shared<MaxTermHolder>();
             holder->term = checked([&] {
               return std::make_shared<CompiledMaxTerm>(CompiledBlock(l.library, name, pieces, nx, nu, !affine, false),
                                                        parameters.parameters, affine, l1_index, l1_weight);
             });
             return holder;
           }, py::arg("name"), py::arg("nx"), py::arg("nu"), py::arg("pieces"), py::arg("parameters"),
           py::arg("affine"), py::arg("l1_index") = -1, py::arg("l1_weight") = 0.0)
      .def("constraint", [](const LibraryHolder& l, const std::string& name, int nx, int nu, int rows,
                            const ParametersHolder& parameters, bool equality, bool affine) {
             check_sizes(nx, nu, rows);
             auto holder = std::make_shared<ConstraintHolder>();
             holder->constraint = checked([&] {
               return std::make_shared<CompiledConstraint>(
                   CompiledBlock(l.library, name, rows, nx, nu, !affine, false), parameters.parameters,
                   equality ? ocp::ConstraintKind::kEquality : ocp::ConstraintKind::kInequality, affine);
             });
             return holder;
           }, py::arg("name"), py::arg("nx"), py::arg("nu"), py::arg("rows"), py::arg("parameters"),
           py::arg("equality"), py::arg("affine"));
}

}  // namespace tron::python
