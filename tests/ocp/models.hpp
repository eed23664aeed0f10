// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Test models for the ocp layer, written once as templates on the scalar type.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "tron/ocp/so3.hpp"

namespace tron::ocp::test_models {

/// Unicycle: state (px, py, heading), control (speed, turn rate).
struct UnicycleOde {
  template <class S>
  void operator()(const Eigen::Matrix<S, 3, 1>& x,
                  const Eigen::Matrix<S, 2, 1>& u,
                  Eigen::Matrix<S, 3, 1>& xdot) const {
    using std::cos;
    using std::sin;
    xdot[0] = u[0] * cos(x[2]);
    xdot[1] = u[0] * sin(x[2]);
    xdot[2] = u[1];
  }
};

/// Damped pendulum: state (angle, rate), control torque; time-invariant with the step index.
struct PendulumOde {
  double gravity_over_length = 9.81;
  double damping = 0.3;
  template <class S>
  void operator()(int /*t*/,
                  const Eigen::Matrix<S, 2, 1>& x,
                  const Eigen::Matrix<S, 1, 1>& u,
                  Eigen::Matrix<S, 2, 1>& xdot) const {
    using std::sin;
    xdot[0] = x[1];
    xdot[1] = -gravity_over_length * sin(x[0]) - damping * x[1] + u[0];
  }
};

/// A discrete, time-varying map exercising many functions (exp, log, sqrt, atan2, tanh, pow).
struct WildMap {
  template <class S>
  void operator()(int t,
                  const Eigen::Matrix<S, 3, 1>& x,
                  const Eigen::Matrix<S, 2, 1>& u,
                  Eigen::Matrix<S, 3, 1>& next) const {
    using std::atan2;
    using std::exp;
    using std::log;
    using std::sqrt;
    using std::tanh;
    const double phase = 0.1 * t;
    next[0] = x[0] * exp(S(0.1) * u[0]) + S(phase) * x[1];
    next[1] = log(S(2.0) + x[1] * x[1]) + sqrt(S(1.0) + u[1] * u[1]) * x[2];
    next[2] = atan2(S(x[0] + S(0.5)), S(S(1.5) + u[0] * u[0])) + tanh(x[2] * u[1]);
  }
};

/// A smooth non-quadratic stage cost with cross terms in u and x.
struct WildCost {
  template <class S>
  S operator()(int t,
               const Eigen::Matrix<S, 3, 1>& x,
               const Eigen::Matrix<S, 2, 1>& u) const {
    using std::cos;
    using std::exp;
    using std::log;
    using std::sin;
    return exp(S(0.2) * x[0] * u[1]) + x[2] * x[2] * sin(u[0]) +
           log(S(1.0) + x[1] * x[1]) * S(1.0 + 0.01 * t) + u[0] * u[0] * u[1] + cos(x[0] * x[1]);
  }
};

/// Terminal cost of x alone (Nu = 0).
struct TerminalCost {
  template <class S>
  S operator()(const Eigen::Matrix<S, 3, 1>& x, const Eigen::Matrix<S, 0, 1>& /*u*/) const {
    using std::sqrt;
    return sqrt(S(1.0) + x.squaredNorm()) + x[0] * x[1] * x[2];
  }
};

/// Hinge on the signed distance to a disc obstacle: max(0, radius - |p - c|).
struct DiscObstacle {
  double cx = 0.3, cy = -0.2, radius = 1.0;
  template <class S>
  void operator()(const Eigen::Matrix<S, 3, 1>& x,
                  const Eigen::Matrix<S, 0, 1>& /*u*/,
                  Eigen::Matrix<S, 2, 1>& g) const {
    using std::sqrt;
    const S dx = x[0] - S(cx), dy = x[1] - S(cy);
    g[0] = S(0.0);
    g[1] = S(radius) - sqrt(dx * dx + dy * dy);
  }
};

/// Three nonlinear pieces of (x, u).
struct ThreePieces {
  template <class S>
  void operator()(int t,
                  const Eigen::Matrix<S, 3, 1>& x,
                  const Eigen::Matrix<S, 2, 1>& u,
                  Eigen::Matrix<S, 3, 1>& g) const {
    using std::cos;
    using std::sin;
    g[0] = x[0] * u[0] + sin(x[1]);
    g[1] = u[1] * u[1] * x[2] - S(0.1 * t);
    g[2] = cos(x[0] + u[0] * u[1]) * x[1];
  }
};

// The steerable needle's exact step X_{t+1} = X_t expm(U dt), state (p, r), control (v, w, k):
// body twist angular (v k, 0, w), linear (0, 0, v).
struct NeedleStep {
  double dt = 0.1;
  template <class S>
  void operator()(const Eigen::Matrix<S, 6, 1>& x,
                  const Eigen::Matrix<S, 3, 1>& u,
                  Eigen::Matrix<S, 6, 1>& next) const {
    Eigen::Matrix<S, 3, 1> r, phi, linear;
    for (int i = 0; i < 3; ++i) r[i] = x[3 + i];
    phi[0] = u[0] * u[2] * dt;
    phi[1] = S(0.0);
    phi[2] = u[1] * dt;
    linear[0] = S(0.0);
    linear[1] = S(0.0);
    linear[2] = u[0] * dt;
    const Eigen::Matrix<S, 3, 3> R = so3_exp(r), dR = so3_exp(phi), V = se3_left_jacobian(phi);
    Eigen::Matrix<S, 3, 3> R_next;
    Eigen::Matrix<S, 3, 1> dp;
    for (int i = 0; i < 3; ++i) {
      dp[i] = V(i, 0) * linear[0] + V(i, 1) * linear[1] + V(i, 2) * linear[2];
      for (int j = 0; j < 3; ++j) {
        R_next(i, j) = R(i, 0) * dR(0, j) + R(i, 1) * dR(1, j) + R(i, 2) * dR(2, j);
      }
    }
    const Eigen::Matrix<S, 3, 1> r_next = so3_log(R_next);
    for (int i = 0; i < 3; ++i) {
      next[i] = x[i] + R(i, 0) * dp[0] + R(i, 1) * dp[1] + R(i, 2) * dp[2];
      next[3 + i] = r_next[i];
    }
  }
};

}  // namespace tron::ocp::test_models
