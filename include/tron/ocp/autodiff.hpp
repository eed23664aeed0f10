// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Exact derivatives by forward-mode automatic differentiation (Eigen's AutoDiff module): users
// write dynamics, smooth costs and max-term pieces once, as templates on the scalar type, and get
// Jacobians (first order) and Hessians (forward over forward, exact, with the ux block). Sizes are
// fixed at compile time, so nothing allocates. This is the only tron header that includes
// <unsupported/Eigen/AutoDiff>.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <type_traits>
#include <unsupported/Eigen/AutoDiff>
#include <utility>

#include "tron/core/assert.hpp"
#include "tron/ocp/cost.hpp"
#include "tron/ocp/dynamics.hpp"

namespace tron::ocp {

/// Scalar types the user's templates are instantiated with.
namespace autodiff {

/// First-order forward-mode scalar with N derivative directions (fixed size: no heap).
template <int N>
using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;

/// Second-order scalar: forward over forward. value().value() is f, value().derivatives() the
/// gradient, derivatives()(i).derivatives() row i of the Hessian.
template <int N>
using Dual2 = Eigen::AutoDiffScalar<Eigen::Matrix<Dual<N>, N, 1>>;

}  // namespace autodiff

}  // namespace tron::ocp

namespace Eigen {

/// atan2 of two fixed-size AutoDiff scalars without heap allocation. Eigen's own atan2 returns
/// a dynamic-size derivative vector (it allocates); this more specialised overload is chosen
/// when both arguments are plain scalars of the same fixed-size type (write atan2(S(a), S(b))
/// when a or b is an expression). Nested (second-order) scalars are handled recursively.
template <class T, int N>
AutoDiffScalar<Matrix<T, N, 1>> atan2(const AutoDiffScalar<Matrix<T, N, 1>>& a,
                                      const AutoDiffScalar<Matrix<T, N, 1>>& b) {
  using std::atan2;
  const T squared_hypot = a.value() * a.value() + b.value() * b.value();
  AutoDiffScalar<Matrix<T, N, 1>> r;
  r.value() = atan2(a.value(), b.value());
  for (int i = 0; i < N; ++i) {
    r.derivatives()[i] =
        (a.derivatives()[i] * b.value() - a.value() * b.derivatives()[i]) / squared_hypot;
  }
  return r;
}

}  // namespace Eigen

