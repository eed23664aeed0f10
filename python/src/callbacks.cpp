// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Python-callable dynamics, smooth costs and max-terms, with central finite differences for the
// derivatives the user leaves out. Every entry point holds the GIL while it calls Python and
// parks exceptions (see callbacks.hpp) instead of throwing them through a solver.
#include "callbacks.hpp"

#include <atomic>
#include <cmath>
#include <limits>
#include <utility>

#include "arrays.hpp"

namespace tron::python {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;
using ConstRef = Eigen::Ref<const Eigen::VectorXd>;

py::array_t<double> np(const ConstRef& v) { return vector_to_numpy(v); }

// The k-th element of a tuple/list `result` returned by `what`, which must have `count` entries.
py::object element(const py::object& result, int k, int count, const std::string& what) {
  if (!py::isinstance<py::sequence>(result) || py::isinstance<py::str>(result) ||
      py::len(result) != static_cast<size_t>(count)) {
    throw py::value_error(what + " must return a tuple of " + std::to_string(count) +
                          " arrays, got " + std::string(py::repr(result)));
  }
  return result[py::int_(k)];
}

// The thread ident of Python's main thread (threading.main_thread().ident), looked up once.
unsigned long main_thread_ident() {
  static const unsigned long ident =
      py::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>();
  return ident;
}

double step_size(double base, double z) { return base * std::max(1.0, std::abs(z)); }

// Central-difference Jacobian (rows x d) of z -> out (rows) around z.
template <typename F>
void jacobian_by_differences(F&& f, const Vec& z, Eigen::Index rows, Mat& jac) {
  jac.resize(rows, z.size());
  Vec zp = z;
  Vec plus(rows), minus(rows);
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    const double h = step_size(FiniteDifference::kFirstStep, z(i));
    zp(i) = z(i) + h;
    f(zp, plus);
    zp(i) = z(i) - h;
    f(zp, minus);
    zp(i) = z(i);
    jac.col(i) = (plus - minus) / (2.0 * h);
  }
}

// Central-difference Hessian (d x d, symmetric) of a scalar function from its values, f0 = f(z).
template <typename F>
void hessian_from_values(F&& f, const Vec& z, double f0, Mat& hess) {
  const Eigen::Index d = z.size();
  hess.resize(d, d);
  Vec h(d);
  for (Eigen::Index i = 0; i < d; ++i) h(i) = step_size(FiniteDifference::kSecondStep, z(i));
  Vec zp = z;
  for (Eigen::Index i = 0; i < d; ++i) {
    zp(i) = z(i) + h(i);
    const double fp = f(zp);
    zp(i) = z(i) - h(i);
    const double fm = f(zp);
    zp(i) = z(i);
    hess(i, i) = (fp - 2.0 * f0 + fm) / (h(i) * h(i));
    for (Eigen::Index j = 0; j < i; ++j) {
      double s = 0.0;
      for (int si = -1; si <= 1; si += 2) {
        for (int sj = -1; sj <= 1; sj += 2) {
          zp(i) = z(i) + si * h(i);
          zp(j) = z(j) + sj * h(j);
          s += si * sj * f(zp);
        }
      }
      zp(i) = z(i);
      zp(j) = z(j);
      hess(i, j) = hess(j, i) = s / (4.0 * h(i) * h(j));
    }
  }
}

Vec stack(const ConstRef& x, const ConstRef& u) {
  Vec z(x.size() + u.size());
  z << x, u;
  return z;
}

// Floating-point errors of NumPy (overflow, invalid, divide) ignored for the lifetime of the
// object, the previous settings restored after: a trial point of the line search may overflow
// in a user's model, which then returns inf or NaN and the solver rejects the trial; warning
// about it would flood stderr once per call. (NumPy keeps these settings per thread.)
class QuietNumpy {
 public:
  QuietNumpy() : seterr_(numpy_seterr()) { previous_ = seterr_(py::arg("all") = "ignore"); }
  ~QuietNumpy() {
    try {
      seterr_(**previous_);
    } catch (...) {  // restoring cannot fail in practice; never throw from a destructor
    }
  }
  QuietNumpy(const QuietNumpy&) = delete;
  QuietNumpy& operator=(const QuietNumpy&) = delete;

 private:
  static py::object numpy_seterr() { return py::module_::import("numpy").attr("seterr"); }
  py::object seterr_;
  py::object previous_;
};

