// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Discrete-time dynamics x_{t+1} = F_t(x_t, u_t) with their Jacobians: what every trajectory
// solver calls. Continuous models become discrete through ocp/integrators.hpp; derivatives come
// from automatic differentiation (ocp/autodiff.hpp) or an analytic override of this interface.
#pragma once

#include <Eigen/Core>
#include <memory>

namespace tron::ocp {

/// Discrete dynamics x_{t+1} = F_t(x_t, u_t), x in R^n, u in R^m.
/// Implementations must be thread-compatible (const methods, no hidden state) and must not
/// allocate in step() or linearize() (solvers call them inside their iteration loops).
class Dynamics {
 public:
  virtual ~Dynamics() = default;

  /// State dimension n >= 1.
  virtual int state_dim() const = 0;
  /// Control dimension m >= 1.
  virtual int control_dim() const = 0;

  /// x_next (n) = F_t(x (n), u (m)).
  virtual void step(int t,
                    const Eigen::Ref<const Eigen::VectorXd>& x,
                    const Eigen::Ref<const Eigen::VectorXd>& u,
                    Eigen::Ref<Eigen::VectorXd> x_next) const = 0;

  /// x_next = F_t(x, u), fx (n x n) = dF/dx, fu (n x m) = dF/du.
  virtual void linearize(int t,
                         const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& u,
                         Eigen::Ref<Eigen::VectorXd> x_next,
                         Eigen::Ref<Eigen::MatrixXd> fx,
                         Eigen::Ref<Eigen::MatrixXd> fu) const = 0;

  /// True when F_t(x, u) = A x + B u + c with A, B, c the same for every t (enables the
  /// optimality certificate of TRON-iLQR). Default: false.
  virtual bool is_linear() const { return false; }

  /// A deep copy (problems are values: copying a problem copies its model).
  virtual std::unique_ptr<Dynamics> clone() const = 0;
};

}  // namespace tron::ocp
