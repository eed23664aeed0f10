// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Explicit Runge-Kutta discretisation of continuous dynamics xdot = f(x, u) with the control held
// over each step of length dt: Euler (order 1), Kutta's third-order rule (order 3) and the
// classical fourth-order rule (order 4). The integrator is templated on the scalar type, so
// ocp/autodiff.hpp differentiates exactly through it.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "tron/ocp/autodiff.hpp"
#include "tron/ocp/dynamics.hpp"

namespace tron::ocp {

/// Explicit one-step integrators.
enum class Integrator {
  kEuler,  ///< x + dt f(x, u): order 1, one evaluation of f.
  kRk3,    ///< Kutta's third-order rule: order 3, three evaluations.
  kRk4,    ///< The classical Runge-Kutta rule: order 4, four evaluations.
};

/// Stable lower-case name: "euler", "rk3", "rk4".
inline const char* to_string(Integrator integrator) {
  switch (integrator) {
    case Integrator::kEuler:
      return "euler";
    case Integrator::kRk3:
      return "rk3";
    case Integrator::kRk4:
      return "rk4";
  }
  return "unknown";
}

/// A discrete functor x_{t+1} = Phi_dt(x_t, u_t) made of a continuous functor and an integrator,
/// usable with AutoDiffDynamics (and by itself on doubles).
///
/// \tparam Continuous copyable, with `template <class S> void operator()(int t,
///   const Eigen::Matrix<S, Nx, 1>& x, const Eigen::Matrix<S, Nu, 1>& u,
///   Eigen::Matrix<S, Nx, 1>& xdot) const` (`int t`, the step index, may be omitted).
/// No allocation: stage vectors are fixed-size locals.
template <class Continuous, int Nx, int Nu>
class Discretization {
 public:
  /// Throws std::invalid_argument when dt is not finite and > 0.
  Discretization(Continuous continuous, double dt, Integrator integrator = Integrator::kRk4)
      : continuous_(std::move(continuous)), dt_(dt), integrator_(integrator) {
    if (!std::isfinite(dt) || dt <= 0.0) {
      throw std::invalid_argument("Discretization: dt = " + std::to_string(dt) +
                                  ": must be finite and > 0");
    }
  }

  template <class S>
  void operator()(int t,
                  const Eigen::Matrix<S, Nx, 1>& x,
                  const Eigen::Matrix<S, Nu, 1>& u,
                  Eigen::Matrix<S, Nx, 1>& x_next) const {
    using Vector = Eigen::Matrix<S, Nx, 1>;
    const S h(dt_);
    Vector k1, k2, k3, probe;
    evaluate(t, x, u, k1);
    switch (integrator_) {
      case Integrator::kEuler:
        for (int i = 0; i < Nx; ++i) x_next[i] = x[i] + h * k1[i];
        return;
      case Integrator::kRk3: {
        const S half_h = h * S(0.5);
        for (int i = 0; i < Nx; ++i) probe[i] = x[i] + half_h * k1[i];
        evaluate(t, probe, u, k2);
        for (int i = 0; i < Nx; ++i) probe[i] = x[i] + h * (S(2.0) * k2[i] - k1[i]);
        evaluate(t, probe, u, k3);
        const S sixth_h = h / S(6.0);
        for (int i = 0; i < Nx; ++i) x_next[i] = x[i] + sixth_h * (k1[i] + S(4.0) * k2[i] + k3[i]);
        return;
      }
      case Integrator::kRk4: {
        const S half_h = h * S(0.5);
        Vector k4;
        for (int i = 0; i < Nx; ++i) probe[i] = x[i] + half_h * k1[i];
        evaluate(t, probe, u, k2);
        for (int i = 0; i < Nx; ++i) probe[i] = x[i] + half_h * k2[i];
        evaluate(t, probe, u, k3);
        for (int i = 0; i < Nx; ++i) probe[i] = x[i] + h * k3[i];
        evaluate(t, probe, u, k4);
        const S sixth_h = h / S(6.0);
        for (int i = 0; i < Nx; ++i) {
          x_next[i] = x[i] + sixth_h * (k1[i] + S(2.0) * (k2[i] + k3[i]) + k4[i]);
        }
        return;
      }
    }
  }

  double dt() const { return dt_; }
  Integrator integrator() const { return integrator_; }
  const Continuous& continuous() const { return continuous_; }

 private:
  template <class S>
  void evaluate(int t,
                const Eigen::Matrix<S, Nx, 1>& x,
                const Eigen::Matrix<S, Nu, 1>& u,
                Eigen::Matrix<S, Nx, 1>& xdot) const {
    xdot.setConstant(S(0.0));
    detail::call_with_step(continuous_, t, x, u, xdot);
  }

  Continuous continuous_;
  double dt_;
  Integrator integrator_;
};

/// Discrete dynamics with exact Jacobians (automatic differentiation through the integrator)
/// from continuous dynamics xdot = f(x, u), a step dt > 0 and an integrator (RK4 by default).
///
/// \code
///   auto pendulum = [](const auto& x, const auto& u, auto& xdot) {
///     using std::sin;
///     xdot << x[1], -9.81 * sin(x[0]) + u[0];
///   };
///   std::unique_ptr<Dynamics> dynamics = make_continuous_dynamics<2, 1>(pendulum, 0.05);
/// \endcode
/// Throws std::invalid_argument for a bad dt.
template <int Nx, int Nu, class Continuous>
std::unique_ptr<Dynamics> make_continuous_dynamics(Continuous continuous,
                                                   double dt,
                                                   Integrator integrator = Integrator::kRk4) {
  using Discrete = Discretization<Continuous, Nx, Nu>;
  return std::make_unique<AutoDiffDynamics<Discrete, Nx, Nu>>(
      Discrete(std::move(continuous), dt, integrator));
}

}  // namespace tron::ocp
