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
SmoothedObjective::SmoothedObjective(const ocp::Problem& problem,
                                     const ocp::DualWeights& duals,
                                     double eta)
    : problem_(&problem),
      table_(problem),
      duals_(&duals),
      eta_(eta),
      n_(problem.state_dim()),
      m_(problem.control_dim()),
      pieces_(problem),
      lambda_(pieces_.g.size()),
      d_(n_ + m_),
      G_(n_ + m_, pieces_.g.size()),
      scratch_(n_ + m_, pieces_.g.size()),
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

// Two pieces: eta log(theta_1 exp(g_1 / eta) + theta_2 exp(g_2 / eta)) and its weights, shifted
// by the larger exponent (as core::smooth_max; the first maximiser on ties).
inline double smooth_max2(double g1,
                          double g2,
                          double log_theta1,
                          double log_theta2,
                          double eta,
                          double* lambda1,
                          double* lambda2) {
  const double z1 = log_theta1 + g1 / eta;
  const double z2 = log_theta2 + g2 / eta;
  if (z1 >= z2) {
    const double r = std::exp(z2 - z1);
    *lambda1 = 1.0 / (1.0 + r);
    *lambda2 = r * *lambda1;
    return g1 + eta * (log_theta1 + std::log1p(r));
  }
  const double r = std::exp(z1 - z2);
  *lambda2 = 1.0 / (1.0 + r);
  *lambda1 = r * *lambda2;
  return g2 + eta * (log_theta2 + std::log1p(r));
}

// The |a u_i| terms of a step (pieces g = a u_i and -g), smoothed kAbsBatch at a time so that
// their exponentials and logarithms are one vectorised Eigen exp and log each instead of a libm
// exp and log1p per term. Unused lanes hold zeros and are ignored.
constexpr int kAbsBatch = 4;
using AbsArray = Eigen::Array<double, kAbsBatch, 1>;

struct AbsBatch {
  int count = 0;
  AbsArray g = AbsArray::Zero();    // a u_i
  AbsArray lt1 = AbsArray::Zero();  // log theta of the pieces g and -g
  AbsArray lt2 = AbsArray::Zero();
  int index[kAbsBatch] = {0, 0, 0, 0};
  double a[kAbsBatch] = {0.0, 0.0, 0.0, 0.0};

  void add(double a_i, int i, double u_i, const double* lt) {
    a[count] = a_i;
    index[count] = i;
    g[count] = a_i * u_i;
    lt1[count] = lt[0];
    lt2[count] = lt[1];
    ++count;
  }
  void clear() {
    count = 0;
    g.setZero();
    lt1.setZero();
    lt2.setZero();
  }

  // Smoothed values eta log(theta_1 e^{g/eta} + theta_2 e^{-g/eta}) summed over the batch, and
  // the weights of the two pieces (softmax of z = log theta + (g, -g)/eta; the first maximiser
  // on ties, as core::smooth_max).
  double smooth(double eta, AbsArray& lambda1, AbsArray& lambda2) const {
    const AbsArray z1 = lt1 + g / eta;
    const AbsArray z2 = lt2 - g / eta;
    const AbsArray gap = -(z1 - z2).abs();  // <= 0
    // Below -708 exp(gap) < 3.3e-308 (and Eigen's exp clamps its argument): take 0 there,
    // which keeps denormals out of the arithmetic.
    const AbsArray r = (gap < -708.0).select(AbsArray::Zero(), gap.exp());
    const AbsArray s = 1.0 + r;
    const AbsArray big = s.inverse();
    const AbsArray small = r * big;
    // log1p(r) from log(1 + r) with the correction r / ((1 + r) - 1) (exact for s = 1).
    const AbsArray log1p_r = (s == 1.0).select(r, s.log() * (r / (s - 1.0)));
    const AbsArray value = eta * (z1.max(z2) + log1p_r);
    const auto first = z1 >= z2;
    lambda1 = first.select(big, small);
    lambda2 = first.select(small, big);
    double total = 0.0;
    for (int j = 0; j < count; ++j) total += value[j];
    return total;
  }
};

// Log-weights of the terms of step t, one after another (DualWeights stores them flat).
inline const double* step_log_theta(const ocp::DualWeights& duals, int t, int terms) {
  return terms > 0 ? duals.log_theta(t, 0).data() : nullptr;
}

}  // namespace

double SmoothedObjective::value(int t,
                                const Eigen::Ref<const Eigen::VectorXd>& x,
                                const Eigen::Ref<const Eigen::VectorXd>& u) {
  const ocp::Cost& cost = t < problem_->horizon() ? problem_->stage_cost()
                                                  : problem_->terminal_cost();
  double total = cost.smooth() != nullptr ? cost.smooth()->value(t, x, u) : 0.0;
  const int terms = cost.num_max_terms();
  const double* log_theta = step_log_theta(*duals_, t, terms);
  double l1 = 0.0, l2 = 0.0;
  AbsBatch batch;
  AbsArray lambda1, lambda2;
  for (int i = 0; i < terms; ++i) {
    const detail::TermEntry& e = table_.entry(t, i);
    const int k = e.pieces;
    if (e.kind == detail::TermKind::kControlAbs) {
      batch.add(e.a, e.index, u[e.index], log_theta);
      if (batch.count == kAbsBatch) {
        total += batch.smooth(eta_, lambda1, lambda2);
        batch.clear();
      }
    } else {
      const auto g = table_.evaluate(cost, t, i, e, x, u, false, pieces_).g;
      total +=
          k == 2 ? smooth_max2(g[0], g[1], log_theta[0], log_theta[1], eta_, &l1, &l2)
                 : core::smooth_max_value(g, Eigen::Map<const Eigen::VectorXd>(log_theta, k), eta_);
    }
    log_theta += k;
  }
  if (batch.count > 0) total += batch.smooth(eta_, lambda1, lambda2);
  return total;
}

