// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Linear time-invariant dynamics x_{t+1} = A x_t + B u_t + c, with constant Jacobians A and B.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "tron/ocp/dynamics.hpp"

namespace tron::ocp {

/// x_{t+1} = A x_t + B u_t + c, the same at every step; is_linear() is true, so a problem with
/// convex quadratic costs and affine pieces on these dynamics can be certified by TRON-iLQR.
/// For a continuous linear ODE xdot = Ac x + Bc u, discretise first (e.g. with RK4 through
/// ocp/integrators.hpp, whose result is again linear, or exactly with a matrix exponential).
class LinearDynamics final : public Dynamics {
 public:
  /// A (n x n), B (n x m), c (n; empty = 0). Throws std::invalid_argument naming the field on
  /// empty or mis-sized matrices or non-finite entries.
  LinearDynamics(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::VectorXd c = Eigen::VectorXd());

  int state_dim() const override { return static_cast<int>(A_.rows()); }
  int control_dim() const override { return static_cast<int>(B_.cols()); }

  void step(int t,
            const Eigen::Ref<const Eigen::VectorXd>& x,
            const Eigen::Ref<const Eigen::VectorXd>& u,
            Eigen::Ref<Eigen::VectorXd> x_next) const override;

  void linearize(int t,
                 const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u,
                 Eigen::Ref<Eigen::VectorXd> x_next,
                 Eigen::Ref<Eigen::MatrixXd> fx,
                 Eigen::Ref<Eigen::MatrixXd> fu) const override;

  bool is_linear() const override { return true; }

  std::unique_ptr<Dynamics> clone() const override;

  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& B() const { return B_; }
  /// The offset c (n; zero when none was given).
  const Eigen::VectorXd& c() const { return c_; }

 private:
  Eigen::MatrixXd A_;
  Eigen::MatrixXd B_;
  Eigen::VectorXd c_;
};

/// The affine model of `dynamics` at (x_bar, u_bar) and step t: A = dF/dx, B = dF/du,
/// c = F(x_bar, u_bar) - A x_bar - B u_bar. Exact when F is affine, e.g. any Runge-Kutta
/// discretisation of a linear ODE (ocp/integrators.hpp), which then gains is_linear() and the
/// certificate of TRON-iLQR. Throws std::invalid_argument on mis-sized or non-finite input.
LinearDynamics linearization(const Dynamics& dynamics,
                             const Eigen::Ref<const Eigen::VectorXd>& x_bar,
                             const Eigen::Ref<const Eigen::VectorXd>& u_bar,
                             int t = 0);

}  // namespace tron::ocp