namespace tron::ocp {

namespace detail {

// Calls f(t, args...) when the functor takes the step index, else f(args...): functors may
// omit `int t` when they do not depend on time.
template <class F, class... Args>
decltype(auto) call_with_step(const F& f, int t, Args&&... args) {
  if constexpr (std::is_invocable_v<const F&, int, Args&&...>) {
    return f(t, std::forward<Args>(args)...);
  } else {
    static_assert(std::is_invocable_v<const F&, Args&&...>,
                  "tron::ocp autodiff: the functor must be callable as f(t, x, u, ...) or "
                  "f(x, u, ...) with Eigen::Matrix<S, Nx, 1> x and Eigen::Matrix<S, Nu, 1> u "
                  "for any scalar type S");
    return f(std::forward<Args>(args)...);
  }
}

// Copies a runtime-size vector into a fixed-size one (sizes checked by TRON_ASSERT).
template <int N>
Eigen::Matrix<double, N, 1> to_fixed(const Eigen::Ref<const Eigen::VectorXd>& v) {
  TRON_ASSERT(v.size() == N && "tron::ocp autodiff: vector of the wrong size");
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) out[i] = v[i];
  return out;
}

// x (Nx) and u (Nu) as first-order variables 0..Nx-1 and Nx..Nx+Nu-1.
template <int Nx, int Nu>
void seed_first(const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>& u,
                Eigen::Matrix<autodiff::Dual<Nx + Nu>, Nx, 1>& xs,
                Eigen::Matrix<autodiff::Dual<Nx + Nu>, Nu, 1>& us) {
  using D = autodiff::Dual<Nx + Nu>;
  TRON_ASSERT(x.size() == Nx && (Nu == 0 || u.size() == Nu));
  for (int i = 0; i < Nx; ++i) xs[i] = D(x[i], Nx + Nu, i);
  for (int i = 0; i < Nu; ++i) us[i] = D(u[i], Nx + Nu, Nx + i);
}

// One second-order variable with value v and index k.
template <int N>
autodiff::Dual2<N> second_order_variable(double v, int k) {
  using D1 = autodiff::Dual<N>;
  autodiff::Dual2<N> z;
  z.value() = D1(v, N, k);
  z.derivatives().setConstant(D1(0.0));
  z.derivatives()[k] = D1(1.0);
  return z;
}

template <int Nx, int Nu>
void seed_second(const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u,
                 Eigen::Matrix<autodiff::Dual2<Nx + Nu>, Nx, 1>& xs,
                 Eigen::Matrix<autodiff::Dual2<Nx + Nu>, Nu, 1>& us) {
  TRON_ASSERT(x.size() == Nx && (Nu == 0 || u.size() == Nu));
  for (int i = 0; i < Nx; ++i) xs[i] = second_order_variable<Nx + Nu>(x[i], i);
  for (int i = 0; i < Nu; ++i) us[i] = second_order_variable<Nx + Nu>(u[i], Nx + i);
}

// Adds the Hessian carried by r (symmetrised) into the blocks lxx, lux, luu.
template <int Nx, int Nu>
void add_hessian_blocks(const autodiff::Dual2<Nx + Nu>& r,
                        Eigen::Ref<Eigen::MatrixXd> lxx,
                        Eigen::Ref<Eigen::MatrixXd> lux,
                        Eigen::Ref<Eigen::MatrixXd> luu) {
  auto h = [&r](int i, int j) {
    return 0.5 * (r.derivatives()[i].derivatives()[j] + r.derivatives()[j].derivatives()[i]);
  };
  TRON_ASSERT(lxx.rows() == Nx && lxx.cols() == Nx);
  for (int j = 0; j < Nx; ++j) {
    for (int i = 0; i < Nx; ++i) lxx(i, j) += h(i, j);
  }
  if constexpr (Nu > 0) {
    TRON_ASSERT(lux.rows() == Nu && lux.cols() == Nx && luu.rows() == Nu && luu.cols() == Nu);
    for (int j = 0; j < Nx; ++j) {
      for (int i = 0; i < Nu; ++i) lux(i, j) += h(Nx + i, j);
    }
    for (int j = 0; j < Nu; ++j) {
      for (int i = 0; i < Nu; ++i) luu(i, j) += h(Nx + i, Nx + j);
    }
  } else {
    (void)lux;
    (void)luu;
  }
}

// The K outputs of f(t, x, u, out) at plain doubles (out starts at zero).
template <int Nx, int Nu, int K, class F>
Eigen::Matrix<double, K, 1> evaluate_values(const F& f,
                                            int t,
                                            const Eigen::Ref<const Eigen::VectorXd>& x,
                                            const Eigen::Ref<const Eigen::VectorXd>& u) {
  const Eigen::Matrix<double, Nx, 1> xs = to_fixed<Nx>(x);
  Eigen::Matrix<double, Nu, 1> us;
  if constexpr (Nu > 0) us = to_fixed<Nu>(u);
  Eigen::Matrix<double, K, 1> out = Eigen::Matrix<double, K, 1>::Zero();
  call_with_step(f, t, xs, std::as_const(us), out);
  return out;
}

// The K outputs of f(t, x, u, out) as duals over (x, u): Order 1 seeds first-order variables
// (seed_first), Order 2 second-order ones (seed_second).
template <int Order, int Nx, int Nu, int K, class F>
auto evaluate_duals(const F& f,
                    int t,
                    const Eigen::Ref<const Eigen::VectorXd>& x,
                    const Eigen::Ref<const Eigen::VectorXd>& u) {
  static_assert(Order == 1 || Order == 2, "evaluate_duals: order 1 or 2");
  using D = std::conditional_t<Order == 1, autodiff::Dual<Nx + Nu>, autodiff::Dual2<Nx + Nu>>;
  Eigen::Matrix<D, Nx, 1> xs;
  Eigen::Matrix<D, Nu, 1> us;
  if constexpr (Order == 1) {
    seed_first<Nx, Nu>(x, u, xs, us);
  } else {
    seed_second<Nx, Nu>(x, u, xs, us);
  }
  Eigen::Matrix<D, K, 1> out;
  out.setConstant(D(0.0));
  call_with_step(f, t, std::as_const(xs), std::as_const(us), out);
  return out;
}

// First order: output j has value out[j].value() and gradient out[j].derivatives() (x entries
// first, then u); the callers copy the gradients into their own Jacobian layout.
template <int Nx, int Nu, int K, class F>
Eigen::Matrix<autodiff::Dual<Nx + Nu>, K, 1> evaluate_first(
    const F& f,
    int t,
    const Eigen::Ref<const Eigen::VectorXd>& x,
    const Eigen::Ref<const Eigen::VectorXd>& u) {
  return evaluate_duals<1, Nx, Nu, K>(f, t, x, u);
}

// Second order (forward over forward): the Hessians of the outputs.
template <int Nx, int Nu, int K, class F>
Eigen::Matrix<autodiff::Dual2<Nx + Nu>, K, 1> evaluate_second(
    const F& f,
    int t,
    const Eigen::Ref<const Eigen::VectorXd>& x,
    const Eigen::Ref<const Eigen::VectorXd>& u) {
  return evaluate_duals<2, Nx, Nu, K>(f, t, x, u);
}

// Where copy_first_order puts the gradient of output j: column j of the Jacobians (max-term
// pieces: gx is n x K) or row j (constraint rows, dynamics: cx is p x n).
enum class GradientLayout { kColumns, kRows };

// Copies evaluate_first's outputs: values v (K), x-gradients into dx and u-gradients into du
// in the given layout; du is set to zero when Nu = 0 (rows of x alone).
template <GradientLayout Layout, int Nx, int Nu, int K>
void copy_first_order(const Eigen::Matrix<autodiff::Dual<Nx + Nu>, K, 1>& out,
                      Eigen::Ref<Eigen::VectorXd> v,
                      Eigen::Ref<Eigen::MatrixXd> dx,
                      Eigen::Ref<Eigen::MatrixXd> du) {
  auto entry = [](Eigen::Ref<Eigen::MatrixXd>& m, int output, int variable) -> double& {
    return Layout == GradientLayout::kColumns ? m(variable, output) : m(output, variable);
  };
  TRON_ASSERT(v.size() == K);
  TRON_ASSERT(Layout == GradientLayout::kColumns
                  ? dx.rows() == Nx && dx.cols() == K && du.cols() == K
                  : dx.rows() == K && dx.cols() == Nx && du.rows() == K);
  for (int j = 0; j < K; ++j) {
    v[j] = out[j].value();
    for (int i = 0; i < Nx; ++i) entry(dx, j, i) = out[j].derivatives()[i];
  }
  if constexpr (Nu > 0) {
    TRON_ASSERT((Layout == GradientLayout::kColumns ? du.rows() : du.cols()) == Nu);
    for (int j = 0; j < K; ++j) {
      for (int i = 0; i < Nu; ++i) entry(du, j, i) = out[j].derivatives()[Nx + i];
    }
  } else {
    du.setZero();
  }
}

// Adds sum_j w_j hess out_j (symmetrised) into the blocks lxx, lux, luu.
template <int Nx, int Nu, int K>
void add_weighted_hessian_blocks(const Eigen::Matrix<autodiff::Dual2<Nx + Nu>, K, 1>& out,
                                 const Eigen::Ref<const Eigen::VectorXd>& w,
                                 Eigen::Ref<Eigen::MatrixXd> lxx,
                                 Eigen::Ref<Eigen::MatrixXd> lux,
                                 Eigen::Ref<Eigen::MatrixXd> luu) {
  using D = autodiff::Dual<Nx + Nu>;
  TRON_ASSERT(w.size() == K);
  autodiff::Dual2<Nx + Nu> weighted = out[0] * D(w[0]);
  for (int j = 1; j < K; ++j) weighted += out[j] * D(w[j]);
  add_hessian_blocks<Nx, Nu>(weighted, lxx, lux, luu);
}

// values(), jacobians() and add_weighted_hessians() of K rows written by a functor, for the
// interfaces whose three methods have these signatures (MaxTerm: pieces, gradients in columns;
// Constraint: rows, gradients in rows). The derived class adds the rest of its interface.
template <class Base, GradientLayout Layout, class Functor, int Nx, int Nu, int K>
class AutoDiffRows : public Base {
 public:
  static constexpr int kNumVariables = Nx + Nu;
  using Dual = autodiff::Dual<kNumVariables>;
  using Dual2 = autodiff::Dual2<kNumVariables>;

