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

  /// True when add_second_order() is implemented: the solvers may then use the dynamics'
  /// curvature (DDP: IlqrOptions::second_order_dynamics). Default: false.
  virtual bool has_second_order() const { return false; }

  /// Adds the weighted curvature of the step, sum_i weights_i d2F_t,i / d(x, u)^2, to the
  /// blocks qxx (n x n, d2/dx2), qux (m x n, d2/du dx) and quu (m x m, d2/du2); weights (n)
  /// is what the solver weights the n components of x_next by (for DDP's backward pass the
  /// value gradient V_x at t + 1). The blocks are added to, not overwritten, and stay
  /// symmetric where they are. Called only when has_second_order() is true; must not allocate
  /// (solvers call it inside their iteration loops). The default adds nothing.
  virtual void add_second_order(int t,
                                const Eigen::Ref<const Eigen::VectorXd>& x,
                                const Eigen::Ref<const Eigen::VectorXd>& u,
                                const Eigen::Ref<const Eigen::VectorXd>& weights,
                                Eigen::Ref<Eigen::MatrixXd> qxx,
                                Eigen::Ref<Eigen::MatrixXd> qux,
                                Eigen::Ref<Eigen::MatrixXd> quu) const {
    static_cast<void>(t);
    static_cast<void>(x);
    static_cast<void>(u);
    static_cast<void>(weights);
    static_cast<void>(qxx);
    static_cast<void>(qux);
    static_cast<void>(quu);
  }

  /// True when F_t(x, u) = A x + B u + c with A, B, c the same for every t (enables the
  /// optimality certificate of TRON-iLQR). Default: false.
  virtual bool is_linear() const { return false; }

  /// A deep copy (problems are values: copying a problem copies its model).
  virtual std::unique_ptr<Dynamics> clone() const = 0;
};

}  // namespace tron::ocp
