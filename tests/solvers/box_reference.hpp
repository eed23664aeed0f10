// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Independent truth for box-constrained convex problems in condensed form
//     min_u 1/2 u'H u + g'u + sum_i w_i |u_i|   s.t.   lo <= u <= hi
// (w = 0: a box QP): accelerated proximal gradient (FISTA with adaptive restart; the prox of
// w|.| + box is the clipped soft threshold), then an exact refinement: the pattern of the
// FISTA point (at lo, at hi, at 0, free with a sign) fixes a linear system whose solution is
// checked against the KKT conditions. Shares no code with the solvers.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

namespace tron::solvers::test {

struct BoxReference {
  Eigen::VectorXd u;
  bool kkt = false;  ///< the refined point satisfies the KKT conditions to 1e-9
  double value = 0.0;
  int iterations = 0;
};

inline double composite_value(const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                              const Eigen::VectorXd& w, const Eigen::VectorXd& u) {
  return 0.5 * u.dot(H * u) + g.dot(u) + w.dot(u.cwiseAbs());
}

inline BoxReference box_reference(const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                                  const Eigen::VectorXd& w, const Eigen::VectorXd& lo,
                                  const Eigen::VectorXd& hi, int max_iterations = 50000) {
  const Eigen::Index N = g.size();
  const double L = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues().maxCoeff();
  auto prox = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd out(N);
    for (Eigen::Index i = 0; i < N; ++i) {
      const double k = w[i] / L;
      const double s = v[i] > k ? v[i] - k : (v[i] < -k ? v[i] + k : 0.0);
      out[i] = std::min(std::max(s, lo[i]), hi[i]);
    }
    return out;
  };
  BoxReference ref;
  Eigen::VectorXd u = prox(Eigen::VectorXd::Zero(N)), y = u, u_prev = u;
  double momentum = 1.0;
  double previous = composite_value(H, g, w, u);
  for (int it = 0; it < max_iterations; ++it) {
    u_prev = u;
    u = prox(y - (H * y + g) / L);
    const double value = composite_value(H, g, w, u);
    if (value > previous) {  // adaptive restart
      momentum = 1.0;
      y = u;
    } else {
      const double next = 0.5 * (1.0 + std::sqrt(1.0 + 4.0 * momentum * momentum));
      y = u + ((momentum - 1.0) / next) * (u - u_prev);
      momentum = next;
    }
    previous = value;
    ref.iterations = it + 1;
    if ((u - u_prev).cwiseAbs().maxCoeff() <= 1e-13 * (1.0 + u.cwiseAbs().maxCoeff())) break;
  }
  // Refinement on the pattern of u.
  enum Kind { kLo, kHi, kZero, kFree };
  std::vector<Kind> kind(N);
  const double tol = 1e-7;
  Eigen::VectorXd x = u;
  std::vector<Eigen::Index> free;
  for (Eigen::Index i = 0; i < N; ++i) {
    if (u[i] - lo[i] <= tol) {
      kind[i] = kLo;
      x[i] = lo[i];
    } else if (hi[i] - u[i] <= tol) {
      kind[i] = kHi;
      x[i] = hi[i];
    } else if (w[i] > 0.0 && std::abs(u[i]) <= tol) {
      kind[i] = kZero;
      x[i] = 0.0;
    } else {
      kind[i] = kFree;
      free.push_back(i);
    }
  }
  if (!free.empty()) {
    const Eigen::Index f = static_cast<Eigen::Index>(free.size());
    Eigen::MatrixXd Hff(f, f);
    Eigen::VectorXd rhs(f);
    for (Eigen::Index a = 0; a < f; ++a) {
      const Eigen::Index i = free[a];
      rhs[a] = -g[i] - w[i] * (u[i] > 0.0 ? 1.0 : -1.0);
      for (Eigen::Index j = 0; j < N; ++j) {
        if (kind[j] != kFree) rhs[a] -= H(i, j) * x[j];
      }
      for (Eigen::Index b = 0; b < f; ++b) Hff(a, b) = H(i, free[b]);
    }
    const Eigen::VectorXd xf = Hff.llt().solve(rhs);
    for (Eigen::Index a = 0; a < f; ++a) x[free[a]] = xf[a];
  }
  // KKT of the refined point.
  const Eigen::VectorXd r = H * x + g;
  const double kkt_tol = 1e-9 * (1.0 + r.cwiseAbs().maxCoeff());
  bool ok = true;
  for (Eigen::Index i = 0; i < N && ok; ++i) {
    if (x[i] < lo[i] || x[i] > hi[i]) ok = false;
    const double sign_lo = lo[i] > 0.0 ? 1.0 : (lo[i] < 0.0 ? -1.0 : 1.0);   // largest subgradient
    const double sign_hi = hi[i] > 0.0 ? 1.0 : (hi[i] < 0.0 ? -1.0 : -1.0);  // smallest one
    switch (kind[i]) {
      case kFree:
        if (x[i] == 0.0 || (x[i] > 0.0) != (u[i] > 0.0)) ok = false;
        break;
      case kZero:
        if (std::abs(r[i]) > w[i] + kkt_tol) ok = false;
        break;
      case kLo:
        if (lo[i] < hi[i] && r[i] + w[i] * sign_lo < -kkt_tol) ok = false;
        break;
      case kHi:
        if (lo[i] < hi[i] && r[i] + w[i] * sign_hi > kkt_tol) ok = false;
        break;
    }
  }
  ref.u = x;
  ref.kkt = ok;
  ref.value = composite_value(H, g, w, x);
  return ref;
}

}  // namespace tron::solvers::test
