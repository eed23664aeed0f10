// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Python classes for the parts of a problem: tron.Dynamics, tron.SmoothCost, tron.MaxTerm (user
// callables) and tron.Cost (a smooth part, possibly a sum of several, plus max-terms).
#include <pybind11/stl.h>

#include <vector>

#include "arrays.hpp"
#include "callbacks.hpp"
#include "holders.hpp"
#include "tron/ocp/linear_dynamics.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/quadratic_cost.hpp"

namespace tron::python {

namespace {

/// The sum of several smooth costs (a Cost holds one smooth part).
class SumSmoothCost final : public ocp::SmoothCost {
 public:
  explicit SumSmoothCost(std::vector<std::unique_ptr<ocp::SmoothCost>> parts)
      : parts_(std::move(parts)) {}
  SumSmoothCost(const SumSmoothCost& other) : ocp::SmoothCost(other) {
    for (const auto& part : other.parts_) parts_.push_back(part->clone());
  }

  double value(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& u) const override {
    double sum = 0.0;
    for (const auto& part : parts_) sum += part->value(t, x, u);
    return sum;
  }
  double add_derivatives(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> lx,
                         Eigen::Ref<Eigen::VectorXd> lu, Eigen::Ref<Eigen::MatrixXd> lxx,
                         Eigen::Ref<Eigen::MatrixXd> lux,
                         Eigen::Ref<Eigen::MatrixXd> luu) const override {
    double sum = 0.0;
    for (const auto& part : parts_) sum += part->add_derivatives(t, x, u, lx, lu, lxx, lux, luu);
    return sum;
  }
  bool is_convex_quadratic() const override {
    for (const auto& part : parts_) {
      if (!part->is_convex_quadratic()) return false;
    }
    return true;
  }
  std::string validate(int state_dim, int control_dim, int last_step) const override {
    std::string reasons;
    for (std::size_t k = 0; k < parts_.size(); ++k) {
      const std::string reason = parts_[k]->validate(state_dim, control_dim, last_step);
      if (!reason.empty()) reasons += (reasons.empty() ? "" : "; ") + ("smooth[" + std::to_string(k) + "]: ") + reason;
    }
    return reasons;
  }
  std::unique_ptr<ocp::SmoothCost> clone() const override {
    return std::make_unique<SumSmoothCost>(*this);
  }

