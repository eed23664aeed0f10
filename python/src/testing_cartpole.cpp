// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// tron._testing's C++ cart-pole, the reference the tests compare tron.symbolic's generated code
// with: continuous dynamics as an autodiff functor, integrated by ocp::Discretization (Euler,
// RK3, RK4), with Jacobians by forward mode and weighted second derivatives of the step by
// forward over forward (what DDP adds). Also the needle task with autodiff Jacobians. State (cart position, pole angle from hanging down,
// their rates), control the force on the cart:
//   xdd = (f + mp s (l thd^2 + g c)) / (mc + mp s^2),
//   thdd = (-f c - mp l thd^2 c s - (mc + mp) g s) / (l (mc + mp s^2)),  s = sin th, c = cos th.
#include <pybind11/stl.h>

#include <cmath>

#include "arrays.hpp"
#include "holders.hpp"
#include "tron/ocp/autodiff.hpp"
#include "tron/ocp/integrators.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/quadratic_cost.hpp"

#include "experiments/needle.hpp"

namespace tron::python {

namespace {

/// The continuous cart-pole; masses in kg, pole length in m, gravity in m/s^2.
struct CartPole {
  double mc = 1.0, mp = 0.1, l = 0.5, g = 9.81;
  template <class S>
  void operator()(const Eigen::Matrix<S, 4, 1>& x, const Eigen::Matrix<S, 1, 1>& u,
                  Eigen::Matrix<S, 4, 1>& xdot) const {
    using std::cos;
    using std::sin;
    const S s = sin(x[1]), c = cos(x[1]);
    const S den = mc + mp * s * s;
    xdot[0] = x[2];
    xdot[1] = x[3];
    xdot[2] = (u[0] + mp * s * (l * x[3] * x[3] + g * c)) / den;
    xdot[3] = (-u[0] * c - mp * l * x[3] * x[3] * c * s - (mc + mp) * g * s) / (l * den);
  }
};

using Discrete = ocp::Discretization<CartPole, 4, 1>;

ocp::Integrator integrator_named(const std::string& name) {
  if (name == "euler") return ocp::Integrator::kEuler;
  if (name == "rk3") return ocp::Integrator::kRk3;
  if (name == "rk4") return ocp::Integrator::kRk4;
  throw py::value_error("integrator: " + name);
}

Discrete discrete(py::handle constants, double dt, const std::string& integrator) {
  const Eigen::VectorXd c = to_vector(constants, "constants", 4);
  return Discrete(CartPole{c[0], c[1], c[2], c[3]}, dt, integrator_named(integrator));
}

}  // namespace

void bind_testing_cartpole(py::module_& t) {
  t.def("cartpole_dynamics", [](py::handle constants, double dt, const std::string& integrator) {
         auto holder = std::make_shared<DynamicsHolder>();
         holder->model = std::make_shared<ocp::AutoDiffDynamics<Discrete, 4, 1>>(discrete(constants, dt, integrator));
         return holder;
       }, py::arg("constants"), py::arg("dt"), py::arg("integrator"),
       "The C++ autodiff cart-pole step; constants (mc, mp, l, g).");
  t.def("cartpole_second_order", [](py::handle constants, double dt, const std::string& integrator,
                                    py::handle x, py::handle u, py::handle w) {
         const Discrete model = discrete(constants, dt, integrator);
         const Eigen::VectorXd xv = to_vector(x, "x", 4), uv = to_vector(u, "u", 1), wv = to_vector(w, "w", 4);
         const auto out = ocp::detail::evaluate_second<4, 1, 4>(model, 0, xv, uv);
         Eigen::MatrixXd qxx = Eigen::MatrixXd::Zero(4, 4), qux = Eigen::MatrixXd::Zero(1, 4),
                         quu = Eigen::MatrixXd::Zero(1, 1);
         ocp::detail::add_weighted_hessian_blocks<4, 1, 4>(out, wv, qxx, qux, quu);
         return py::make_tuple(matrix_to_numpy(qxx), matrix_to_numpy(qux), matrix_to_numpy(quu));
       }, py::arg("constants"), py::arg("dt"), py::arg("integrator"), py::arg("x"), py::arg("u"), py::arg("w"),
       "(qxx, qux, quu) = sum_i w_i d2 x_next,i / d(x, u)^2 of the C++ step, by nested autodiff.");
  t.def("cartpole_problem", [](int horizon, double dt, const std::string& integrator, py::handle constants,
                               py::handle x0, py::handle goal, py::handle q, double r, double l1) {
         ocp::Cost stage;
         stage.set_smooth(std::make_unique<ocp::QuadraticCost>(Eigen::MatrixXd::Zero(4, 4),
                                                               Eigen::MatrixXd::Constant(1, 1, r)));
         stage.add_max_term(ocp::abs_control(0, l1));
         auto final_cost = std::make_unique<ocp::QuadraticCost>(Eigen::MatrixXd(to_vector(q, "q", 4).asDiagonal()));
         final_cost->set_state_reference(to_vector(goal, "goal", 4));
         ocp::Cost terminal;
         terminal.set_smooth(std::move(final_cost));
         return make_problem_holder(
             ocp::Problem(horizon, to_vector(x0, "x0", 4),
                          std::make_unique<ocp::AutoDiffDynamics<Discrete, 4, 1>>(discrete(constants, dt, integrator)),
                          std::move(stage), std::move(terminal)),
             "cartpole");
       }, py::arg("horizon"), py::arg("dt"), py::arg("integrator"), py::arg("constants"), py::arg("x0"),
       py::arg("goal"), py::arg("q"), py::arg("r"), py::arg("l1"),
       "The C++ cart-pole swing-up: autodiff dynamics, stage r f^2 + l1 |f|, terminal "
       "sum_i q_i (x_i - goal_i)^2.");
  t.def("needle_autodiff", [](int horizon) {
         experiments::NeedleTask task;
         task.horizon = horizon;
         task.analytic_jacobians = false;  // the step's Jacobians by automatic differentiation
         auto holder = make_problem_holder(task.problem(), "needle_autodiff");
         holder->u0 = task.initial_controls();
         holder->solver_options["tron"] = options_dict(task.tron_options());
         return holder;
       }, py::arg("horizon") = 100,
       "The needle task with its step differentiated by C++ autodiff (NeedleTask::analytic_jacobians "
       "false) and the task's TRON settings: the reference of python/bench_symbolic.py.");
}

}  // namespace tron::python
