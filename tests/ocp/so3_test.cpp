// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// SO(3)/SE(3) helpers against matrix exponentials by long Taylor series, their round trips, and
// their automatic derivatives (including at the identity) against central differences.
#include "tron/ocp/so3.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "models.hpp"
#include "tron/ocp/autodiff.hpp"
#include "tron/testing/derivative_check.hpp"

namespace tron::ocp {
namespace {

template <int N>
Eigen::Matrix<double, N, N> expm_series(const Eigen::Matrix<double, N, N>& M) {
  // Scaling and squaring around a Taylor series: exact to rounding for |M| up to ~10.
  const int squarings = 6;
  const Eigen::Matrix<double, N, N> A = M / std::pow(2.0, squarings);
  Eigen::Matrix<double, N, N> term = Eigen::Matrix<double, N, N>::Identity(), sum = term;
  for (int k = 1; k < 30; ++k) {
    term = (term * A / k).eval();
    sum += term;
  }
  for (int i = 0; i < squarings; ++i) sum = (sum * sum).eval();
  return sum;
}

Eigen::Vector3d direction(unsigned seed) {
  std::srand(seed);
  return Eigen::Vector3d::Random().normalized();
}

const double kAngles[] = {0.0,  1e-9, 1e-5, 9.99e-4, 1.001e-3, 0.1, 0.199, 0.201,
                          1.0,  2.0,  2.69, 2.7,    3.0,      3.14, 3.1415};

TEST(So3, ExpMatchesTheMatrixExponential) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    for (double angle : kAngles) {
      const Eigen::Vector3d r = angle * direction(seed);
      const Eigen::Matrix3d R = so3_exp(r);
      const Eigen::Matrix3d expected = expm_series<3>(skew(r));
      EXPECT_NEAR((R - expected).norm(), 0.0, 5e-14) << "angle " << angle;
      EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-14);
    }
  }
}

TEST(So3, LogInvertsExp) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    for (double angle : kAngles) {
      const Eigen::Vector3d r = angle * direction(seed);
      const Eigen::Vector3d back = so3_log(so3_exp(r));
      EXPECT_NEAR((back - r).norm(), 0.0, 1e-12 * std::max(1.0, 1.0 / (M_PI - angle)))
          << "angle " << angle << " seed " << seed;
    }
  }
  // A rotation by more than pi comes back as the equivalent rotation of angle 2 pi - angle.
  const Eigen::Vector3d axis = direction(9);
  const Eigen::Vector3d back = so3_log(so3_exp(Eigen::Vector3d(4.0 * axis)));
  EXPECT_NEAR((back + (2.0 * M_PI - 4.0) * axis).norm(), 0.0, 1e-12);
}

TEST(Se3, LeftJacobianMatchesTheTwistExponential) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    for (double angle : kAngles) {
      const Eigen::Vector3d r = angle * direction(seed);
      std::srand(100 + seed);
      const Eigen::Vector3d v = Eigen::Vector3d::Random();
      Eigen::Matrix4d twist = Eigen::Matrix4d::Zero();
      twist.topLeftCorner<3, 3>() = skew(r);
      twist.topRightCorner<3, 1>() = v;
      const Eigen::Matrix4d X = expm_series<4>(twist);
      EXPECT_NEAR((se3_left_jacobian(r) * v - X.topRightCorner<3, 1>()).norm(), 0.0, 1e-14)
          << "angle " << angle;
    }
  }
}

// f(r) = a weighted sum of exp(r)'s entries plus a weighted log of R0 exp(r): scalar test
// function for Hessians through both maps.
struct ThroughRotations {
  Eigen::Matrix3d weights, R0;
  Eigen::Vector3d log_weights;
  template <class S>
  S operator()(const Eigen::Matrix<S, 3, 1>& r, const Eigen::Matrix<S, 0, 1>&) const {
    const Eigen::Matrix<S, 3, 3> R = so3_exp(r);
    S total(0.0);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) total += weights(i, j) * R(i, j);
    }
    Eigen::Matrix<S, 3, 3> composed;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        composed(i, j) = S(0.0);
        for (int k = 0; k < 3; ++k) composed(i, j) += R0(i, k) * R(k, j);
      }
    }
    const Eigen::Matrix<S, 3, 1> w = so3_log(composed);
    const Eigen::Matrix<S, 3, 3> V = se3_left_jacobian(r);
    for (int i = 0; i < 3; ++i) total += log_weights[i] * w[i] + V(i, (i + 1) % 3);
    return total;
  }
};