  explicit AutoDiffRows(Functor functor) : functor_(std::move(functor)) {}

  void values(int t,
              const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& u,
              Eigen::Ref<Eigen::VectorXd> v) const override {
    TRON_ASSERT(v.size() == K);
    v = evaluate_values<Nx, Nu, K>(functor_, t, x, u);
  }

  void jacobians(int t,
                 const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u,
                 Eigen::Ref<Eigen::VectorXd> v,
                 Eigen::Ref<Eigen::MatrixXd> dx,
                 Eigen::Ref<Eigen::MatrixXd> du) const override {
    copy_first_order<Layout, Nx, Nu, K>(evaluate_first<Nx, Nu, K>(functor_, t, x, u), v, dx, du);
  }

  void add_weighted_hessians(int t,
                             const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>& u,
                             const Eigen::Ref<const Eigen::VectorXd>& w,
                             Eigen::Ref<Eigen::MatrixXd> lxx,
                             Eigen::Ref<Eigen::MatrixXd> lux,
                             Eigen::Ref<Eigen::MatrixXd> luu) const override {
    add_weighted_hessian_blocks<Nx, Nu, K>(evaluate_second<Nx, Nu, K>(functor_, t, x, u), w, lxx,
                                           lux, luu);
  }

  const Functor& functor() const { return functor_; }

