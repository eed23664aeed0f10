// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// User-defined models from Python: ocp::Dynamics, ocp::SmoothCost and ocp::MaxTerm subclasses
// that call Python callables on NumPy arrays (holding the GIL), with derivatives the user does
// not give computed by central finite differences. A Python exception raised in a callback is
// caught in the adaptor and parked in a per-thread slot; from then on every adaptor returns NaN
// without calling Python (so the solver stops on its own numerical-error path, its state intact)
// and the solve wrapper re-raises the exception, traceback included, once solve() has returned.
#pragma once

#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <exception>
#include <memory>
#include <string>

#include "tron/ocp/cost.hpp"
#include "tron/ocp/dynamics.hpp"

namespace tron::python {

namespace py = pybind11;

/// The exception parked by a failing callback on this thread (null when none).
class CallbackError {
 public:
  static bool pending() { return static_cast<bool>(slot()); }
  /// Parks the exception being handled (first one wins: later ones are consequences).
  static void capture_current();
  /// Rethrows and clears the parked exception, if any.
  static void rethrow_if_pending();

  /// Saves the slot and clears it for the lifetime of the scope (nested solves), restores it
  /// after; call rethrow_if_pending() inside the scope to report the scope's error.
  class Scope {
   public:
    Scope();
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    std::exception_ptr saved_;
  };

 private:
  static std::exception_ptr& slot();
};

/// Runs `body` (calls back into Python) with the GIL held, parking any exception. Returns false
/// when an exception is (or already was) pending, in which case the caller fills NaNs.
template <typename Body>
bool guarded_call(Body&& body) {
  if (CallbackError::pending()) return false;
  py::gil_scoped_acquire gil;
  try {
    body();
    return true;
  } catch (...) {
    CallbackError::capture_current();
    return false;
  }
}

/// Once per outer iteration of a solve (from its iteration callback, with or without the GIL):
/// takes the GIL briefly and runs Python's pending signal handlers (PyErr_CheckSignals), so
/// that Ctrl-C raises KeyboardInterrupt promptly even while C++ runs without the GIL. Returns
/// false, with the handler's exception parked in CallbackError, when a handler raised (the
/// solve then stops at the end of its iteration). Only the main thread runs signal handlers:
/// on `main_thread` false it returns true at once, taking no lock.
bool check_python_signals(bool main_thread);

/// True when the calling thread (holding the GIL) is Python's main thread.
bool on_python_main_thread();

/// A test probe (tron._testing.gil_counts): every solve's iteration callback counts whether
/// its thread held the GIL (PyGILState_Check), so a test can tell, without relying on thread
/// scheduling, that solves of problems without Python parts run with the GIL released.
struct GilProbe {
  static void record();
  static void reset();
  static long held();
  static long released();
};

/// Finite-difference settings shared by the adaptors: relative steps h_i = step * max(1, |z_i|).
struct FiniteDifference {
  /// Step for first derivatives (central differences, error O(h^2)): cbrt(machine epsilon).
  static constexpr double kFirstStep = 6.0554544523933395e-06;
  /// Step for second derivatives from values (error O(h^2) + O(eps / h^2)): eps^(1/4).
  static constexpr double kSecondStep = 1.2207031250000000e-04;
};

/// Dynamics x_{t+1} = step(t, x, u) given in Python; jacobian(t, x, u) -> (fx (n, n), fu (n, m))
/// optional (central differences of step otherwise).
class PyDynamics final : public ocp::Dynamics {
 public:
  PyDynamics(py::object step, py::object jacobian, int state_dim, int control_dim);
  ~PyDynamics() override;
  PyDynamics(const PyDynamics& other);
  PyDynamics& operator=(const PyDynamics&) = delete;

  int state_dim() const override { return n_; }
  int control_dim() const override { return m_; }
  void step(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
            const Eigen::Ref<const Eigen::VectorXd>& u,
            Eigen::Ref<Eigen::VectorXd> x_next) const override;
  void linearize(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> x_next,
                 Eigen::Ref<Eigen::MatrixXd> fx, Eigen::Ref<Eigen::MatrixXd> fu) const override;
  std::unique_ptr<ocp::Dynamics> clone() const override;

 private:
  void call_step(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> out) const;

