// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// tron._testing: small problems built in C++ for the test suite to compare Python-defined ones
// against. unicycle(): x = (px, py, heading), u = (speed, turn rate), one Euler step
//   px' = px + dt v cos(h),  py' = py + dt v sin(h),  h' = h + dt w,
// with Jacobians by ocp's automatic differentiation; stage cost u'Ru + sum_i l1_i |u_i|,
// terminal cost (x - goal)'Q(x - goal). gil_counts(): the GIL probe of callbacks.hpp.
// option_lists(): the solver options' field list. The cart-pole: testing_cartpole.cpp.
#include <pybind11/stl.h>

#include <cmath>

#include "arrays.hpp"
#include "callbacks.hpp"
#include "holders.hpp"
#include "options.hpp"
#include "tron/ocp/autodiff.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/quadratic_cost.hpp"

namespace tron::python {

namespace {

/// The unicycle step, written once for any scalar (derivatives by ocp's autodiff).
struct UnicycleStep {
  double dt;
  template <class S>
  void operator()(const Eigen::Matrix<S, 3, 1>& x, const Eigen::Matrix<S, 2, 1>& u,
                  Eigen::Matrix<S, 3, 1>& x_next) const {
    using std::cos;
    using std::sin;
    x_next(0) = x(0) + dt * u(0) * cos(x(2));
    x_next(1) = x(1) + dt * u(0) * sin(x(2));
    x_next(2) = x(2) + dt * u(1);
  }
};

}  // namespace

void bind_testing_cartpole(py::module_& t);

void bind_testing(py::module_& m) {
  auto t = m.def_submodule("_testing", "Problems built in C++ for the test suite.");
  t.def("unicycle", [](int horizon, double dt, py::handle x0, py::handle goal, py::handle R,
                       py::handle Q, py::handle l1_u) {
         const Eigen::VectorXd x0v = to_vector(x0, "x0", 3);
         auto stage_quadratic = std::make_unique<ocp::QuadraticCost>(Eigen::MatrixXd::Zero(3, 3),
                                                                     to_matrix(R, "R", 2, 2));
         ocp::Cost stage;
         stage.set_smooth(std::move(stage_quadratic));
         stage.add_max_terms(ocp::l1_controls(to_vector(l1_u, "l1_u", 2)));
         auto terminal_quadratic = std::make_unique<ocp::QuadraticCost>(to_matrix(Q, "Q", 3, 3));
         terminal_quadratic->set_state_reference(to_vector(goal, "goal", 3));
         ocp::Cost terminal;
         terminal.set_smooth(std::move(terminal_quadratic));
         return make_problem_holder(ocp::Problem(horizon, x0v, ocp::make_autodiff_dynamics<3, 2>(UnicycleStep{dt}),
                                                 std::move(stage), std::move(terminal)),
                                    "unicycle");
       }, py::arg("horizon"), py::arg("dt"), py::arg("x0"), py::arg("goal"), py::arg("R"),
       py::arg("Q"), py::arg("l1_u"),
       "The C++ unicycle: Euler steps, stage u'Ru + l1_u'|u|, terminal (x-goal)'Q(x-goal).");
  t.def("gil_counts", [](bool reset) {
         const auto counts = py::make_tuple(GilProbe::held(), GilProbe::released());
         if (reset) GilProbe::reset();
         return counts;
       }, py::arg("reset") = true,
       "(held, released): how many solver iteration callbacks ran with and without the GIL "
       "since the last reset; resets the counts unless reset=False.");
  t.def("option_lists", &option_lists,
        "python/src/option_lists.hpp: {struct: [(field, kind, C++ type), ...]} in declaration order.");
  bind_testing_cartpole(t);
}

}  // namespace tron::python