// guarded_call for a model callback (the GIL is held inside): NumPy's floating-point warnings
// are silenced during it (QuietNumpy).
template <typename Body>
bool model_call(Body&& body) {
  return guarded_call([&] {
    QuietNumpy quiet;
    body();
  });
}

// Copies a py::object member under the GIL (copy constructors of the adaptors).
py::object copy_under_gil(const py::object& o) { return o; }

// Drops references under the GIL (destructors may run without it, e.g. in a GIL-free solve's
// temporary problem copy); a no-op after the interpreter has shut down.
template <typename... Objects>
void release_under_gil(Objects&... objects) {
  if (!Py_IsInitialized()) {
    (objects.release(), ...);
    return;
  }
  py::gil_scoped_acquire gil;
  ((objects = py::object()), ...);
}

}  // namespace

// ---------------------------------------------------------------------------- CallbackError

std::exception_ptr& CallbackError::slot() {
  thread_local std::exception_ptr error;
  return error;
}

void CallbackError::capture_current() {
  if (!slot()) slot() = std::current_exception();
}

void CallbackError::rethrow_if_pending() {
  if (!slot()) return;
  std::exception_ptr error = std::exchange(slot(), nullptr);
  std::rethrow_exception(error);
}

CallbackError::Scope::Scope() : saved_(std::exchange(slot(), nullptr)) {}

CallbackError::Scope::~Scope() { slot() = std::exchange(saved_, nullptr); }

// ---------------------------------------------------------------------------- signals, probe

bool on_python_main_thread() {
  return PyGILState_Check() && PyThread_get_thread_ident() == main_thread_ident();
}

bool check_python_signals(bool main_thread) {
  if (!main_thread) return true;
  if (CallbackError::pending()) return false;
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() == 0) return true;
  try {
    throw py::error_already_set();
  } catch (...) {
    CallbackError::capture_current();
  }
  return false;
}

namespace {
std::atomic<long> g_gil_held{0};
std::atomic<long> g_gil_released{0};
}  // namespace

void GilProbe::record() { (PyGILState_Check() ? g_gil_held : g_gil_released).fetch_add(1); }
void GilProbe::reset() {
  g_gil_held.store(0);
  g_gil_released.store(0);
}
long GilProbe::held() { return g_gil_held.load(); }
long GilProbe::released() { return g_gil_released.load(); }

// ---------------------------------------------------------------------------- PyDynamics

PyDynamics::PyDynamics(py::object step, py::object jacobian, int state_dim, int control_dim)
    : step_(std::move(step)), jacobian_(std::move(jacobian)), n_(state_dim), m_(control_dim) {}

PyDynamics::PyDynamics(const PyDynamics& other) : ocp::Dynamics(other), n_(other.n_), m_(other.m_) {
  py::gil_scoped_acquire gil;
  step_ = copy_under_gil(other.step_);
  jacobian_ = copy_under_gil(other.jacobian_);
}

PyDynamics::~PyDynamics() { release_under_gil(step_, jacobian_); }

std::unique_ptr<ocp::Dynamics> PyDynamics::clone() const {
  return std::make_unique<PyDynamics>(*this);
}

void PyDynamics::call_step(int t, const ConstRef& x, const ConstRef& u,
                           Eigen::Ref<Eigen::VectorXd> out) const {
  out = to_vector(step_(t, np(x), np(u)), "Dynamics.step() result", n_, false);
}

void PyDynamics::step(int t, const ConstRef& x, const ConstRef& u,
                      Eigen::Ref<Eigen::VectorXd> x_next) const {
  if (!model_call([&] { call_step(t, x, u, x_next); })) x_next.setConstant(kNaN);
}

void PyDynamics::linearize(int t, const ConstRef& x, const ConstRef& u,
                           Eigen::Ref<Eigen::VectorXd> x_next, Eigen::Ref<Eigen::MatrixXd> fx,
                           Eigen::Ref<Eigen::MatrixXd> fu) const {
  const bool ok = model_call([&] {
    call_step(t, x, u, x_next);
    if (!jacobian_.is_none()) {
      const py::object r = jacobian_(t, np(x), np(u));
      fx = to_matrix(element(r, 0, 2, "Dynamics.jacobian()"), "Dynamics.jacobian() fx", n_, n_,
                     false);
      fu = to_matrix(element(r, 1, 2, "Dynamics.jacobian()"), "Dynamics.jacobian() fu", n_, m_,
                     false);
      return;
    }
    const Vec z = stack(x, u);
    Mat jac;
    jacobian_by_differences(
        [&](const Vec& zp, Vec& out) { call_step(t, zp.head(n_), zp.tail(m_), out); }, z, n_, jac);
    fx = jac.leftCols(n_);
    fu = jac.rightCols(m_);
  });
  if (!ok) {
    x_next.setConstant(kNaN);
    fx.setConstant(kNaN);
    fu.setConstant(kNaN);
  }
}

