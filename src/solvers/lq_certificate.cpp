// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Stationarity, complementarity and the weak-duality lower bound of TRON's duals (one exact
// Riccati pass on the Lagrangian's LQ problem); see include/tron/solvers/lq_certificate.hpp.
#include "tron/solvers/lq_certificate.hpp"

#include <algorithm>
#include <cmath>

namespace tron::solvers {
namespace {

int largest_piece_count(const ocp::Problem& problem) {
  return std::max({1, problem.stage_cost().max_pieces(), problem.terminal_cost().max_pieces()});
}

}  // namespace

LqCertificate::LqCertificate(const ocp::Problem& problem)
    : problem_(&problem),
      can_bound_(problem.is_convex_linear()),
      T_(problem.horizon()),
      n_(problem.state_dim()),
      m_(problem.control_dim()),
      fx_(T_, Eigen::MatrixXd(n_, n_)),
      fu_(T_, Eigen::MatrixXd(n_, m_)),
      lxx_(T_ + 1, Eigen::MatrixXd(n_, n_)),
      lux_(T_, Eigen::MatrixXd(m_, n_)),
      luu_(T_, Eigen::MatrixXd(m_, m_)),
      lx_(T_ + 1, Eigen::VectorXd(n_)),
      lu_(T_, Eigen::VectorXd(m_)),
      k_(T_, Eigen::VectorXd(m_)),
      K_(T_, Eigen::MatrixXd(m_, n_)),
      g_(largest_piece_count(problem)),
      theta_(largest_piece_count(problem)),
      gx_(n_, largest_piece_count(problem)),
      gu_(m_, largest_piece_count(problem)),
      x_next_(n_),
      no_u_(0),
      no_lu_(0),
      no_lux_(0, n_),
      no_luu_(0, 0),
      p_(n_),
      p_next_(n_),
      grad_u_(m_),
      dx_(n_),
      Vx_(n_),
      Qx_(n_),
      Qu_(m_),
      Vxx_(n_, n_),
      Qxx_(n_, n_),
      Qux_(m_, n_),
      Quu_(m_, m_),
      VxxFx_(n_, n_),
      VxxFu_(n_, m_),
      tmp_(n_, n_),
      llt_(m_),
      u_star_(m_, T_),
      x_star_(n_, T_ + 1) {}

DualCheck LqCertificate::evaluate(const ocp::DualWeights& duals,
                                  const ocp::StateTrajectory& x,
                                  const ocp::ControlTrajectory& u,
                                  bool bound) {
  DualCheck out;
  const ocp::Dynamics& dynamics = problem_->dynamics();
  double complementarity = 0.0;
  // Derivatives of the Lagrangian f + sum theta g at (x, u): exact LQ data when convex linear.
  for (int t = 0; t <= T_; ++t) {
    const bool terminal = t == T_;
    const ocp::Cost& cost = terminal ? problem_->terminal_cost() : problem_->stage_cost();
    const auto xt = x.col(t);
    const Eigen::Ref<const Eigen::VectorXd> ut = terminal ? Eigen::Ref<const Eigen::VectorXd>(no_u_)
                                                          : Eigen::Ref<const Eigen::VectorXd>(u.col(t));
    Eigen::Ref<Eigen::VectorXd> lu = terminal ? Eigen::Ref<Eigen::VectorXd>(no_lu_)
                                              : Eigen::Ref<Eigen::VectorXd>(lu_[t]);
    Eigen::Ref<Eigen::MatrixXd> lux = terminal ? Eigen::Ref<Eigen::MatrixXd>(no_lux_)
                                               : Eigen::Ref<Eigen::MatrixXd>(lux_[t]);
    Eigen::Ref<Eigen::MatrixXd> luu = terminal ? Eigen::Ref<Eigen::MatrixXd>(no_luu_)
                                               : Eigen::Ref<Eigen::MatrixXd>(luu_[t]);
    if (!terminal) dynamics.linearize(t, xt, ut, x_next_, fx_[t], fu_[t]);
    lx_[t].setZero();
    lu.setZero();
    lxx_[t].setZero();
    lux.setZero();
    luu.setZero();
    if (cost.smooth() != nullptr) cost.smooth()->add_derivatives(t, xt, ut, lx_[t], lu, lxx_[t], lux, luu);
    const int mt = static_cast<int>(ut.size());
    for (int i = 0; i < cost.num_max_terms(); ++i) {
      const ocp::MaxTerm& term = cost.max_term(i);
      const int k = term.num_pieces();
      auto g = g_.head(k);
      auto theta = theta_.head(k);
      auto gx = gx_.leftCols(k);
      auto gu = gu_.topLeftCorner(mt, k);
      term.jacobians(t, xt, ut, g, gx, gu);
      const auto log_theta = duals.log_theta(t, i);
      theta = (log_theta.array() - log_theta.maxCoeff()).exp().matrix();
      theta /= theta.sum();
      lx_[t].noalias() += gx * theta;
      if (mt > 0) lu.noalias() += gu * theta;
      if (!term.is_affine()) term.add_weighted_hessians(t, xt, ut, theta, lxx_[t], lux, luu);
      const double top = g.maxCoeff();
      for (int j = 0; j < k; ++j) complementarity += theta[j] * (top - g[j]);
    }
  }
  // Adjoint pass: the gradient of the Lagrangian in u through the dynamics.
  double gnorm = 0.0;
  bool finite = true;
  p_ = lx_[T_];
  for (int t = T_ - 1; t >= 0; --t) {
    grad_u_ = lu_[t];
    grad_u_.noalias() += fu_[t].transpose() * p_;
    finite = finite && grad_u_.allFinite();
    if (finite) gnorm = std::max(gnorm, grad_u_.cwiseAbs().maxCoeff());
    p_next_ = lx_[t];
    p_next_.noalias() += fx_[t].transpose() * p_;
    p_.swap(p_next_);
  }
  out.gradient_norm = finite ? gnorm : std::numeric_limits<double>::quiet_NaN();
  out.complementarity = complementarity;
  if (!bound || !can_bound_) return out;

  out.strictly_convex = riccati();
  if (!out.strictly_convex) {
    out.lower_bound = -std::numeric_limits<double>::infinity();
    return out;
  }
  // The minimiser u* = u + k + K (x* - x), rolled out exactly, and the Lagrangian there.
  x_star_.col(0) = problem_->x0();
  double value = 0.0;
  for (int t = 0; t < T_; ++t) {
    dx_ = x_star_.col(t) - x.col(t);
    u_star_.col(t) = u.col(t) + k_[t];
    u_star_.col(t).noalias() += K_[t] * dx_;
    value += lagrangian_stage(problem_->stage_cost(), duals, t, x_star_.col(t), u_star_.col(t));
    dynamics.step(t, x_star_.col(t), u_star_.col(t), x_star_.col(t + 1));
  }
  value += lagrangian_stage(problem_->terminal_cost(), duals, T_, x_star_.col(T_), no_u_);
  out.lower_bound = std::isfinite(value) ? value : -std::numeric_limits<double>::infinity();
  return out;
}

double LqCertificate::lagrangian_stage(const ocp::Cost& cost,
                                       const ocp::DualWeights& duals,
                                       int t,
                                       const Eigen::Ref<const Eigen::VectorXd>& x,
                                       const Eigen::Ref<const Eigen::VectorXd>& u) {
  double value = cost.smooth() != nullptr ? cost.smooth()->value(t, x, u) : 0.0;
  for (int i = 0; i < cost.num_max_terms(); ++i) {
    const ocp::MaxTerm& term = cost.max_term(i);
    const int k = term.num_pieces();
    auto g = g_.head(k);
    auto theta = theta_.head(k);
    term.values(t, x, u, g);
    const auto log_theta = duals.log_theta(t, i);
    theta = (log_theta.array() - log_theta.maxCoeff()).exp().matrix();
    theta /= theta.sum();
    value += theta.dot(g);
  }
  return value;
}

// Exact Riccati pass (no regularisation) on the LQ data in lx_ ... luu_, fx_, fu_.
bool LqCertificate::riccati() {
  Vx_ = lx_[T_];
  Vxx_ = lxx_[T_];
  for (int t = T_ - 1; t >= 0; --t) {
    Qx_ = lx_[t];
    Qx_.noalias() += fx_[t].transpose() * Vx_;
    Qu_ = lu_[t];
    Qu_.noalias() += fu_[t].transpose() * Vx_;
    VxxFx_.noalias() = Vxx_ * fx_[t];
    VxxFu_.noalias() = Vxx_ * fu_[t];
    Qxx_ = lxx_[t];
    Qxx_.noalias() += fx_[t].transpose() * VxxFx_;
    Qux_ = lux_[t];
    Qux_.noalias() += fu_[t].transpose() * VxxFx_;
    Quu_ = luu_[t];
    Quu_.noalias() += fu_[t].transpose() * VxxFu_;
    llt_.compute(Quu_);
    if (llt_.info() != Eigen::Success) return false;
    // Pivot ratio of the Cholesky factor: a cheap, allocation-free proxy of 1 / cond(Quu).
    const double pivot_ratio = llt_.matrixLLT().diagonal().minCoeff() /
                               llt_.matrixLLT().diagonal().maxCoeff();
    if (!(pivot_ratio * pivot_ratio > rcond_threshold_)) return false;
    k_[t] = llt_.solve(Qu_);
    k_[t] *= -1.0;
    K_[t] = llt_.solve(Qux_);
    K_[t] *= -1.0;
    // V = Q minimised over du: Vx = Qx + Qux' k, Vxx = Qxx + Qux' K (exact at the minimiser).
    Vx_ = Qx_;
    Vx_.noalias() += Qux_.transpose() * k_[t];
    Vxx_ = Qxx_;
    Vxx_.noalias() += Qux_.transpose() * K_[t];
    tmp_ = Vxx_.transpose();
    Vxx_ += tmp_;
    Vxx_ *= 0.5;
  }
  return true;
}

}  // namespace tron::solvers
