// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// ocp::Dynamics on a generated library's dynamics_step / _linearize / _add_second_order
// (compiled_model.hpp); the integration itself is generated code (symbolic_integrator.inc),
// compiled with the model's sizes as constants.
#include <cmath>
#include <stdexcept>

#include "compiled_model.hpp"

namespace tron::python {

CompiledDynamics::CompiledDynamics(std::shared_ptr<const CompiledLibrary> library, int nx, int nu,
                                   std::shared_ptr<const CompiledParameters> parameters, double dt,
                                   bool second_order, bool linear)
    : library_(std::move(library)),
      nx_(nx),
      nu_(nu),
      parameters_(std::move(parameters)),
      dt_(dt),
      linear_(linear) {
  if (!std::isfinite(dt_) || dt_ < 0.0) {
    throw std::invalid_argument("dt = " + std::to_string(dt_) + ": must be finite and >= 0");
  }
  step_ = reinterpret_cast<Step>(library_->symbol("dynamics_step"));
  linearize_ = reinterpret_cast<Linearize>(library_->symbol("dynamics_linearize"));
  if (second_order) second_order_ = reinterpret_cast<SecondOrder>(library_->symbol("dynamics_add_second_order"));
}

void CompiledDynamics::step(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                            const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> x_next) const {
  step_(t, x.data(), u.data(), parameters_->constants(), parameters_->at(t), dt_, x_next.data());
}

void CompiledDynamics::linearize(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                 const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> x_next,
                                 Eigen::Ref<Eigen::MatrixXd> fx, Eigen::Ref<Eigen::MatrixXd> fu) const {
  linearize_(t, x.data(), u.data(), parameters_->constants(), parameters_->at(t), dt_, x_next.data(), fx.data(),
             static_cast<long>(fx.outerStride()), fu.data(), static_cast<long>(fu.outerStride()));
}

void CompiledDynamics::add_second_order(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                        const Eigen::Ref<const Eigen::VectorXd>& u,
                                        const Eigen::Ref<const Eigen::VectorXd>& weights,
                                        Eigen::Ref<Eigen::MatrixXd> qxx, Eigen::Ref<Eigen::MatrixXd> qux,
                                        Eigen::Ref<Eigen::MatrixXd> quu) const {
  if (!second_order_) return;
  second_order_(t, x.data(), u.data(), parameters_->constants(), parameters_->at(t), dt_, weights.data(),
                qxx.data(), static_cast<long>(qxx.outerStride()), qux.data(), static_cast<long>(qux.outerStride()),
                quu.data(), static_cast<long>(quu.outerStride()));
}

std::unique_ptr<ocp::Dynamics> CompiledDynamics::clone() const { return std::make_unique<CompiledDynamics>(*this); }

}  // namespace tron::python