 private:
  Functor functor_;
};

// The message of validate() for a model of fixed sizes; Nu == 0 accepts any control size
// (the model does not depend on u, e.g. a terminal cost or a state-only obstacle term).
template <int Nx, int Nu>
std::string fixed_size_mismatch(const char* what, int state_dim, int control_dim) {
  if (state_dim != Nx || (Nu > 0 && control_dim != Nu)) {
    std::string why = std::string(what) + ": built for state size " + std::to_string(Nx) +
                      " and control size " + std::to_string(Nu) + ", the cost takes " +
                      std::to_string(state_dim) + " and " + std::to_string(control_dim);
    if (Nu > 0 && control_dim == 0) why += " (a terminal cost takes no control: use Nu = 0)";
    return why;
  }
  return {};
}

}  // namespace detail

/// Discrete dynamics x_{t+1} = F(t, x, u) from a functor templated on the scalar type, with
/// Jacobians by forward-mode automatic differentiation (exact to rounding).
///
/// \tparam Functor copyable, with
///   `template <class S> void operator()(int t, const Eigen::Matrix<S, Nx, 1>& x,
///                                       const Eigen::Matrix<S, Nu, 1>& u,
///                                       Eigen::Matrix<S, Nx, 1>& x_next) const`
///   (`int t` may be omitted). Write constants as `S(c)` or multiply by doubles; use
///   unqualified `sin`, `cos`, `exp`, `sqrt`, `atan2`, ... after `using std::sin;` etc.
/// \tparam Nx state size (>= 1), \tparam Nu control size (>= 1).
///
/// Example (a unicycle, Euler step of length 0.1):
/// \code
///   struct Unicycle {
///     template <class S>
///     void operator()(const Eigen::Matrix<S, 3, 1>& x, const Eigen::Matrix<S, 2, 1>& u,
///                     Eigen::Matrix<S, 3, 1>& next) const {
///       using std::cos; using std::sin;
///       next << x[0] + 0.1 * u[0] * cos(x[2]), x[1] + 0.1 * u[0] * sin(x[2]), x[2] + 0.1 * u[1];
///     }
///   };
///   auto dynamics = std::make_unique<AutoDiffDynamics<Unicycle, 3, 2>>();
/// \endcode
/// For continuous models xdot = f(x, u) see make_continuous_dynamics (ocp/integrators.hpp).
/// step() and linearize() allocate nothing. For an analytic Jacobian implement Dynamics
/// directly (or derive from this class and override linearize()).
template <class Functor, int Nx, int Nu>
class AutoDiffDynamics : public Dynamics {
  static_assert(Nx >= 1 && Nu >= 1, "AutoDiffDynamics: Nx and Nu must be fixed sizes >= 1");