double SmoothedObjective::evaluate(int t,
                                   const Eigen::Ref<const Eigen::VectorXd>& x,
                                   const Eigen::Ref<const Eigen::VectorXd>& u,
                                   Eigen::Ref<Eigen::VectorXd> lx,
                                   Eigen::Ref<Eigen::VectorXd> lu,
                                   Eigen::Ref<Eigen::MatrixXd> lxx,
                                   Eigen::Ref<Eigen::MatrixXd> lux,
                                   Eigen::Ref<Eigen::MatrixXd> luu,
                                   bool hessians) {
  const ocp::Cost& cost = t < problem_->horizon() ? problem_->stage_cost()
                                                  : problem_->terminal_cost();
  const int m = static_cast<int>(u.size());  // 0 at the terminal step
  detail::set_zero(lx);
  detail::set_zero(lu);
  detail::set_zero(lxx);
  detail::set_zero(lux);
  detail::set_zero(luu);
  double total = 0.0;
  if (cost.smooth() != nullptr) total = cost.smooth()->add_derivatives(t, x, u, lx, lu, lxx, lux, luu);
  const int terms = cost.num_max_terms();
  const double* log_theta = step_log_theta(*duals_, t, terms);
  AbsBatch batch;
  AbsArray lambda1, lambda2;
  // Gradient a (lambda_1 - lambda_2), curvature (1/eta) 4 a^2 lambda_1 lambda_2 (for the
  // gradient pass too: it is free here).
  const auto flush = [&]() {
    total += batch.smooth(eta_, lambda1, lambda2);
    for (int j = 0; j < batch.count; ++j) {
      const double a = batch.a[j];
      const int r = batch.index[j];
      lu[r] += a * (lambda1[j] - lambda2[j]);
      luu(r, r) += 4.0 * a * a * lambda1[j] * lambda2[j] / eta_;
    }
    batch.clear();
  };
  for (int i = 0; i < terms; ++i) {
    const detail::TermEntry& e = table_.entry(t, i);
    const int k = e.pieces;
    const double* lt = log_theta;
    log_theta += k;
    double l1 = 0.0, l2 = 0.0;
    if (e.kind == detail::TermKind::kControlAbs) {
      batch.add(e.a, e.index, u[e.index], lt);
      if (batch.count == kAbsBatch) flush();
      continue;
    }
    const detail::TermPieces p = table_.evaluate(cost, t, i, e, x, u, true, pieces_);
    auto lambda = lambda_.head(k);
    if (k == 2) {
      // lambda_1 grad g_1 + lambda_2 grad g_2, and the curvature of the log-sum-exp, which for
      // two pieces is rank one: (lambda_1 lambda_2 / eta) d d' with d = grad g_1 - grad g_2.
      total += smooth_max2(p.g[0], p.g[1], lt[0], lt[1], eta_, &l1, &l2);
      lambda[0] = l1;
      lambda[1] = l2;
      const double c = l1 * l2 / eta_;
      for (int r = 0; r < n_; ++r) {
        lx[r] += l1 * p.gx(r, 0) + l2 * p.gx(r, 1);
        d_[r] = p.gx(r, 0) - p.gx(r, 1);
      }
      bool du_zero = true;
      for (int r = 0; r < m; ++r) {
        lu[r] += l1 * p.gu(r, 0) + l2 * p.gu(r, 1);
        d_[n_ + r] = p.gu(r, 0) - p.gu(r, 1);
        du_zero = du_zero && d_[n_ + r] == 0.0;
      }
      if (hessians && c != 0.0) {
        for (int col = 0; col < n_; ++col) {
          const double s = c * d_[col];
          if (s == 0.0) continue;
          for (int r = 0; r < n_; ++r) lxx(r, col) += s * d_[r];
          if (!du_zero) {
            for (int r = 0; r < m; ++r) lux(r, col) += s * d_[n_ + r];
          }
        }
        if (!du_zero) {
          for (int col = 0; col < m; ++col) {
            const double s = c * d_[n_ + col];
            for (int r = 0; r < m; ++r) luu(r, col) += s * d_[n_ + r];
          }
        }
      }
    } else {
      total += core::smooth_max(p.g, Eigen::Map<const Eigen::VectorXd>(lt, k), eta_, lambda);
      core::add_smoothed_gradient(lambda, p.gx, lx);
      if (m > 0) core::add_smoothed_gradient(lambda, p.gu, lu);
      if (!hessians) continue;
      // Curvature of the log-sum-exp over the stacked variable (x, u).
      auto G = G_.topLeftCorner(n_ + m, k);
      G.topRows(n_) = p.gx;
      if (m > 0) G.bottomRows(m) = p.gu;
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
    if (hessians && e.curved)
      cost.max_term(i).add_weighted_hessians(t, x, u, lambda, lxx, lux, luu);
  }
  if (batch.count > 0) flush();
  return total;
}

}  // namespace tron::solvers
