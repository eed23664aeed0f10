// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Test support: lasso instances F(w) = |Xw - y|^2 / N + rho |w|_1 and their exact optimum by
// cyclic coordinate descent with soft thresholding, run to machine precision: an independent
// method to check TRON and the baselines against.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <random>

#include "tron/core/structured_objective.hpp"

namespace tron::core::testing_support {

struct LassoInstance {
  Eigen::MatrixXd A;  // X'X / N
  Eigen::VectorXd b;  // X'y / N
  double c = 0.0;     // y'y / N
  double rho = 0.0;

  int n() const { return static_cast<int>(b.size()); }

  static LassoInstance from_data(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, double rho) {
    LassoInstance l;
    const double N = static_cast<double>(X.rows());
    l.A = X.transpose() * X / N;
    l.b = X.transpose() * y / N;
    l.c = y.squaredNorm() / N;
    l.rho = rho;
    return l;
  }

  /// N x n Gaussian design with a sparse truth; rho at a third of the largest |grad_i f(0)|,
  /// so that a good share of the optimum's coordinates are exactly zero.
  static LassoInstance random(int N, int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    Eigen::MatrixXd X(N, n);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < n; ++j) X(i, j) = normal(rng);
    Eigen::VectorXd truth = Eigen::VectorXd::Zero(n);
    for (int j = 0; j < n; j += 3) truth[j] = normal(rng);
    Eigen::VectorXd y = X * truth;
    for (int i = 0; i < N; ++i) y[i] += 0.5 * normal(rng);
    LassoInstance l = from_data(X, y, 1.0);
    l.rho = (2.0 * l.b).cwiseAbs().maxCoeff() / 3.0;
    return l;
  }

  double objective(const Eigen::VectorXd& w) const {
    return w.dot(A * w) - 2.0 * b.dot(w) + c + rho * w.lpNorm<1>();
  }
  Eigen::VectorXd gradient(const Eigen::VectorXd& w) const { return 2.0 * (A * w - b); }

  /// Cyclic coordinate descent: w_i = S(b_i - sum_{j != i} A_ij w_j, rho / 2) / A_ii, swept
  /// until no coordinate moves by more than 1e-16 max(1, |w|_inf) (machine precision).
  Eigen::VectorXd coordinate_descent() const {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(n());
    for (int sweep = 0; sweep < 200000; ++sweep) {
      double change = 0.0;
      for (int i = 0; i < n(); ++i) {
        const double r = b[i] - A.row(i).dot(w) + A(i, i) * w[i];
        const double shrunk = std::max(std::abs(r) - 0.5 * rho, 0.0);
        const double updated = std::copysign(shrunk, r) / A(i, i);
        change = std::max(change, std::abs(updated - w[i]));
        w[i] = shrunk == 0.0 ? 0.0 : updated;
      }
      if (change <= 1e-16 * std::max(1.0, w.lpNorm<Eigen::Infinity>())) break;
    }
    return w;
  }

  /// The structured objective: f = w'Aw - 2b'w + c as 1/2 w'(2A)w + (-2b)'w + c, plus L1.
  StructuredObjective objective_function() const {
    StructuredObjective F(n());
    F.set_smooth(std::make_unique<QuadraticFunction>(2.0 * A, -2.0 * b, c));
    F.add_l1(Eigen::VectorXd::Constant(n(), rho));
    return F;
  }
};

}  // namespace tron::core::testing_support