 public:
  static constexpr int kNumVariables = Nx + Nu;
  using Dual = autodiff::Dual<kNumVariables>;

  explicit AutoDiffDynamics(Functor functor = Functor()) : functor_(std::move(functor)) {}

  int state_dim() const override { return Nx; }
  int control_dim() const override { return Nu; }

  void step(int t,
            const Eigen::Ref<const Eigen::VectorXd>& x,
            const Eigen::Ref<const Eigen::VectorXd>& u,
            Eigen::Ref<Eigen::VectorXd> x_next) const override {
    x_next = detail::evaluate_values<Nx, Nu, Nx>(functor_, t, x, u);
  }

  void linearize(int t,
                 const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u,
                 Eigen::Ref<Eigen::VectorXd> x_next,
                 Eigen::Ref<Eigen::MatrixXd> fx,
                 Eigen::Ref<Eigen::MatrixXd> fu) const override {
    detail::copy_first_order<detail::GradientLayout::kRows, Nx, Nu, Nx>(
        detail::evaluate_first<Nx, Nu, Nx>(functor_, t, x, u), x_next, fx, fu);
  }

  std::unique_ptr<Dynamics> clone() const override {
    return std::make_unique<AutoDiffDynamics>(*this);
  }

  const Functor& functor() const { return functor_; }

 private:
  Functor functor_;
};

/// A smooth cost f(t, x, u) from a functor templated on the scalar type, with exact gradient and
/// Hessian (all of lxx, lux, luu) by forward-over-forward automatic differentiation.
///
/// \tparam Functor copyable, with `template <class S> S operator()(int t,
///   const Eigen::Matrix<S, Nx, 1>& x, const Eigen::Matrix<S, Nu, 1>& u) const`
///   (`int t` may be omitted; t = T for a terminal cost).
/// \tparam Nu control size, or 0 for a cost of x alone: a terminal cost, or a stage cost that
///   does not depend on u (then lu, lux, luu are left untouched).
/// value() and add_derivatives() allocate nothing; Hessians cost O((Nx+Nu)^2) per operation,
/// so prefer QuadraticCost for quadratics.
template <class Functor, int Nx, int Nu>
class AutoDiffSmoothCost : public SmoothCost {
  static_assert(Nx >= 1 && Nu >= 0, "AutoDiffSmoothCost: Nx >= 1 and Nu >= 0 must be fixed");

 public:
  static constexpr int kNumVariables = Nx + Nu;
  using Dual2 = autodiff::Dual2<kNumVariables>;

  explicit AutoDiffSmoothCost(Functor functor = Functor(), bool convex_quadratic = false)
      : functor_(std::move(functor)), convex_quadratic_(convex_quadratic) {}

  double value(int t,
               const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& u) const override {
    const Eigen::Matrix<double, Nx, 1> xs = detail::to_fixed<Nx>(x);
    Eigen::Matrix<double, Nu, 1> us;
    if constexpr (Nu > 0) us = detail::to_fixed<Nu>(u);
    return static_cast<double>(detail::call_with_step(functor_, t, xs, us));
  }

  double add_derivatives(int t,
                         const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& u,
                         Eigen::Ref<Eigen::VectorXd> lx,
                         Eigen::Ref<Eigen::VectorXd> lu,
                         Eigen::Ref<Eigen::MatrixXd> lxx,
                         Eigen::Ref<Eigen::MatrixXd> lux,
                         Eigen::Ref<Eigen::MatrixXd> luu) const override {
    Eigen::Matrix<Dual2, Nx, 1> xs;
    Eigen::Matrix<Dual2, Nu, 1> us;
    detail::seed_second<Nx, Nu>(x, u, xs, us);
    const Dual2 r = detail::call_with_step(functor_, t,
                                           std::as_const(xs),
                                           std::as_const(us));
    TRON_ASSERT(lx.size() == Nx);
    for (int i = 0; i < Nx; ++i) lx[i] += r.value().derivatives()[i];
    if constexpr (Nu > 0) {
      TRON_ASSERT(lu.size() == Nu);
      for (int i = 0; i < Nu; ++i) lu[i] += r.value().derivatives()[Nx + i];
    }
    detail::add_hessian_blocks<Nx, Nu>(r, lxx, lux, luu);
    return r.value().value();
  }

