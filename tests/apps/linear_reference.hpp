// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Independent truth for linear-format problems, written for the tests only (no tron solver
// code): the problem condensed onto the controls U = (u_0, ..., u_{T-1}), its objective from
// the formula of docs/problem-format.md, the weak-duality lower bound of any simplex weights,
// and FISTA for problems whose only non-smooth terms are L1 costs on the controls.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "tron/io/linear_problem.hpp"

namespace tron::testing_reference {

/// Z = (x_0, ..., x_T, u_0, ..., u_{T-1}) = z0 + M U; J = (Z - zr)'W(Z - zr) + sum of
/// max-terms max(G Z + h), listed per step in the order of the result file's duals.
struct CondensedProblem {
  int n = 0, m = 0, T = 0;
  Eigen::VectorXd z0, zr;
  Eigen::MatrixXd M, W;
  struct Term {
    Eigen::MatrixXd G;  // K x dim(Z)
    Eigen::VectorXd h;  // K
  };
  std::vector<std::vector<Term>> stage_terms;  // [t][k]
  std::vector<Term> terminal_terms;            // [k]

  Eigen::Index x_index(int t) const { return static_cast<Eigen::Index>(t) * n; }
  Eigen::Index u_index(int t) const { return static_cast<Eigen::Index>(T + 1) * n + t * m; }
  Eigen::Index dim() const { return static_cast<Eigen::Index>(T + 1) * n + T * m; }
};

inline Eigen::VectorXd or_zero(const Eigen::VectorXd& v, int size) {
  return v.size() == 0 ? Eigen::VectorXd::Zero(size) : v;
}
inline Eigen::MatrixXd or_zero(const Eigen::MatrixXd& a, int rows, int cols) {
  return a.size() == 0 ? Eigen::MatrixXd::Zero(rows, cols) : a;
}

inline CondensedProblem condense(const io::LinearProblemSpec& s) {
  CondensedProblem c;
  c.n = s.state_dim();
  c.m = s.control_dim();
  c.T = s.horizon;
  const int n = c.n, m = c.m, T = c.T;
  const Eigen::Index nz = c.dim();
  const Eigen::Index nu = static_cast<Eigen::Index>(T) * m;
  c.z0 = Eigen::VectorXd::Zero(nz);
  c.M = Eigen::MatrixXd::Zero(nz, nu);
  c.z0.segment(0, n) = s.x0;
  const Eigen::VectorXd offset = or_zero(s.c, n);
  for (int t = 0; t < T; ++t) {
    c.z0.segment(c.x_index(t + 1), n) = s.A * c.z0.segment(c.x_index(t), n) + offset;
    c.M.middleRows(c.x_index(t + 1), n) = s.A * c.M.middleRows(c.x_index(t), n);
    c.M.block(c.x_index(t + 1), static_cast<Eigen::Index>(t) * m, n, m) += s.B;
    c.M.block(c.u_index(t), static_cast<Eigen::Index>(t) * m, m, m).setIdentity();
  }
  c.W = Eigen::MatrixXd::Zero(nz, nz);
  c.zr = Eigen::VectorXd::Zero(nz);
  const Eigen::MatrixXd Q = or_zero(s.stage.Q, n, n), R = or_zero(s.stage.R, m, m);
  for (int t = 0; t < T; ++t) {
    c.W.block(c.x_index(t), c.x_index(t), n, n) = Q;
    c.W.block(c.u_index(t), c.u_index(t), m, m) = R;
    c.zr.segment(c.x_index(t), n) = or_zero(s.stage.x_ref, n);
    c.zr.segment(c.u_index(t), m) = or_zero(s.stage.u_ref, m);
  }
  c.W.block(c.x_index(T), c.x_index(T), n, n) = or_zero(s.terminal.Q, n, n);
  c.zr.segment(c.x_index(T), n) = or_zero(s.terminal.x_ref, n);

  auto abs_term = [&](Eigen::Index index, double w) {
    CondensedProblem::Term term{Eigen::MatrixXd::Zero(2, nz), Eigen::VectorXd::Zero(2)};
    term.G(0, index) = w;
    term.G(1, index) = -w;
    return term;
  };
  auto affine_term = [&](const io::AffineMaxTermSpec& pieces, int t, bool terminal) {
    const Eigen::Index k = static_cast<Eigen::Index>(pieces.size());
    CondensedProblem::Term term{Eigen::MatrixXd::Zero(k, nz), Eigen::VectorXd::Zero(k)};
    for (Eigen::Index j = 0; j < k; ++j) {
      const io::AffinePiece& p = pieces[static_cast<std::size_t>(j)];
      if (p.ax.size() != 0) term.G.row(j).segment(c.x_index(t), n) = p.ax.transpose();
      if (!terminal && p.au.size() != 0) term.G.row(j).segment(c.u_index(t), m) = p.au.transpose();
      term.h(j) = p.b;
    }
    return term;
  };
  for (int t = 0; t < T; ++t) {
    std::vector<CondensedProblem::Term> terms;
    const Eigen::VectorXd wx = or_zero(s.stage.l1_x, n), wu = or_zero(s.stage.l1_u, m);
    for (int i = 0; i < n; ++i) {
      if (wx(i) != 0.0) terms.push_back(abs_term(c.x_index(t) + i, wx(i)));
    }
    for (int i = 0; i < m; ++i) {
      if (wu(i) != 0.0) terms.push_back(abs_term(c.u_index(t) + i, wu(i)));
    }
    for (const auto& pieces : s.stage.max_terms) terms.push_back(affine_term(pieces, t, false));
    c.stage_terms.push_back(std::move(terms));
  }
  const Eigen::VectorXd wxT = or_zero(s.terminal.l1_x, n);
  for (int i = 0; i < n; ++i) {
    if (wxT(i) != 0.0) c.terminal_terms.push_back(abs_term(c.x_index(T) + i, wxT(i)));
  }
  for (const auto& pieces : s.terminal.max_terms) {
    c.terminal_terms.push_back(affine_term(pieces, T, true));
  }
  return c;
}

/// U stacked from a control trajectory u (m x T, column t = u_t).
inline Eigen::VectorXd stack(const Eigen::MatrixXd& u) {
  return Eigen::Map<const Eigen::VectorXd>(u.data(), u.size());
}

/// The states x_0..x_T (n x (T+1)) of U.
inline Eigen::MatrixXd states(const CondensedProblem& c, const Eigen::VectorXd& U) {
  const Eigen::VectorXd Z = c.z0 + c.M * U;
  return Eigen::Map<const Eigen::MatrixXd>(Z.data(), c.n, c.T + 1);
}

/// J(U) by the formula.
inline double objective(const CondensedProblem& c, const Eigen::VectorXd& U) {
  const Eigen::VectorXd Z = c.z0 + c.M * U;
  double total = (Z - c.zr).dot(c.W * (Z - c.zr));
  for (const auto& terms : c.stage_terms) {
    for (const auto& term : terms) total += (term.G * Z + term.h).maxCoeff();
  }
  for (const auto& term : c.terminal_terms) total += (term.G * Z + term.h).maxCoeff();
  return total;
}

/// min_U (Z-zr)'W(Z-zr) + sum theta'(G Z + h): a lower bound on min J for any theta on the
/// simplices (max_j g_j >= sum_j theta_j g_j). Needs M'WM positive definite. Throws when a
/// theta is not on the simplex (to 1e-12) or its size is wrong.
inline double dual_lower_bound(const CondensedProblem& c,
                               const std::vector<std::vector<Eigen::VectorXd>>& stage_theta,
                               const std::vector<Eigen::VectorXd>& terminal_theta) {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(c.dim());
  double constant = 0.0;
  auto add = [&](const CondensedProblem::Term& term, const Eigen::VectorXd& theta) {
    if (theta.size() != term.h.size()) throw std::invalid_argument("theta of the wrong size");
    if (theta.minCoeff() < 0.0 || std::abs(theta.sum() - 1.0) > 1e-12) {
      throw std::invalid_argument("theta not on the simplex");
    }
    g += term.G.transpose() * theta;
    constant += term.h.dot(theta);
  };
  if (stage_theta.size() != c.stage_terms.size()) throw std::invalid_argument("wrong horizon");
  for (std::size_t t = 0; t < c.stage_terms.size(); ++t) {
    if (stage_theta[t].size() != c.stage_terms[t].size()) throw std::invalid_argument("terms");
    for (std::size_t k = 0; k < c.stage_terms[t].size(); ++k) add(c.stage_terms[t][k], stage_theta[t][k]);
  }
  if (terminal_theta.size() != c.terminal_terms.size()) throw std::invalid_argument("terms");
  for (std::size_t k = 0; k < c.terminal_terms.size(); ++k) add(c.terminal_terms[k], terminal_theta[k]);
  const Eigen::MatrixXd H = c.M.transpose() * c.W * c.M;
  const Eigen::VectorXd rhs = -c.M.transpose() * (c.W * (c.z0 - c.zr) + 0.5 * g);
  const Eigen::VectorXd U = H.ldlt().solve(rhs);
  const Eigen::VectorXd Z = c.z0 + c.M * U;
  return (Z - c.zr).dot(c.W * (Z - c.zr)) + g.dot(Z) + constant;
}

/// FISTA with adaptive restart on min_U q(U) + sum_t wu'|u_t| (a problem whose only
/// non-smooth terms are L1 weights on u); returns U at a prox-gradient residual below 1e-13.
inline Eigen::VectorXd fista_l1_controls(const io::LinearProblemSpec& s) {
  const CondensedProblem c = condense(s);
  const Eigen::MatrixXd H = c.M.transpose() * c.W * c.M;  // q = U'HU + g'U + const
  const Eigen::VectorXd g = 2.0 * c.M.transpose() * (c.W * (c.z0 - c.zr));
  const Eigen::VectorXd wu = or_zero(s.stage.l1_u, c.m);
  const Eigen::VectorXd w = wu.replicate(c.T, 1);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H, Eigen::EigenvaluesOnly);
  const double L = 2.0 * eig.eigenvalues().maxCoeff();
  auto prox_step = [&](const Eigen::VectorXd& y) {
    const Eigen::VectorXd v = y - (2.0 * H * y + g) / L;
    return Eigen::VectorXd((v.array().abs() - w.array() / L).max(0.0) * v.array().sign());
  };
  Eigen::VectorXd U = Eigen::VectorXd::Zero(H.rows()), Y = U;
  double a = 1.0;
  for (int k = 0; k < 1000000; ++k) {
    const Eigen::VectorXd next = prox_step(Y);
    const double a_next = 0.5 * (1.0 + std::sqrt(1.0 + 4.0 * a * a));
    // Restart the momentum when it points uphill (O'Donoghue & Candes).
    if ((Y - next).dot(next - U) > 0.0) {
      a = 1.0;
      Y = U;
      continue;
    }
    Y = next + ((a - 1.0) / a_next) * (next - U);
    const double change = (next - U).lpNorm<Eigen::Infinity>();
    U = next;
    a = a_next;
    if (change < 1e-14 * std::max(1.0, U.lpNorm<Eigen::Infinity>())) break;
  }
  return U;
}

}  // namespace tron::testing_reference