  py::object step_;
  py::object jacobian_;  // None: finite differences
  int n_;
  int m_;
};

/// Smooth cost f(t, x, u) given in Python; gradient(t, x, u) -> (lx (n,), lu (m,)) and
/// hessian(t, x, u) -> (lxx (n, n), lux (m, n), luu (m, m)) optional. For a terminal cost u has
/// shape (0,). Missing derivatives by central differences (of the gradient when given, else of
/// the values).
class PySmoothCost final : public ocp::SmoothCost {
 public:
  PySmoothCost(py::object value, py::object gradient, py::object hessian, bool convex_quadratic);
  ~PySmoothCost() override;
  PySmoothCost(const PySmoothCost& other);
  PySmoothCost& operator=(const PySmoothCost&) = delete;

  double value(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& u) const override;
  double add_derivatives(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> lx,
                         Eigen::Ref<Eigen::VectorXd> lu, Eigen::Ref<Eigen::MatrixXd> lxx,
                         Eigen::Ref<Eigen::MatrixXd> lux,
                         Eigen::Ref<Eigen::MatrixXd> luu) const override;
  bool is_convex_quadratic() const override { return convex_quadratic_; }
  std::unique_ptr<ocp::SmoothCost> clone() const override;

  /// The callable f (the others may be None).
  const py::object& value_callable() const { return value_; }

 private:
  py::object value_;
  py::object gradient_;
  py::object hessian_;
  bool convex_quadratic_;
};

/// A max-term max_j g_j(t, x, u) given in Python: values(t, x, u) -> (K,); jacobian(t, x, u) ->
/// (gx (K, n), gu (K, m)) and hessians(t, x, u, w) -> (lxx, lux, luu) = sum_j w_j hess g_j
/// optional (central differences otherwise; `affine` = zero Hessians).
class PyMaxTerm final : public ocp::MaxTerm {
 public:
  PyMaxTerm(py::object values, py::object jacobian, py::object hessians, int num_pieces,
            bool affine);
  ~PyMaxTerm() override;
  PyMaxTerm(const PyMaxTerm& other);
  PyMaxTerm& operator=(const PyMaxTerm&) = delete;

  int num_pieces() const override { return k_; }
  void values(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& u,
              Eigen::Ref<Eigen::VectorXd> g) const override;
  void jacobians(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> g,
                 Eigen::Ref<Eigen::MatrixXd> gx, Eigen::Ref<Eigen::MatrixXd> gu) const override;
  void add_weighted_hessians(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>& u,
                             const Eigen::Ref<const Eigen::VectorXd>& w,
                             Eigen::Ref<Eigen::MatrixXd> lxx, Eigen::Ref<Eigen::MatrixXd> lux,
                             Eigen::Ref<Eigen::MatrixXd> luu) const override;
  bool is_affine() const override { return affine_; }
  /// True for an affine 2-piece term that is w |u_i| = max(w u_i, -w u_i), w > 0, as found
  /// when the problem validated it (see validate()): ADMM then splits it like the C++ L1 terms.
  bool is_control_l1(int* control_index, double* weight) const override;
  /// Accepts every size (shapes are checked at each call); for an affine 2-piece stage term it
  /// also finds out whether the term is an L1 control term, from its values and Jacobians at
  /// (t = 0, x = 0, u = 0) (zero values, zero gx, one row i of gu equal to (w, -w), w > 0, up to
  /// a relative 1e-8 that covers finite differences) and its values at (last_step, 1, 1), which
  /// must be (w, -w). A callback that raises there makes it "not L1" (the solve reports it).
  [[nodiscard]] std::string validate(int state_dim, int control_dim, int last_step) const override;
  std::unique_ptr<ocp::MaxTerm> clone() const override;

 private:
  void call_values(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                   const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> g) const;
  // values and Jacobians, throwing what the callbacks raise (GIL held).
  void call_jacobians(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> g,
                      Eigen::Ref<Eigen::MatrixXd> gx, Eigen::Ref<Eigen::MatrixXd> gu) const;

  py::object values_;
  py::object jacobian_;
  py::object hessians_;
  int k_;
  bool affine_;
  // What validate() found: the L1 control component (-1: not an L1 term) and its weight.
  mutable int l1_index_ = -1;
  mutable double l1_weight_ = 0.0;
};

}  // namespace tron::python