 private:
  std::vector<std::unique_ptr<ocp::SmoothCost>> parts_;
};

void check_callable(const py::object& f, const char* name, bool optional) {
  if (optional && f.is_none()) return;
  if (!PyCallable_Check(f.ptr())) {
    throw py::type_error(std::string(name) + ": expected a callable, got " +
                         std::string(py::str(py::type::of(f).attr("__name__"))));
  }
}

std::shared_ptr<MaxTermHolder> wrap_term(std::unique_ptr<ocp::MaxTerm> term) {
  auto holder = std::make_shared<MaxTermHolder>();
  holder->term = std::move(term);
  return holder;
}

std::vector<std::shared_ptr<MaxTermHolder>> wrap_terms(std::vector<std::unique_ptr<ocp::MaxTerm>> terms) {
  std::vector<std::shared_ptr<MaxTermHolder>> out;
  for (auto& term : terms) out.push_back(wrap_term(std::move(term)));
  return out;
}

// An optional (rows x cols) matrix argument: None -> empty.
Eigen::MatrixXd optional_matrix(py::handle value, const char* name, Eigen::Index rows, Eigen::Index cols) {
  return value.is_none() ? Eigen::MatrixXd() : to_matrix(value, name, rows, cols);
}

void bind_cpp_models(py::module_& m) {
  m.def("LinearDynamics", [](py::handle A, py::handle B, py::handle c) {
          const Eigen::MatrixXd a = to_matrix(A, "A", kAnySize, kAnySize);
          const Eigen::MatrixXd b = to_matrix(B, "B", a.rows(), kAnySize);
          const Eigen::VectorXd cv = c.is_none() ? Eigen::VectorXd() : to_vector(c, "c", a.rows());
          auto holder = std::make_shared<DynamicsHolder>();
          holder->model = std::make_shared<ocp::LinearDynamics>(a, b, cv);
          return holder;
        }, py::arg("A"), py::arg("B"), py::arg("c") = py::none(),
        "C++ linear dynamics x_{t+1} = A x_t + B u_t + c: A (n, n), B (n, m), c (n,) or None.");
  m.def("QuadraticCost", [](py::handle Q, py::handle R, py::handle x_ref, py::handle u_ref, double scale) {
          const Eigen::MatrixXd q = to_matrix(Q, "Q", kAnySize, kAnySize);
          std::unique_ptr<ocp::QuadraticCost> cost;
          if (R.is_none()) {
            cost = std::make_unique<ocp::QuadraticCost>(q);
          } else {
            cost = std::make_unique<ocp::QuadraticCost>(q, to_matrix(R, "R", kAnySize, kAnySize));
          }
          if (!x_ref.is_none()) cost->set_state_reference(to_vector(x_ref, "x_ref", q.rows()));
          if (!u_ref.is_none()) cost->set_control_reference(to_vector(u_ref, "u_ref", cost->control_dim()));
          cost->set_scale(scale);
          auto holder = std::make_shared<SmoothCostHolder>();
          holder->cost = std::move(cost);
          return holder;
        }, py::arg("Q"), py::arg("R") = py::none(), py::arg("x_ref") = py::none(),
        py::arg("u_ref") = py::none(), py::arg("scale") = 1.0,
        "C++ quadratic cost scale * [(x-x_ref)'Q(x-x_ref) + (u-u_ref)'R(u-u_ref)] (R=None: terminal).");
  m.def("AffineMaxTerm", [](py::handle ax, py::handle au, py::handle b) {
          const Eigen::VectorXd bv = to_vector(b, "b", kAnySize);
          const Eigen::MatrixXd axm = optional_matrix(ax, "ax", bv.size(), kAnySize);
          const Eigen::MatrixXd aum = optional_matrix(au, "au", bv.size(), kAnySize);
          return wrap_term(std::make_unique<ocp::AffineMaxTerm>(
              axm.size() ? Eigen::MatrixXd(axm.transpose()) : Eigen::MatrixXd(0, bv.size()),
              aum.size() ? Eigen::MatrixXd(aum.transpose()) : Eigen::MatrixXd(0, bv.size()), bv));
        }, py::arg("ax"), py::arg("au"), py::arg("b"),
        "C++ max_j (ax[j] @ x + au[j] @ u + b[j]): ax (K, n) or None, au (K, m) or None (terminal), b (K,).");
  m.def("abs_control", [](int index, double weight) { return wrap_term(ocp::abs_control(index, weight)); },
        py::arg("index"), py::arg("weight") = 1.0, "C++ max-term weight * |u[index]|.");
  m.def("abs_state", [](int index, double weight) { return wrap_term(ocp::abs_state(index, weight)); },
        py::arg("index"), py::arg("weight") = 1.0, "C++ max-term weight * |x[index]|.");
  m.def("l1_controls", [](py::handle weights) {
          return wrap_terms(ocp::l1_controls(to_vector(weights, "weights", kAnySize)));
        }, py::arg("weights"), "C++ max-terms sum_i weights[i] |u[i]| (one per non-zero weight), a list.");
  m.def("l1_states", [](py::handle weights) {
          return wrap_terms(ocp::l1_states(to_vector(weights, "weights", kAnySize)));
        }, py::arg("weights"), "C++ max-terms sum_i weights[i] |x[i]|, a list.");
  m.def("hinge", [](py::handle ax, py::handle au, double b, double weight) {
          const Eigen::VectorXd axv = ax.is_none() ? Eigen::VectorXd() : to_vector(ax, "ax", kAnySize);
          const Eigen::VectorXd auv = au.is_none() ? Eigen::VectorXd() : to_vector(au, "au", kAnySize);
          return wrap_term(ocp::hinge(axv, auv, b, weight));
        }, py::arg("ax"), py::arg("au"), py::arg("b") = 0.0, py::arg("weight") = 1.0,
        "C++ max-term weight * max(0, ax @ x + au @ u + b).");
}

}  // namespace

void bind_models(py::module_& m) {
  py::class_<DynamicsHolder, std::shared_ptr<DynamicsHolder>>(m, "Dynamics", R"doc(
Discrete dynamics x_{t+1} = step(t, x, u) written in Python.

step(t, x, u) -> (n,) array; x is (n,), u is (m,). jacobian(t, x, u) -> (fx (n, n), fu (n, m))
is optional: without it the Jacobians are computed by central finite differences (2(n+m) extra
calls of step per linearisation: slower and less exact than the C++ models' autodiff).)doc")
      .def(py::init([](py::object step, int state_dim, int control_dim, py::object jacobian) {
             check_callable(step, "step", false);
             check_callable(jacobian, "jacobian", true);
             if (state_dim < 1) throw py::value_error("state_dim: must be >= 1, got " + std::to_string(state_dim));
             if (control_dim < 1) throw py::value_error("control_dim: must be >= 1, got " + std::to_string(control_dim));
             auto holder = std::make_shared<DynamicsHolder>();
             holder->model = std::make_shared<PyDynamics>(step, jacobian, state_dim, control_dim);
             holder->python = true;
             return holder;
           }),
           py::arg("step"), py::arg("state_dim"), py::arg("control_dim"),
           py::arg("jacobian") = py::none())
      .def_property_readonly("state_dim", [](const DynamicsHolder& d) { return d.model->state_dim(); })
      .def_property_readonly("control_dim", [](const DynamicsHolder& d) { return d.model->control_dim(); })
      .def_property_readonly("is_python", [](const DynamicsHolder& d) { return d.python; })
      .def("step", [](const DynamicsHolder& d, int t, py::handle x, py::handle u) {
             const Eigen::VectorXd xv = to_vector(x, "x", d.model->state_dim());
             const Eigen::VectorXd uv = to_vector(u, "u", d.model->control_dim());
             Eigen::VectorXd next(d.model->state_dim());
             CallbackError::Scope scope;
             d.model->step(t, xv, uv, next);
             CallbackError::rethrow_if_pending();
             return vector_to_numpy(next);
           }, py::arg("t"), py::arg("x"), py::arg("u"), "x_{t+1} (n,) from x (n,) and u (m,).")
      .def("linearize", [](const DynamicsHolder& d, int t, py::handle x, py::handle u) {
             const int n = d.model->state_dim(), mu = d.model->control_dim();
             const Eigen::VectorXd xv = to_vector(x, "x", n);
             const Eigen::VectorXd uv = to_vector(u, "u", mu);
             Eigen::VectorXd next(n);
             Eigen::MatrixXd fx(n, n), fu(n, mu);
             CallbackError::Scope scope;
             d.model->linearize(t, xv, uv, next, fx, fu);
             CallbackError::rethrow_if_pending();
             return py::make_tuple(vector_to_numpy(next), matrix_to_numpy(fx), matrix_to_numpy(fu));
           }, py::arg("t"), py::arg("x"), py::arg("u"),
           "(x_next (n,), fx (n, n), fu (n, m)): the step and its Jacobians (as the solvers see them).")
      .def_property_readonly("has_second_order", [](const DynamicsHolder& d) { return d.model->has_second_order(); },
                             "True when the dynamics give second derivatives (DDP: second_order_dynamics).")
      .def("second_order", [](const DynamicsHolder& d, int t, py::handle x, py::handle u, py::handle w) {
             const int n = d.model->state_dim(), mu = d.model->control_dim();
             if (!d.model->has_second_order()) {
               throw py::value_error("second_order: these dynamics give no second derivatives");
             }
             const Eigen::VectorXd xv = to_vector(x, "x", n), uv = to_vector(u, "u", mu), wv = to_vector(w, "w", n);
             Eigen::MatrixXd qxx = Eigen::MatrixXd::Zero(n, n), qux = Eigen::MatrixXd::Zero(mu, n),
                             quu = Eigen::MatrixXd::Zero(mu, mu);
             CallbackError::Scope scope;
             d.model->add_second_order(t, xv, uv, wv, qxx, qux, quu);
             CallbackError::rethrow_if_pending();
             return py::make_tuple(matrix_to_numpy(qxx), matrix_to_numpy(qux), matrix_to_numpy(quu));
           }, py::arg("t"), py::arg("x"), py::arg("u"), py::arg("w"),
           "(qxx (n, n), qux (m, n), quu (m, m)) = sum_i w_i d2 x_next,i / d(x, u)^2, as DDP adds it.");

  py::class_<SmoothCostHolder, std::shared_ptr<SmoothCostHolder>>(m, "SmoothCost", R"doc(
A smooth cost f(t, x, u) -> float written in Python (for a terminal cost u has shape (0,)).

gradient(t, x, u) -> (lx (n,), lu (m,)) and hessian(t, x, u) -> (lxx (n, n), lux (m, n),
luu (m, m)) are optional; missing ones are computed by central finite differences (of the
gradient when it is given, else of the values). convex_quadratic=True declares f a convex
quadratic (lets TRON certify optimality on linear problems).)doc")
      .def(py::init([](py::object value, py::object gradient, py::object hessian, bool convex_quadratic) {
             check_callable(value, "value", false);
             check_callable(gradient, "gradient", true);
             check_callable(hessian, "hessian", true);
             auto holder = std::make_shared<SmoothCostHolder>();
             holder->cost = std::make_shared<PySmoothCost>(value, gradient, hessian, convex_quadratic);
             holder->python = true;
             return holder;
           }),
           py::arg("value"), py::arg("gradient") = py::none(), py::arg("hessian") = py::none(),
           py::arg("convex_quadratic") = false)
      .def_property_readonly("is_python", [](const SmoothCostHolder& c) { return c.python; })
      .def("value", [](const SmoothCostHolder& c, int t, py::handle x, py::handle u) {
             const Eigen::VectorXd xv = to_vector(x, "x", kAnySize);
             const Eigen::VectorXd uv = to_vector(u, "u", kAnySize);
             CallbackError::Scope scope;
             const double f = c.cost->value(t, xv, uv);
             CallbackError::rethrow_if_pending();
             return f;
           }, py::arg("t"), py::arg("x"), py::arg("u"))
      .def("derivatives", [](const SmoothCostHolder& c, int t, py::handle x, py::handle u) {
             const Eigen::VectorXd xv = to_vector(x, "x", kAnySize);
             const Eigen::VectorXd uv = to_vector(u, "u", kAnySize);
             const Eigen::Index n = xv.size(), mu = uv.size();
             Eigen::VectorXd lx = Eigen::VectorXd::Zero(n), lu = Eigen::VectorXd::Zero(mu);
             Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(n, n), lux = Eigen::MatrixXd::Zero(mu, n),
                             luu = Eigen::MatrixXd::Zero(mu, mu);
             CallbackError::Scope scope;
             const double f = c.cost->add_derivatives(t, xv, uv, lx, lu, lxx, lux, luu);
             CallbackError::rethrow_if_pending();
             py::dict out;
             out["value"] = f;
             out["lx"] = vector_to_numpy(lx);
             out["lu"] = vector_to_numpy(lu);
             out["lxx"] = matrix_to_numpy(lxx);
             out["lux"] = matrix_to_numpy(lux);
             out["luu"] = matrix_to_numpy(luu);
             return out;
           }, py::arg("t"), py::arg("x"), py::arg("u"),
           "Value and derivatives as the solvers see them: dict value, lx, lu, lxx, lux, luu.");

  py::class_<MaxTermHolder, std::shared_ptr<MaxTermHolder>>(m, "MaxTerm", R"doc(
A max-term max_j g_j(t, x, u), j = 1..K (K = num_pieces >= 2), written in Python.

values(t, x, u) -> (K,) piece values. jacobian(t, x, u) -> (gx (K, n), gu (K, m)) (row j =
gradient of piece j) and hessians(t, x, u, w) -> (lxx, lux, luu) = sum_j w_j hess g_j are
optional: missing ones are computed by central finite differences. affine=True declares every
piece affine (no Hessians are computed).)doc")
      .def(py::init([](py::object values, int num_pieces, py::object jacobian, py::object hessians,
                       bool affine) {
             check_callable(values, "values", false);
             check_callable(jacobian, "jacobian", true);
             check_callable(hessians, "hessians", true);
             if (num_pieces < 2) {
               throw py::value_error("num_pieces: a max-term needs at least 2 pieces, got " +
                                     std::to_string(num_pieces));
             }
             auto holder = std::make_shared<MaxTermHolder>();
             holder->term = std::make_shared<PyMaxTerm>(values, jacobian, hessians, num_pieces, affine);
             holder->python = true;
             return holder;
           }),
           py::arg("values"), py::arg("num_pieces"), py::arg("jacobian") = py::none(),
           py::arg("hessians") = py::none(), py::arg("affine") = false)
      .def_property_readonly("num_pieces", [](const MaxTermHolder& h) { return h.term->num_pieces(); })
      .def_property_readonly("is_python", [](const MaxTermHolder& h) { return h.python; })
      .def("values", [](const MaxTermHolder& h, int t, py::handle x, py::handle u) {
             const Eigen::VectorXd xv = to_vector(x, "x", kAnySize);
             const Eigen::VectorXd uv = to_vector(u, "u", kAnySize);
             Eigen::VectorXd g(h.term->num_pieces());
             CallbackError::Scope scope;
             h.term->values(t, xv, uv, g);
             CallbackError::rethrow_if_pending();
             return vector_to_numpy(g);
           }, py::arg("t"), py::arg("x"), py::arg("u"))
      .def("jacobians", [](const MaxTermHolder& h, int t, py::handle x, py::handle u) {
             const Eigen::VectorXd xv = to_vector(x, "x", kAnySize);
             const Eigen::VectorXd uv = to_vector(u, "u", kAnySize);
             const int k = h.term->num_pieces();
             Eigen::VectorXd g(k);
             Eigen::MatrixXd gx(xv.size(), k), gu(uv.size(), k);
             CallbackError::Scope scope;
             h.term->jacobians(t, xv, uv, g, gx, gu);
             CallbackError::rethrow_if_pending();
             return py::make_tuple(vector_to_numpy(g), matrix_to_numpy(gx.transpose()),
                                   matrix_to_numpy(gu.transpose()));
           }, py::arg("t"), py::arg("x"), py::arg("u"),
           "(g (K,), gx (K, n), gu (K, m)) as the solvers see them.")
      .def("weighted_hessians", [](const MaxTermHolder& h, int t, py::handle x, py::handle u, py::handle w) {
             const Eigen::VectorXd xv = to_vector(x, "x", kAnySize);
             const Eigen::VectorXd uv = to_vector(u, "u", kAnySize);
             const Eigen::VectorXd wv = to_vector(w, "w", h.term->num_pieces());
             const Eigen::Index n = xv.size(), mu = uv.size();
             Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(n, n), lux = Eigen::MatrixXd::Zero(mu, n),
                             luu = Eigen::MatrixXd::Zero(mu, mu);
             CallbackError::Scope scope;
             h.term->add_weighted_hessians(t, xv, uv, wv, lxx, lux, luu);
             CallbackError::rethrow_if_pending();
             return py::make_tuple(matrix_to_numpy(lxx), matrix_to_numpy(lux), matrix_to_numpy(luu));
           }, py::arg("t"), py::arg("x"), py::arg("u"), py::arg("w"),
           "(lxx, lux, luu) = sum_j w_j hess g_j as the solvers see them.");

  py::class_<CostHolder, std::shared_ptr<CostHolder>>(m, "Cost", R"doc(
A stage or terminal cost: a smooth part (a SmoothCost, a list of them summed, or None) plus
max-terms (a list of MaxTerm).)doc")
      .def(py::init([](py::object smooth, std::vector<std::shared_ptr<MaxTermHolder>> max_terms) {
             auto holder = std::make_shared<CostHolder>();
             std::vector<std::shared_ptr<SmoothCostHolder>> parts;
             if (py::isinstance<SmoothCostHolder>(smooth)) {
               parts.push_back(smooth.cast<std::shared_ptr<SmoothCostHolder>>());
             } else if (!smooth.is_none()) {
               try {
                 parts = smooth.cast<std::vector<std::shared_ptr<SmoothCostHolder>>>();
               } catch (const py::cast_error&) {
                 throw py::type_error("smooth: expected a SmoothCost, a list of them or None");
               }
             }
             for (const auto& part : parts) {
               if (!part) throw py::type_error("smooth: None in the list of smooth costs");
               holder->python = holder->python || part->python;
             }
             if (parts.size() == 1) {
               holder->cost.set_smooth(parts[0]->cost->clone());
             } else if (parts.size() > 1) {
               std::vector<std::unique_ptr<ocp::SmoothCost>> clones;
               for (const auto& part : parts) clones.push_back(part->cost->clone());
               holder->cost.set_smooth(std::make_unique<SumSmoothCost>(std::move(clones)));
             }
             for (const auto& term : max_terms) {
               if (!term) throw py::type_error("max_terms: None in the list of max-terms");
               holder->cost.add_max_term(term->term->clone());
               holder->python = holder->python || term->python;
             }
             return holder;
           }),
           py::arg("smooth") = py::none(),
           py::arg("max_terms") = std::vector<std::shared_ptr<MaxTermHolder>>{})
      .def_property_readonly("num_max_terms", [](const CostHolder& c) { return c.cost.num_max_terms(); })
      .def_property_readonly("has_smooth", [](const CostHolder& c) { return c.cost.smooth() != nullptr; })
      .def_property_readonly("is_python", [](const CostHolder& c) { return c.python; });

  bind_cpp_models(m);
}

}  // namespace tron::python
