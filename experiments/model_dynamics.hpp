// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Adapts a scalar-templated discrete model (x_next = F(x, u) written once for any Scalar) to
// ocp::Dynamics, with exact Jacobians by forward-mode automatic differentiation (Eigen's
// AutoDiffScalar with a fixed-size derivative vector of n + m entries).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <unsupported/Eigen/AutoDiff>

#include "tron/ocp/dynamics.hpp"

namespace tron::experiments {

/// `Model` provides `static constexpr int kStateDim, kControlDim` and
/// `template <typename Scalar> void step(const Eigen::Matrix<Scalar, kStateDim, 1>& x,
///  const Eigen::Matrix<Scalar, kControlDim, 1>& u, Eigen::Matrix<Scalar, kStateDim, 1>& x_next)
///  const`. Allocation-free (fixed sizes only).
template <class Model>
class ModelDynamics final : public ocp::Dynamics {
 public:
  static constexpr int kN = Model::kStateDim;
  static constexpr int kM = Model::kControlDim;
  using Derivative = Eigen::Matrix<double, kN + kM, 1>;
  using Dual = Eigen::AutoDiffScalar<Derivative>;

  explicit ModelDynamics(Model model) : model_(std::move(model)) {}

  int state_dim() const override { return kN; }
  int control_dim() const override { return kM; }

  void step(int,
            const Eigen::Ref<const Eigen::VectorXd>& x,
            const Eigen::Ref<const Eigen::VectorXd>& u,
            Eigen::Ref<Eigen::VectorXd> x_next) const override {
    const Eigen::Matrix<double, kN, 1> xs = x;
    const Eigen::Matrix<double, kM, 1> us = u;
    Eigen::Matrix<double, kN, 1> out;
    model_.template step<double>(xs, us, out);
    x_next = out;
  }

  void linearize(int,
                 const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u,
                 Eigen::Ref<Eigen::VectorXd> x_next,
                 Eigen::Ref<Eigen::MatrixXd> fx,
                 Eigen::Ref<Eigen::MatrixXd> fu) const override {
    Eigen::Matrix<Dual, kN, 1> xd;
    Eigen::Matrix<Dual, kM, 1> ud;
    for (int i = 0; i < kN; ++i) xd(i) = Dual(x(i), kN + kM, i);
    for (int i = 0; i < kM; ++i) ud(i) = Dual(u(i), kN + kM, kN + i);
    Eigen::Matrix<Dual, kN, 1> out;
    model_.template step<Dual>(xd, ud, out);
    for (int i = 0; i < kN; ++i) {
      x_next(i) = out(i).value();
      // A constant output has an empty derivative vector.
      if (out(i).derivatives().size() == 0) {
        fx.row(i).setZero();
        fu.row(i).setZero();
        continue;
      }
      fx.row(i) = out(i).derivatives().template head<kN>().transpose();
      fu.row(i) = out(i).derivatives().template tail<kM>().transpose();
    }
  }

  std::unique_ptr<ocp::Dynamics> clone() const override {
    return std::make_unique<ModelDynamics>(*this);
  }

  const Model& model() const { return model_; }

 private:
  Model model_;
};

/// One classical RK4 step of xdot = f(x, u) (control held over the step) for a scalar-templated
/// continuous model `f(x, u, xdot)`.
template <typename Scalar, int N, int M, class F>
void rk4_step(const F& f,
              double dt,
              const Eigen::Matrix<Scalar, N, 1>& x,
              const Eigen::Matrix<Scalar, M, 1>& u,
              Eigen::Matrix<Scalar, N, 1>& x_next) {
  Eigen::Matrix<Scalar, N, 1> k1, k2, k3, k4, y;
  f(x, u, k1);
  y = x + (0.5 * dt) * k1;
  f(y, u, k2);
  y = x + (0.5 * dt) * k2;
  f(y, u, k3);
  y = x + dt * k3;
  f(y, u, k4);
  x_next = x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace tron::experiments
