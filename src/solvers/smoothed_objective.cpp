// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// TRON's smoothed objective: log-sum-exp of every max-term with the current duals and eta.
#include "tron/solvers/smoothed_objective.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tron/core/assert.hpp"
#include "tron/core/smoothing.hpp"

namespace tron::solvers {
namespace {

int largest_piece_count(const ocp::Problem& problem) {
  return std::max({1, problem.stage_cost().max_pieces(), problem.terminal_cost().max_pieces()});
}

}  // namespace

SmoothedObjective::SmoothedObjective(const ocp::Problem& problem,
                                     const ocp::DualWeights& duals,
                                     double eta)
    : problem_(&problem),
      table_(problem),
      duals_(&duals),
      eta_(eta),
      n_(problem.state_dim()),
      m_(problem.control_dim()),
      g_(largest_piece_count(problem)),
      lambda_(largest_piece_count(problem)),
      gx_(n_, largest_piece_count(problem)),
      gu_(m_, largest_piece_count(problem)),
      G_(n_ + m_, largest_piece_count(problem)),
      scratch_(n_ + m_, largest_piece_count(problem)),
      H_(n_ + m_, n_ + m_) {
  set_eta(eta);
  set_duals(duals);
}

void SmoothedObjective::set_eta(double eta) {
  if (!(eta > 0.0) || !std::isfinite(eta)) {
    throw std::invalid_argument("SmoothedObjective: eta = " + std::to_string(eta) +
                                ": must be finite and > 0");
  }
  eta_ = eta;
}

void SmoothedObjective::set_duals(const ocp::DualWeights& duals) {
  if (duals.horizon() != problem_->horizon() ||
      duals.num_stage_terms() != problem_->stage_cost().num_max_terms() ||
      duals.num_terminal_terms() != problem_->terminal_cost().num_max_terms()) {
    throw std::invalid_argument("SmoothedObjective: duals are not sized for the problem");
  }
  duals_ = &duals;
}

namespace {

// eta log(theta_1 exp(a u / eta) + theta_2 exp(-a u / eta)) and its weights, shifted by the
// larger exponent (as core::smooth_max, for two pieces).
inline double smooth_abs(double au, double log_theta1, double log_theta2, double eta,
                         double* lambda1, double* lambda2) {
  const double z1 = log_theta1 + au / eta;
  const double z2 = log_theta2 - au / eta;
  if (z1 >= z2) {
    const double r = std::exp(z2 - z1);
    *lambda1 = 1.0 / (1.0 + r);
    *lambda2 = r * *lambda1;
    return au + eta * (log_theta1 + std::log1p(r));
  }
  const double r = std::exp(z1 - z2);
  *lambda2 = 1.0 / (1.0 + r);
  *lambda1 = r * *lambda2;
  return -au + eta * (log_theta2 + std::log1p(r));
}

}  // namespace

double SmoothedObjective::value(int t,
                                const Eigen::Ref<const Eigen::VectorXd>& x,
                                const Eigen::Ref<const Eigen::VectorXd>& u) {
  const ocp::Cost& cost = t < problem_->horizon() ? problem_->stage_cost()
                                                  : problem_->terminal_cost();
  double total = cost.smooth() != nullptr ? cost.smooth()->value(t, x, u) : 0.0;
  const int m = static_cast<int>(u.size());
  for (int i = 0; i < cost.num_max_terms(); ++i) {
    const detail::TermEntry& e = table_.entry(t, i);
    const auto log_theta = duals_->log_theta(t, i);
    if (e.kind == detail::TermKind::kControlAbs) {
      double l1 = 0.0, l2 = 0.0;
      total += smooth_abs(e.a * u[e.index], log_theta[0], log_theta[1], eta_, &l1, &l2);
      continue;
    }
    auto g = g_.head(e.pieces);
    if (e.kind == detail::TermKind::kAffine) {
      g = table_.b(e, m);
      g.noalias() += table_.gx(e).transpose() * x;
      if (m > 0) g.noalias() += table_.gu(e, m).transpose() * u;
    } else {
      cost.max_term(i).values(t, x, u, g);
    }
    total += core::smooth_max_value(g, log_theta, eta_);
  }
  return total;
}

double SmoothedObjective::derivatives(int t,
                                      const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& u,
                                      Eigen::Ref<Eigen::VectorXd> lx,
                                      Eigen::Ref<Eigen::VectorXd> lu,
                                      Eigen::Ref<Eigen::MatrixXd> lxx,
                                      Eigen::Ref<Eigen::MatrixXd> lux,
                                      Eigen::Ref<Eigen::MatrixXd> luu) {
  const ocp::Cost& cost = t < problem_->horizon() ? problem_->stage_cost()
                                                  : problem_->terminal_cost();
  const int m = static_cast<int>(u.size());  // 0 at the terminal step
  lx.setZero();
  lu.setZero();
  lxx.setZero();
  lux.setZero();
  luu.setZero();
  double total = 0.0;
  if (cost.smooth() != nullptr) total = cost.smooth()->add_derivatives(t, x, u, lx, lu, lxx, lux, luu);
  for (int i = 0; i < cost.num_max_terms(); ++i) {
    const detail::TermEntry& e = table_.entry(t, i);
    const auto log_theta = duals_->log_theta(t, i);
    if (e.kind == detail::TermKind::kControlAbs) {
      // Gradient a (lambda_1 - lambda_2), curvature (1/eta) 4 a^2 lambda_1 lambda_2.
      double l1 = 0.0, l2 = 0.0;
      total += smooth_abs(e.a * u[e.index], log_theta[0], log_theta[1], eta_, &l1, &l2);
      lu[e.index] += e.a * (l1 - l2);
      luu(e.index, e.index) += 4.0 * e.a * e.a * l1 * l2 / eta_;
      continue;
    }
    const ocp::MaxTerm& term = cost.max_term(i);
    const int k = e.pieces;
    auto g = g_.head(k);
    auto lambda = lambda_.head(k);
    auto gx = gx_.leftCols(k);
    auto gu = gu_.topLeftCorner(m, k);
    if (e.kind == detail::TermKind::kAffine) {
      gx = table_.gx(e);
      gu = table_.gu(e, m);
      g = table_.b(e, m);
      g.noalias() += gx.transpose() * x;
      if (m > 0) g.noalias() += gu.transpose() * u;
    } else {
      term.jacobians(t, x, u, g, gx, gu);
    }
    total += core::smooth_max(g, log_theta, eta_, lambda);
    core::add_smoothed_gradient(lambda, gx, lx);
    if (m > 0) core::add_smoothed_gradient(lambda, gu, lu);
    if (e.kind == detail::TermKind::kGeneral && !term.is_affine()) {
      term.add_weighted_hessians(t, x, u, lambda, lxx, lux, luu);
    }
    // Curvature of the log-sum-exp over the stacked variable (x, u).
    auto G = G_.topLeftCorner(n_ + m, k);
    G.topRows(n_) = gx;
    if (m > 0) G.bottomRows(m) = gu;
    auto H = H_.topLeftCorner(n_ + m, n_ + m);
    H.setZero();
    auto scratch = scratch_.topLeftCorner(n_ + m, k);
    core::add_smoothing_curvature(lambda, G, eta_, H, scratch);
    lxx += H.topLeftCorner(n_, n_);
    if (m > 0) {
      lux += H.bottomLeftCorner(m, n_);
      luu += H.bottomRightCorner(m, m);
    }
  }
  return total;
}

}  // namespace tron::solvers
