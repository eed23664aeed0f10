// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// LinearDynamics: validation and the two matrix-vector products of a step.
#include "tron/ocp/linear_dynamics.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "tron/core/assert.hpp"

namespace tron::ocp {
namespace {

std::string dims(const Eigen::MatrixXd& M) {
  return std::to_string(M.rows()) + " x " + std::to_string(M.cols());
}

}  // namespace

LinearDynamics::LinearDynamics(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::VectorXd c)
    : A_(std::move(A)), B_(std::move(B)), c_(std::move(c)) {
  if (A_.rows() < 1 || A_.rows() != A_.cols()) {
    throw std::invalid_argument("LinearDynamics: A is " + dims(A_) + ": must be square, n >= 1");
  }
  if (B_.rows() != A_.rows() || B_.cols() < 1) {
    throw std::invalid_argument("LinearDynamics: B is " + dims(B_) + ": must be n x m with n = " +
                                std::to_string(A_.rows()) + " and m >= 1");
  }
  if (c_.size() == 0) c_ = Eigen::VectorXd::Zero(A_.rows());
  if (c_.size() != A_.rows()) {
    throw std::invalid_argument("LinearDynamics: c has size " + std::to_string(c_.size()) +
                                ": must be n = " + std::to_string(A_.rows()));
  }
  if (!A_.allFinite()) throw std::invalid_argument("LinearDynamics: A has a non-finite entry");
  if (!B_.allFinite()) throw std::invalid_argument("LinearDynamics: B has a non-finite entry");
  if (!c_.allFinite()) throw std::invalid_argument("LinearDynamics: c has a non-finite entry");
}

void LinearDynamics::step(int,
                          const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>& u,
                          Eigen::Ref<Eigen::VectorXd> x_next) const {
  TRON_ASSERT(x.size() == A_.rows() && u.size() == B_.cols() && x_next.size() == A_.rows());
  x_next = c_;
  x_next.noalias() += A_ * x;
  x_next.noalias() += B_ * u;
}

void LinearDynamics::linearize(int t,
                               const Eigen::Ref<const Eigen::VectorXd>& x,
                               const Eigen::Ref<const Eigen::VectorXd>& u,
                               Eigen::Ref<Eigen::VectorXd> x_next,
                               Eigen::Ref<Eigen::MatrixXd> fx,
                               Eigen::Ref<Eigen::MatrixXd> fu) const {
  step(t, x, u, x_next);
  fx = A_;
  fu = B_;
}

std::unique_ptr<Dynamics> LinearDynamics::clone() const {
  return std::make_unique<LinearDynamics>(*this);
}

LinearDynamics linearization(const Dynamics& dynamics,
                             const Eigen::Ref<const Eigen::VectorXd>& x_bar,
                             const Eigen::Ref<const Eigen::VectorXd>& u_bar,
                             int t) {
  const int n = dynamics.state_dim(), m = dynamics.control_dim();
  if (x_bar.size() != n || u_bar.size() != m) {
    throw std::invalid_argument("linearization: x_bar has size " + std::to_string(x_bar.size()) +
                                " and u_bar " + std::to_string(u_bar.size()) +
                                ", the dynamics take " + std::to_string(n) + " and " +
                                std::to_string(m));
  }
  if (!x_bar.allFinite() || !u_bar.allFinite()) {
    throw std::invalid_argument("linearization: x_bar or u_bar is not finite");
  }
  Eigen::VectorXd next(n);
  Eigen::MatrixXd A(n, n), B(n, m);
  dynamics.linearize(t, x_bar, u_bar, next, A, B);
  Eigen::VectorXd c = next - A * x_bar - B * u_bar;
  return LinearDynamics(std::move(A), std::move(B), std::move(c));
}

}  // namespace tron::ocp
