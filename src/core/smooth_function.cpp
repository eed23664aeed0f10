// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The ready-made smooth functions: affine, quadratic and callable-backed.
#include "tron/core/smooth_function.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace tron::core {
namespace {

bool all_finite(const Eigen::Ref<const Eigen::MatrixXd>& m) { return m.allFinite(); }

class CallbackFunction final : public SmoothFunction {
 public:
  CallbackFunction(int n, ValueCallback value, GradientCallback gradient, HessianCallback hessian)
      : n_(n),
        value_(std::move(value)),
        gradient_(std::move(gradient)),
        hessian_(std::move(hessian)) {}

  int dimension() const override { return n_; }

  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& y,
                  Eigen::VectorXd* gradient,
                  Eigen::MatrixXd* hessian) const override {
    if (gradient != nullptr) gradient_(y, *gradient);
    if (hessian != nullptr) {
      if (hessian_) {
        hessian_(y, *hessian);
      } else {
        hessian->setZero();
      }
    }
    return value_(y);
  }

  bool is_affine() const override { return !hessian_; }

 private:
  int n_;
  ValueCallback value_;
  GradientCallback gradient_;
  HessianCallback hessian_;
};

}  // namespace

AffineFunction::AffineFunction(Eigen::VectorXd a, double b) : a_(std::move(a)), b_(b) {
  if (a_.size() == 0) throw std::invalid_argument("AffineFunction: a is empty");
  if (!all_finite(a_) || !std::isfinite(b_)) {
    throw std::invalid_argument("AffineFunction: a and b must be finite");
  }
}

double AffineFunction::evaluate(const Eigen::Ref<const Eigen::VectorXd>& y,
                                Eigen::VectorXd* gradient,
                                Eigen::MatrixXd* hessian) const {
  if (gradient != nullptr) *gradient = a_;
  if (hessian != nullptr) hessian->setZero();
  return a_.dot(y) + b_;
}

QuadraticFunction::QuadraticFunction(Eigen::MatrixXd H, Eigen::VectorXd q, double c)
    : H_(std::move(H)), q_(std::move(q)), c_(c) {
  const Eigen::Index n = q_.size();
  if (n == 0) throw std::invalid_argument("QuadraticFunction: q is empty");
  if (H_.rows() != n || H_.cols() != n) {
    throw std::invalid_argument("QuadraticFunction: H is " + std::to_string(H_.rows()) + "x" +
                                std::to_string(H_.cols()) + " but q has " + std::to_string(n) +
                                " entries");
  }
  if (!all_finite(H_) || !all_finite(q_) || !std::isfinite(c_)) {
    throw std::invalid_argument("QuadraticFunction: H, q and c must be finite");
  }
  const double scale = std::max(1.0, H_.cwiseAbs().maxCoeff());
  if ((H_ - H_.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
    throw std::invalid_argument("QuadraticFunction: H must be symmetric");
  }
  Hy_.resize(n);
}

double QuadraticFunction::evaluate(const Eigen::Ref<const Eigen::VectorXd>& y,
                                   Eigen::VectorXd* gradient,
                                   Eigen::MatrixXd* hessian) const {
  Hy_.noalias() = H_ * y;
  if (gradient != nullptr) *gradient = Hy_ + q_;
  if (hessian != nullptr) *hessian = H_;
  return 0.5 * y.dot(Hy_) + q_.dot(y) + c_;
}

std::unique_ptr<SmoothFunction> make_function(int dimension,
                                              ValueCallback value,
                                              GradientCallback gradient,
                                              HessianCallback hessian) {
  if (dimension < 1) {
    throw std::invalid_argument("make_function: dimension = " + std::to_string(dimension) +
                                ": must be >= 1");
  }
  if (!value || !gradient) {
    throw std::invalid_argument("make_function: the value and gradient callbacks are required");
  }
  return std::make_unique<CallbackFunction>(dimension, std::move(value), std::move(gradient),
                                            std::move(hessian));
}

}  // namespace tron::core