// ---------------------------------------------------------------------------- PySmoothCost

PySmoothCost::PySmoothCost(py::object value, py::object gradient, py::object hessian,
                           bool convex_quadratic)
    : value_(std::move(value)),
      gradient_(std::move(gradient)),
      hessian_(std::move(hessian)),
      convex_quadratic_(convex_quadratic) {}

PySmoothCost::PySmoothCost(const PySmoothCost& other)
    : ocp::SmoothCost(other), convex_quadratic_(other.convex_quadratic_) {
  py::gil_scoped_acquire gil;
  value_ = copy_under_gil(other.value_);
  gradient_ = copy_under_gil(other.gradient_);
  hessian_ = copy_under_gil(other.hessian_);
}

PySmoothCost::~PySmoothCost() { release_under_gil(value_, gradient_, hessian_); }

std::unique_ptr<ocp::SmoothCost> PySmoothCost::clone() const {
  return std::make_unique<PySmoothCost>(*this);
}

double PySmoothCost::value(int t, const ConstRef& x, const ConstRef& u) const {
  double f = kNaN;
  model_call([&] { f = py::float_(value_(t, np(x), np(u))); });
  return f;
}

double PySmoothCost::add_derivatives(int t, const ConstRef& x, const ConstRef& u,
                                     Eigen::Ref<Eigen::VectorXd> lx, Eigen::Ref<Eigen::VectorXd> lu,
                                     Eigen::Ref<Eigen::MatrixXd> lxx,
                                     Eigen::Ref<Eigen::MatrixXd> lux,
                                     Eigen::Ref<Eigen::MatrixXd> luu) const {
  const Eigen::Index n = x.size();
  const Eigen::Index m = u.size();
  double f0 = kNaN;
  const bool ok = model_call([&] {
    auto f = [&](const Vec& z) -> double {
      return py::float_(value_(t, np(z.head(n)), np(z.tail(m))));
    };
    auto gradient = [&](const Vec& z, Vec& out) {
      const py::object r = gradient_(t, np(z.head(n)), np(z.tail(m)));
      out.resize(n + m);
      out.head(n) = to_vector(element(r, 0, 2, "SmoothCost.gradient()"),
                              "SmoothCost.gradient() lx", n, false);
      const py::object r_u = element(r, 1, 2, "SmoothCost.gradient()");
      if (m > 0 || !r_u.is_none()) {
        out.tail(m) = to_vector(r_u, "SmoothCost.gradient() lu", m, false);
      }
    };
    const Vec z = stack(x, u);
    f0 = f(z);
    Vec grad;
    if (!gradient_.is_none()) {
      gradient(z, grad);
    } else {
      Mat row;
      jacobian_by_differences([&](const Vec& zp, Vec& out) { out(0) = f(zp); }, z, 1, row);
      grad = row.row(0).transpose();
    }
    Mat hess;
    if (!hessian_.is_none()) {
      const py::object r = hessian_(t, np(x), np(u));
      hess.resize(n + m, n + m);
      hess.topLeftCorner(n, n) = to_matrix(element(r, 0, 3, "SmoothCost.hessian()"),
                                           "SmoothCost.hessian() lxx", n, n, false);
      if (m > 0) {
        hess.bottomLeftCorner(m, n) = to_matrix(element(r, 1, 3, "SmoothCost.hessian()"),
                                                "SmoothCost.hessian() lux", m, n, false);
        hess.bottomRightCorner(m, m) = to_matrix(element(r, 2, 3, "SmoothCost.hessian()"),
                                                 "SmoothCost.hessian() luu", m, m, false);
      }
    } else if (!gradient_.is_none()) {
      jacobian_by_differences(gradient, z, n + m, hess);
      hess = (0.5 * (hess + hess.transpose())).eval();
    } else {
      hessian_from_values(f, z, f0, hess);
    }
    lx += grad.head(n);
    lu += grad.tail(m);
    lxx += hess.topLeftCorner(n, n);
    lux += hess.bottomLeftCorner(m, n);
    luu += hess.bottomRightCorner(m, m);
  });
  if (!ok) {
    lx.setConstant(kNaN);
    lu.setConstant(kNaN);
    lxx.setConstant(kNaN);
    lux.setConstant(kNaN);
    luu.setConstant(kNaN);
    return kNaN;
  }
  return f0;
}

