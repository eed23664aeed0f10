// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Independent truth for convex linear problems: the condensed problem
//   min_u 1/2 u'Hc u + gc'u + c0 + sum_r max_j (P_r' u + q_r)_j
// solved through its dual over a product of simplices by accelerated projected gradient
// (FISTA with adaptive restart). Every dual iterate gives a lower bound D(lambda) and its
// primal u(lambda) an upper bound J(u): the optimum is bracketed to a certified accuracy.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "test_models.hpp"

namespace tron::solvers::test {

/// Euclidean projection of v onto the probability simplex (sort-based).
inline Eigen::VectorXd project_simplex(const Eigen::VectorXd& v) {
  std::vector<double> s(v.data(), v.data() + v.size());
  std::sort(s.begin(), s.end(), std::greater<double>());
  double cumulative = 0.0, tau = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    cumulative += s[i];
    const double candidate = (cumulative - 1.0) / static_cast<double>(i + 1);
    if (s[i] - candidate > 0.0) tau = candidate;
  }
  return (v.array() - tau).max(0.0).matrix();
}

struct DenseOptimum {
  double upper = std::numeric_limits<double>::infinity();   ///< J(u_best) >= optimum
  double lower = -std::numeric_limits<double>::infinity();  ///< D(lambda_best) <= optimum
  Eigen::VectorXd u;                                        ///< best primal point
  int iterations = 0;
};

inline DenseOptimum solve_dense(const Condensed& c, double relative_accuracy = 1e-11,
                                int max_iterations = 400000) {
  const Eigen::Index N = c.Hc.rows();
  const Eigen::LLT<Eigen::MatrixXd> llt(c.Hc);
  std::vector<Eigen::Index> offset;
  Eigen::Index total = 0;
  for (const auto& P : c.P) {
    offset.push_back(total);
    total += P.cols();
  }
  Eigen::MatrixXd P(N, total);
  Eigen::VectorXd q(total);
  for (std::size_t r = 0; r < c.P.size(); ++r) {
    P.middleCols(offset[r], c.P[r].cols()) = c.P[r];
    q.segment(offset[r], c.q[r].size()) = c.q[r];
  }
  const Eigen::MatrixXd HinvP = llt.solve(P);
  const Eigen::VectorXd Hinvg = llt.solve(c.gc);
  const Eigen::MatrixXd M = P.transpose() * HinvP;  // Hessian of -D
  const double L = std::max(1e-12, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().maxCoeff());
  auto project = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd out(v.size());
    for (std::size_t r = 0; r < c.P.size(); ++r) {
      out.segment(offset[r], c.P[r].cols()) = project_simplex(v.segment(offset[r], c.P[r].cols()));
    }
    return out;
  };
  auto primal = [&](const Eigen::VectorXd& lambda) -> Eigen::VectorXd {
    return -(Hinvg + HinvP * lambda);
  };
  auto dual_value = [&](const Eigen::VectorXd& lambda, const Eigen::VectorXd& u) {
    return 0.5 * u.dot(c.Hc * u) + c.gc.dot(u) + c.c0 + lambda.dot(P.transpose() * u + q);
  };
  Eigen::VectorXd lambda(total);
  for (std::size_t r = 0; r < c.P.size(); ++r) {
    lambda.segment(offset[r], c.P[r].cols()).setConstant(1.0 / static_cast<double>(c.P[r].cols()));
  }
  Eigen::VectorXd y = lambda, lambda_prev = lambda;
  double t_momentum = 1.0;
  DenseOptimum best;
  double previous_dual = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < max_iterations; ++k) {
    const Eigen::VectorXd uy = primal(y);
    const Eigen::VectorXd gradient = P.transpose() * uy + q;  // ascent direction of D at y
    lambda_prev = lambda;
    lambda = project(y + gradient / L);
    const Eigen::VectorXd u = primal(lambda);
    const double D = dual_value(lambda, u);
    const double J = c.value(u);
    best.lower = std::max(best.lower, D);
    if (J < best.upper) {
      best.upper = J;
      best.u = u;
    }
    best.iterations = k + 1;
    if (best.upper - best.lower <= relative_accuracy * std::max(1.0, std::abs(best.upper))) break;
    if (D < previous_dual) {  // adaptive restart
      t_momentum = 1.0;
      y = lambda;
    } else {
      const double t_next = 0.5 * (1.0 + std::sqrt(1.0 + 4.0 * t_momentum * t_momentum));
      y = lambda + ((t_momentum - 1.0) / t_next) * (lambda - lambda_prev);
      t_momentum = t_next;
    }
    previous_dual = D;
  }
  return best;
}

}  // namespace tron::solvers::test