  /// As given at construction: declare true only for a convex quadratic (enables the
  /// certificate of TRON-iLQR, which then trusts it).
  bool is_convex_quadratic() const override { return convex_quadratic_; }

  [[nodiscard]] std::string validate(int state_dim, int control_dim, int) const override {
    return detail::fixed_size_mismatch<Nx, Nu>("AutoDiffSmoothCost", state_dim, control_dim);
  }

  std::unique_ptr<SmoothCost> clone() const override {
    return std::make_unique<AutoDiffSmoothCost>(*this);
  }

  const Functor& functor() const { return functor_; }

 private:
  Functor functor_;
  bool convex_quadratic_;
};

/// A max-term max_j g_j(t, x, u), j = 1..K, from a functor writing all K pieces, templated on
/// the scalar type: piece Jacobians by forward mode, exact weighted Hessians sum_j w_j hess g_j
/// by forward over forward (one pass for all pieces).
///
/// \tparam Functor copyable, with `template <class S> void operator()(int t,
///   const Eigen::Matrix<S, Nx, 1>& x, const Eigen::Matrix<S, Nu, 1>& u,
///   Eigen::Matrix<S, K, 1>& g) const` (`int t` may be omitted).
/// \tparam Nu control size, or 0 for pieces of x alone (terminal terms, or state-only stage
///   terms such as obstacle hinges: then gu is set to zero and nothing is added to lux, luu).
/// \tparam K number of pieces, >= 2. A hinge max(0, h(x)) is K = 2 with g << S(0), h.
template <class Functor, int Nx, int Nu, int K>
class AutoDiffMaxTerm
    : public detail::AutoDiffRows<MaxTerm, detail::GradientLayout::kColumns, Functor, Nx, Nu, K> {
  static_assert(Nx >= 1 && Nu >= 0, "AutoDiffMaxTerm: Nx >= 1 and Nu >= 0 must be fixed");
  static_assert(K >= 2, "AutoDiffMaxTerm: a max-term needs K >= 2 pieces");
  using Rows = detail::AutoDiffRows<MaxTerm, detail::GradientLayout::kColumns, Functor, Nx, Nu, K>;

 public:
  explicit AutoDiffMaxTerm(Functor functor = Functor()) : Rows(std::move(functor)) {}

  int num_pieces() const override { return K; }

  [[nodiscard]] std::string validate(int state_dim, int control_dim, int) const override {
    return detail::fixed_size_mismatch<Nx, Nu>("AutoDiffMaxTerm", state_dim, control_dim);
  }

  std::unique_ptr<MaxTerm> clone() const override {
    return std::make_unique<AutoDiffMaxTerm>(*this);
  }
};

/// AutoDiffDynamics from a functor or generic lambda (type deduced).
template <int Nx, int Nu, class Functor>
std::unique_ptr<Dynamics> make_autodiff_dynamics(Functor functor) {
  return std::make_unique<AutoDiffDynamics<Functor, Nx, Nu>>(std::move(functor));
}

/// AutoDiffSmoothCost from a functor or generic lambda (Nu = 0 for a terminal cost).
template <int Nx, int Nu, class Functor>
std::unique_ptr<SmoothCost> make_autodiff_cost(Functor functor) {
  return std::make_unique<AutoDiffSmoothCost<Functor, Nx, Nu>>(std::move(functor));
}

/// AutoDiffMaxTerm from a functor or generic lambda (Nu = 0 for pieces of x alone).
template <int Nx, int Nu, int K, class Functor>
std::unique_ptr<MaxTerm> make_autodiff_max_term(Functor functor) {
  return std::make_unique<AutoDiffMaxTerm<Functor, Nx, Nu, K>>(std::move(functor));
}

}  // namespace tron::ocp