// ---------------------------------------------------------------------------- PyMaxTerm

PyMaxTerm::PyMaxTerm(py::object values, py::object jacobian, py::object hessians, int num_pieces,
                     bool affine)
    : values_(std::move(values)),
      jacobian_(std::move(jacobian)),
      hessians_(std::move(hessians)),
      k_(num_pieces),
      affine_(affine) {}

PyMaxTerm::PyMaxTerm(const PyMaxTerm& other)
    : ocp::MaxTerm(other),
      k_(other.k_),
      affine_(other.affine_),
      l1_index_(other.l1_index_),
      l1_weight_(other.l1_weight_) {
  py::gil_scoped_acquire gil;
  values_ = copy_under_gil(other.values_);
  jacobian_ = copy_under_gil(other.jacobian_);
  hessians_ = copy_under_gil(other.hessians_);
}

PyMaxTerm::~PyMaxTerm() { release_under_gil(values_, jacobian_, hessians_); }

std::unique_ptr<ocp::MaxTerm> PyMaxTerm::clone() const { return std::make_unique<PyMaxTerm>(*this); }

void PyMaxTerm::call_values(int t, const ConstRef& x, const ConstRef& u,
                            Eigen::Ref<Eigen::VectorXd> g) const {
  g = to_vector(values_(t, np(x), np(u)), "MaxTerm.values() result", k_, false);
}

void PyMaxTerm::values(int t, const ConstRef& x, const ConstRef& u,
                       Eigen::Ref<Eigen::VectorXd> g) const {
  if (!model_call([&] { call_values(t, x, u, g); })) g.setConstant(kNaN);
}

void PyMaxTerm::call_jacobians(int t, const ConstRef& x, const ConstRef& u,
                               Eigen::Ref<Eigen::VectorXd> g, Eigen::Ref<Eigen::MatrixXd> gx,
                               Eigen::Ref<Eigen::MatrixXd> gu) const {
  const Eigen::Index n = x.size();
  const Eigen::Index m = u.size();
  call_values(t, x, u, g);
  if (!jacobian_.is_none()) {
    const py::object r = jacobian_(t, np(x), np(u));
    gx = to_matrix(element(r, 0, 2, "MaxTerm.jacobian()"), "MaxTerm.jacobian() gx", k_, n, false)
             .transpose();
    const py::object r_u = element(r, 1, 2, "MaxTerm.jacobian()");
    if (m > 0 || !r_u.is_none()) {
      gu = to_matrix(r_u, "MaxTerm.jacobian() gu", k_, m, false).transpose();
    }
    return;
  }
  const Vec z = stack(x, u);
  Mat jac;
  jacobian_by_differences(
      [&](const Vec& zp, Vec& out) { call_values(t, zp.head(n), zp.tail(m), out); }, z, k_, jac);
  gx = jac.leftCols(n).transpose();
  gu = jac.rightCols(m).transpose();
}

void PyMaxTerm::jacobians(int t, const ConstRef& x, const ConstRef& u,
                          Eigen::Ref<Eigen::VectorXd> g, Eigen::Ref<Eigen::MatrixXd> gx,
                          Eigen::Ref<Eigen::MatrixXd> gu) const {
  if (!model_call([&] { call_jacobians(t, x, u, g, gx, gu); })) {
    g.setConstant(kNaN);
    gx.setConstant(kNaN);
    gu.setConstant(kNaN);
  }
}

bool PyMaxTerm::is_control_l1(int* control_index, double* weight) const {
  if (l1_index_ < 0) return false;
  if (control_index) *control_index = l1_index_;
  if (weight) *weight = l1_weight_;
  return true;
}

