// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Rotations for models on SO(3) and SE(3) (e.g. the steerable needle), templated on the scalar
// so that automatic differentiation goes through them (ocp/autodiff.hpp). Rodrigues' formula
//   exp([r]x) = I + a [r]x + b [r]x^2,  a = sin(th)/th,  b = (1 - cos(th))/th^2,  th = |r|,
// its inverse (the rotation vector of R) and the left Jacobian V(r) of SE(3)'s exponential,
//   exp([[r]x, v; 0, 0]) = [[exp([r]x), V(r) v]; [0, 1]],  V = I + b [r]x + c [r]x^2,
//   c = (th - sin(th))/th^3.
// Near th = 0 the coefficients are evaluated by their series in th^2 (no sqrt), so values and
// derivatives stay exact and finite at the identity, where |r| has no derivative.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace tron::ocp {

/// [v]x, the cross-product matrix: skew(v) * w = v x w.
template <class S>
Eigen::Matrix<S, 3, 3> skew(const Eigen::Matrix<S, 3, 1>& v) {
  Eigen::Matrix<S, 3, 3> K;
  K(0, 0) = S(0.0);
  K(0, 1) = -v[2];
  K(0, 2) = v[1];
  K(1, 0) = v[2];
  K(1, 1) = S(0.0);
  K(1, 2) = -v[0];
  K(2, 0) = -v[1];
  K(2, 1) = v[0];
  K(2, 2) = S(0.0);
  return K;
}

namespace detail {

// I + alpha K + beta K^2 with K = [r]x, written out (K^2 = r r' - |r|^2 I).
template <class S>
Eigen::Matrix<S, 3, 3> rodrigues(const Eigen::Matrix<S, 3, 1>& r,
                                 const S& theta2,
                                 const S& alpha,
                                 const S& beta) {
  Eigen::Matrix<S, 3, 3> M;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      M(i, j) = beta * r[i] * r[j];
      if (i == j) M(i, j) += S(1.0) - beta * theta2;
    }
  }
  M(0, 1) -= alpha * r[2];
  M(0, 2) += alpha * r[1];
  M(1, 0) += alpha * r[2];
  M(1, 2) -= alpha * r[0];
  M(2, 0) -= alpha * r[1];
  M(2, 1) += alpha * r[0];
  return M;
}

inline constexpr double kSo3SeriesBelow = 1e-6;      // th^2 below which a, b use their series
inline constexpr double kSe3SeriesBelow = 4e-2;      // th^2 below which c uses its series

}  // namespace detail

/// The rotation matrix exp([r]x) of a rotation vector r (axis times angle, radians).
template <class S>
Eigen::Matrix<S, 3, 3> so3_exp(const Eigen::Matrix<S, 3, 1>& r) {
  using std::sin;
  using std::sqrt;
  const S theta2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
  S a, b;
  if (theta2 < S(detail::kSo3SeriesBelow)) {
    a = S(1.0) - theta2 * (S(1.0 / 6.0) - theta2 * S(1.0 / 120.0));
    b = S(0.5) - theta2 * (S(1.0 / 24.0) - theta2 * S(1.0 / 720.0));
  } else {
    const S theta = sqrt(theta2);
    const S half_sin = sin(theta * S(0.5));
    a = sin(theta) / theta;
    b = S(2.0) * half_sin * half_sin / theta2;  // (1 - cos th) / th^2 without cancellation
  }
  return detail::rodrigues(r, theta2, a, b);
}

/// The left Jacobian V(r) of SE(3): exp of the twist (r, v) moves the origin by V(r) v.
template <class S>
Eigen::Matrix<S, 3, 3> se3_left_jacobian(const Eigen::Matrix<S, 3, 1>& r) {
  using std::sin;
  using std::sqrt;
  const S theta2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
  S b, c;
  if (theta2 < S(detail::kSe3SeriesBelow)) {
    // b = 1/2 - th^2/24 + th^4/720 - th^6/40320 + th^8/3628800
    b = S(0.5) -
        theta2 * (S(1.0 / 24.0) -
                  theta2 * (S(1.0 / 720.0) - theta2 * (S(1.0 / 40320.0) - theta2 * S(1.0 / 3628800.0))));
    // c = 1/6 - th^2/120 + th^4/5040 - th^6/362880 + th^8/39916800
    c = S(1.0 / 6.0) -
        theta2 * (S(1.0 / 120.0) -
                  theta2 * (S(1.0 / 5040.0) - theta2 * (S(1.0 / 362880.0) - theta2 * S(1.0 / 39916800.0))));
  } else {
    const S theta = sqrt(theta2);
    const S half_sin = sin(theta * S(0.5));
    b = S(2.0) * half_sin * half_sin / theta2;
    c = (theta - sin(theta)) / (theta2 * theta);
  }
  return detail::rodrigues(r, theta2, b, c);
}

/// The rotation vector r of a rotation matrix R (angle in [0, pi]): so3_exp(so3_log(R)) = R.
/// Exact and smooth near the identity (series) and well conditioned up to the angle pi, where
/// the axis comes from the symmetric part of R; at exactly pi the sign of r is arbitrary.
template <class S>
Eigen::Matrix<S, 3, 1> so3_log(const Eigen::Matrix<S, 3, 3>& R) {
  using std::atan2;
  using std::sqrt;
  const S cos_theta = (R(0, 0) + R(1, 1) + R(2, 2) - S(1.0)) * S(0.5);
  Eigen::Matrix<S, 3, 1> w;  // sin(th) * axis
  w[0] = (R(2, 1) - R(1, 2)) * S(0.5);
  w[1] = (R(0, 2) - R(2, 0)) * S(0.5);
  w[2] = (R(1, 0) - R(0, 1)) * S(0.5);
  const S sin2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  Eigen::Matrix<S, 3, 1> r;
  if (cos_theta > S(0.0) && sin2 < S(detail::kSo3SeriesBelow)) {
    // th / sin(th) = asin(s) / s = 1 + s^2/6 + 3 s^4/40 + ..., s = sin(th), th < pi/2.
    const S factor = S(1.0) + sin2 * (S(1.0 / 6.0) + sin2 * S(3.0 / 40.0));
    for (int i = 0; i < 3; ++i) r[i] = factor * w[i];
  } else if (cos_theta > S(-0.9)) {
    const S sin_theta = sqrt(sin2);
    const S theta = atan2(sin_theta, cos_theta);
    const S factor = theta / sin_theta;
    for (int i = 0; i < 3; ++i) r[i] = factor * w[i];
  } else {
    // Near pi: (R + R')/2 - cos(th) I = (1 - cos(th)) a a'. Take the largest diagonal entry.
    const S one_minus_cos = S(1.0) - cos_theta;
    int k = 0;
    for (int i = 1; i < 3; ++i) {
      if (R(i, i) > R(k, k)) k = i;
    }
    Eigen::Matrix<S, 3, 1> axis;
    axis[k] = sqrt((R(k, k) - cos_theta) / one_minus_cos);
    for (int i = 0; i < 3; ++i) {
      if (i != k) axis[i] = (R(i, k) + R(k, i)) * S(0.5) / (one_minus_cos * axis[k]);
    }
    S projection = axis[0] * w[0] + axis[1] * w[1] + axis[2] * w[2];  // sin(th) >= 0 along a
    if (projection < S(0.0)) {
      for (int i = 0; i < 3; ++i) axis[i] = -axis[i];
      projection = -projection;
    }
    const S theta = atan2(projection, cos_theta);
    for (int i = 0; i < 3; ++i) r[i] = theta * axis[i];
  }
  return r;
}

}  // namespace tron::ocp