TEST(So3, AutomaticDerivativesAreExactAtAndAwayFromTheIdentity) {
  ThroughRotations f;
  std::srand(4);
  f.weights = Eigen::Matrix3d::Random();
  f.log_weights = Eigen::Vector3d::Random();
  for (double r0_angle : {0.0, 0.5, 2.8}) {  // composition lands near 0, mid, and near pi
    f.R0 = so3_exp(Eigen::Vector3d(r0_angle * direction(5)));
    const AutoDiffSmoothCost<ThroughRotations, 3, 0> cost(f);
    for (double angle : {0.0, 1e-7, 1e-3, 0.3, 1.5}) {
      const Eigen::VectorXd r = angle * direction(7);
      const Eigen::VectorXd none;
      auto value = [&](const Eigen::VectorXd& y) { return cost.value(0, y, none); };
      auto gradient = [&](const Eigen::VectorXd& y) {
        Eigen::VectorXd lx = Eigen::VectorXd::Zero(3), lu;
        Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(3, 3), lux(0, 3), luu(0, 0);
        cost.add_derivatives(0, y, none, lx, lu, lxx, lux, luu);
        return lx;
      };
      Eigen::VectorXd lx = Eigen::VectorXd::Zero(3), lu;
      Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(3, 3), lux(0, 3), luu(0, 0);
      cost.add_derivatives(0, r, none, lx, lu, lxx, lux, luu);
      ASSERT_TRUE(lx.allFinite() && lxx.allFinite()) << "angle " << angle;
      const auto rg = testing::check_gradient(value, lx, r, "gradient");
      const auto rh = testing::check_hessian_from_gradient(gradient, lxx, r, "Hessian");
      EXPECT_TRUE(rg.ok) << "r0 " << r0_angle << " angle " << angle << ": " << rg.log;
      EXPECT_TRUE(rh.ok) << "r0 " << r0_angle << " angle " << angle << ": " << rh.log;
    }
  }
}

TEST(Se3, NeedleStepMatchesTheGroupExponentialAndHasExactJacobians) {
  const test_models::NeedleStep needle;
  const AutoDiffDynamics<test_models::NeedleStep, 6, 3> dynamics(needle);
  for (unsigned seed = 1; seed <= 8; ++seed) {
    std::srand(seed);
    Eigen::VectorXd x = Eigen::VectorXd::Random(6);
    if (seed <= 2) x.tail(3).setZero();  // the task starts at r = 0
    const Eigen::VectorXd u = Eigen::Vector3d(0.9, 0.5, 1.0) + 0.5 * Eigen::Vector3d::Random();
    Eigen::VectorXd next(6);
    dynamics.step(0, x, u, next);
    // Independent truth: the 4 x 4 matrix exponential.
    Eigen::Matrix4d X = Eigen::Matrix4d::Identity(), U = Eigen::Matrix4d::Zero();
    X.topLeftCorner<3, 3>() = so3_exp(Eigen::Vector3d(x.tail(3)));
    X.topRightCorner<3, 1>() = x.head(3);
    U.topLeftCorner<3, 3>() = skew(Eigen::Vector3d(u[0] * u[2], 0.0, u[1]));
    U(2, 3) = u[0];
    const Eigen::Matrix4d X_next = X * expm_series<4>(U * needle.dt);
    EXPECT_NEAR((next.head(3) - X_next.topRightCorner<3, 1>()).norm(), 0.0, 5e-14);
    EXPECT_NEAR((so3_exp(Eigen::Vector3d(next.tail(3))) - X_next.topLeftCorner<3, 3>()).norm(), 0.0,
                5e-14);
    // Jacobians against central differences.
    Eigen::VectorXd lin(6);
    Eigen::MatrixXd fx(6, 6), fu(6, 3);
    dynamics.linearize(0, x, u, lin, fx, fu);
    auto in_x = [&](const Eigen::VectorXd& y) {
      Eigen::VectorXd out(6);
      dynamics.step(0, y, u, out);
      return out;
    };
    auto in_u = [&](const Eigen::VectorXd& v) {
      Eigen::VectorXd out(6);
      dynamics.step(0, x, v, out);
      return out;
    };
    const auto rx = testing::check_jacobian(in_x, fx, x, "needle fx");
    const auto ru = testing::check_jacobian(in_u, fu, u, "needle fu");
    EXPECT_TRUE(rx.ok) << rx.log;
    EXPECT_TRUE(ru.ok) << ru.log;
  }
}

}  // namespace
}  // namespace tron::ocp