std::string PyMaxTerm::validate(int state_dim, int control_dim, int last_step) const {
  l1_index_ = -1;
  if (!affine_ || k_ != 2 || control_dim == 0) return {};
  py::gil_scoped_acquire gil;
  try {
    const Vec x = Vec::Zero(state_dim), u = Vec::Zero(control_dim);
    Vec g(2);
    Mat gx(state_dim, 2), gu(control_dim, 2);
    call_jacobians(0, x, u, g, gx, gu);
    const double scale = gu.cwiseAbs().maxCoeff();
    if (!(scale > 0.0) || !std::isfinite(scale)) return {};
    const double tol = 1e-8 * scale;
    if (g.cwiseAbs().maxCoeff() > tol || (state_dim > 0 && gx.cwiseAbs().maxCoeff() > tol)) {
      return {};
    }
    int found = -1;
    for (int i = 0; i < control_dim; ++i) {
      if (std::abs(gu(i, 0)) <= tol && std::abs(gu(i, 1)) <= tol) continue;
      if (found >= 0 || !(gu(i, 0) > tol) || std::abs(gu(i, 0) + gu(i, 1)) > tol) return {};
      found = i;
    }
    if (found < 0) return {};
    const double w = 0.5 * (gu(found, 0) - gu(found, 1));
    call_values(last_step, Vec::Ones(state_dim), Vec::Ones(control_dim), g);
    if (std::abs(g(0) - w) > tol || std::abs(g(1) + w) > tol) return {};
    l1_index_ = found;
    l1_weight_ = w;
  } catch (...) {
    l1_index_ = -1;  // the solve calls the term again and reports the error there
  }
  return {};
}

void PyMaxTerm::add_weighted_hessians(int t, const ConstRef& x, const ConstRef& u,
                                      const ConstRef& w, Eigen::Ref<Eigen::MatrixXd> lxx,
                                      Eigen::Ref<Eigen::MatrixXd> lux,
                                      Eigen::Ref<Eigen::MatrixXd> luu) const {
  if (affine_) return;
  const Eigen::Index n = x.size();
  const Eigen::Index m = u.size();
  const bool ok = model_call([&] {
    Mat hess;
    if (!hessians_.is_none()) {
      const py::object r = hessians_(t, np(x), np(u), np(w));
      hess.resize(n + m, n + m);
      hess.topLeftCorner(n, n) = to_matrix(element(r, 0, 3, "MaxTerm.hessians()"),
                                           "MaxTerm.hessians() lxx", n, n, false);
      if (m > 0) {
        hess.bottomLeftCorner(m, n) = to_matrix(element(r, 1, 3, "MaxTerm.hessians()"),
                                                "MaxTerm.hessians() lux", m, n, false);
        hess.bottomRightCorner(m, m) = to_matrix(element(r, 2, 3, "MaxTerm.hessians()"),
                                                 "MaxTerm.hessians() luu", m, m, false);
      }
    } else if (!jacobian_.is_none()) {
      // Differences of the weighted gradient sum_j w_j grad g_j.
      auto weighted_gradient = [&](const Vec& zp, Vec& out) {
        const py::object r = jacobian_(t, np(zp.head(n)), np(zp.tail(m)));
        const Mat jx = to_matrix(element(r, 0, 2, "MaxTerm.jacobian()"), "MaxTerm.jacobian() gx",
                                 k_, n, false);
        out.resize(n + m);
        out.head(n) = jx.transpose() * w;
        if (m > 0) {
          const Mat ju = to_matrix(element(r, 1, 2, "MaxTerm.jacobian()"),
                                   "MaxTerm.jacobian() gu", k_, m, false);
          out.tail(m) = ju.transpose() * w;
        }
      };
      jacobian_by_differences(weighted_gradient, stack(x, u), n + m, hess);
      hess = (0.5 * (hess + hess.transpose())).eval();
    } else {
      Vec g(k_);
      auto weighted_value = [&](const Vec& zp) {
        call_values(t, zp.head(n), zp.tail(m), g);
        return w.dot(g);
      };
      const Vec z = stack(x, u);
      hessian_from_values(weighted_value, z, weighted_value(z), hess);
    }
    lxx += hess.topLeftCorner(n, n);
    lux += hess.bottomLeftCorner(m, n);
    luu += hess.bottomRightCorner(m, m);
  });
  if (!ok) {
    lxx.setConstant(kNaN);
    lux.setConstant(kNaN);
    luu.setConstant(kNaN);
  }
}

}  // namespace tron::python
