// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// AffineMaxTerm and the L1 / hinge helpers built on it; the disc-obstacle hinge.
#include "tron/ocp/max_terms.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "tron/core/assert.hpp"

namespace tron::ocp {
namespace {

Eigen::MatrixXd with_columns(Eigen::MatrixXd M, Eigen::Index k, const char* name) {
  if (M.size() == 0) return Eigen::MatrixXd(0, k);
  if (M.cols() != k) {
    throw std::invalid_argument(std::string("AffineMaxTerm: ") + name + " has " +
                                std::to_string(M.cols()) + " columns: must be K = " +
                                std::to_string(k) + " (one per piece)");
  }
  if (!M.allFinite()) {
    throw std::invalid_argument(std::string("AffineMaxTerm: ") + name +
                                " has a non-finite entry");
  }
  return M;
}

void check_weight(double weight, const char* where) {
  if (!std::isfinite(weight) || weight < 0.0) {
    throw std::invalid_argument(std::string(where) + ": weight = " + std::to_string(weight) +
                                ": must be finite and >= 0");
  }
}

}  // namespace

AffineMaxTerm::AffineMaxTerm(Eigen::MatrixXd ax, Eigen::MatrixXd au, Eigen::VectorXd b)
    : b_(std::move(b)) {
  if (b_.size() < 2) {
    throw std::invalid_argument("AffineMaxTerm: b has " + std::to_string(b_.size()) +
                                " entries: a max-term needs K >= 2 pieces");
  }
  if (!b_.allFinite()) throw std::invalid_argument("AffineMaxTerm: b has a non-finite entry");
  ax_ = with_columns(std::move(ax), b_.size(), "ax");
  au_ = with_columns(std::move(au), b_.size(), "au");
}

void AffineMaxTerm::values(int,
                           const Eigen::Ref<const Eigen::VectorXd>& x,
                           const Eigen::Ref<const Eigen::VectorXd>& u,
                           Eigen::Ref<Eigen::VectorXd> g) const {
  TRON_ASSERT(g.size() == b_.size() && x.size() >= ax_.rows() && u.size() >= au_.rows());
  // Column dot products: K and the sizes are small, so no blocked kernel.
  for (Eigen::Index j = 0; j < b_.size(); ++j) {
    double v = b_[j];
    if (ax_.rows() > 0) v += ax_.col(j).dot(x.head(ax_.rows()));
    if (au_.rows() > 0) v += au_.col(j).dot(u.head(au_.rows()));
    g[j] = v;
  }
}

void AffineMaxTerm::jacobians(int t,
                              const Eigen::Ref<const Eigen::VectorXd>& x,
                              const Eigen::Ref<const Eigen::VectorXd>& u,
                              Eigen::Ref<Eigen::VectorXd> g,
                              Eigen::Ref<Eigen::MatrixXd> gx,
                              Eigen::Ref<Eigen::MatrixXd> gu) const {
  TRON_ASSERT(gx.rows() == x.size() && gu.rows() == u.size());
  TRON_ASSERT(gx.cols() == b_.size() && gu.cols() == b_.size());
  values(t, x, u, g);
  gx.topRows(ax_.rows()) = ax_;
  gx.bottomRows(gx.rows() - ax_.rows()).setZero();
  gu.topRows(au_.rows()) = au_;
  gu.bottomRows(gu.rows() - au_.rows()).setZero();
}

bool AffineMaxTerm::is_control_l1(int* control_index, double* weight) const {
  if (b_.size() != 2 || !b_.isZero(0.0) || !ax_.isZero(0.0)) return false;
  int found = -1;
  for (Eigen::Index i = 0; i < au_.rows(); ++i) {
    if (au_(i, 0) == 0.0 && au_(i, 1) == 0.0) continue;
    if (found >= 0 || !(au_(i, 0) > 0.0) || au_(i, 1) != -au_(i, 0)) return false;
    found = static_cast<int>(i);
  }
  if (found < 0) return false;
  if (control_index) *control_index = found;
  if (weight) *weight = au_(found, 0);
  return true;
}

std::string AffineMaxTerm::validate(int state_dim, int control_dim, int) const {
  if (ax_.rows() > state_dim) {
    return "AffineMaxTerm: ax has " + std::to_string(ax_.rows()) + " rows, the state has size " +
           std::to_string(state_dim);
  }
  if (au_.rows() > control_dim) {
    if (control_dim == 0 && !au_.isZero(0.0)) {
      return "AffineMaxTerm: au is not zero: a terminal piece cannot depend on u";
    }
    if (control_dim > 0) {
      return "AffineMaxTerm: au has " + std::to_string(au_.rows()) +
             " rows, the control has size " + std::to_string(control_dim);
    }
  }
  return {};
}

std::unique_ptr<MaxTerm> AffineMaxTerm::clone() const {
  return std::make_unique<AffineMaxTerm>(*this);
}

std::unique_ptr<MaxTerm> abs_control(int index, double weight) {
  if (index < 0) {
    throw std::invalid_argument("abs_control: index = " + std::to_string(index) + ": must be >= 0");
  }
  check_weight(weight, "abs_control");
  Eigen::MatrixXd au = Eigen::MatrixXd::Zero(index + 1, 2);
  au(index, 0) = weight;
  au(index, 1) = -weight;
  return std::make_unique<AffineMaxTerm>(Eigen::MatrixXd(), std::move(au), Eigen::VectorXd::Zero(2));
}

std::unique_ptr<MaxTerm> abs_state(int index, double weight) {
  if (index < 0) {
    throw std::invalid_argument("abs_state: index = " + std::to_string(index) + ": must be >= 0");
  }
  check_weight(weight, "abs_state");
  Eigen::MatrixXd ax = Eigen::MatrixXd::Zero(index + 1, 2);
  ax(index, 0) = weight;
  ax(index, 1) = -weight;
  return std::make_unique<AffineMaxTerm>(std::move(ax), Eigen::MatrixXd(), Eigen::VectorXd::Zero(2));
}

namespace {

template <class Make>
std::vector<std::unique_ptr<MaxTerm>> l1_terms(const Eigen::Ref<const Eigen::VectorXd>& weights,
                                               const char* name,
                                               Make make) {
  std::vector<std::unique_ptr<MaxTerm>> terms;
  for (Eigen::Index i = 0; i < weights.size(); ++i) {
    if (!std::isfinite(weights[i]) || weights[i] < 0.0) {
      throw std::invalid_argument(std::string(name) + ": weights(" + std::to_string(i) + ") = " +
                                  std::to_string(weights[i]) + ": must be finite and >= 0");
    }
    if (weights[i] > 0.0) terms.push_back(make(static_cast<int>(i), weights[i]));
  }
  return terms;
}

}  // namespace

std::vector<std::unique_ptr<MaxTerm>> l1_controls(const Eigen::Ref<const Eigen::VectorXd>& weights) {
  return l1_terms(weights, "l1_controls", abs_control);
}

std::vector<std::unique_ptr<MaxTerm>> l1_states(const Eigen::Ref<const Eigen::VectorXd>& weights) {
  return l1_terms(weights, "l1_states", abs_state);
}

std::unique_ptr<MaxTerm> hinge(const Eigen::Ref<const Eigen::VectorXd>& ax,
                               const Eigen::Ref<const Eigen::VectorXd>& au,
                               double b,
                               double weight) {
  check_weight(weight, "hinge");
  if (!std::isfinite(b)) {
    throw std::invalid_argument("hinge: b = " + std::to_string(b) + ": must be finite");
  }
  Eigen::MatrixXd gx = Eigen::MatrixXd::Zero(ax.size(), 2);
  gx.col(1) = weight * ax;
  Eigen::MatrixXd gu = Eigen::MatrixXd::Zero(au.size(), 2);
  gu.col(1) = weight * au;
  Eigen::VectorXd g0(2);
  g0 << 0.0, weight * b;
  return std::make_unique<AffineMaxTerm>(std::move(gx), std::move(gu), std::move(g0));
}

DiscHinge::DiscHinge(int ix, int iy, const Eigen::Vector2d& centre, double radius, double weight)
    : ix_(ix), iy_(iy), centre_(centre), radius_(radius), weight_(weight) {
  if (ix < 0 || iy < 0 || ix == iy) {
    throw std::invalid_argument("DiscHinge: ix = " + std::to_string(ix) + ", iy = " +
                                std::to_string(iy) + ": must be >= 0 and distinct");
  }
  if (!centre.allFinite()) throw std::invalid_argument("DiscHinge: centre is not finite");
  if (!std::isfinite(radius) || radius < 0.0) {
    throw std::invalid_argument("DiscHinge: radius = " + std::to_string(radius) +
                                ": must be finite and >= 0");
  }
  check_weight(weight, "DiscHinge");
}

double DiscHinge::clearance(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  const double dx = x[ix_] - centre_[0], dy = x[iy_] - centre_[1];
  return std::sqrt(dx * dx + dy * dy) - radius_;
}

void DiscHinge::values(int,
                       const Eigen::Ref<const Eigen::VectorXd>& x,
                       const Eigen::Ref<const Eigen::VectorXd>&,
                       Eigen::Ref<Eigen::VectorXd> g) const {
  g[0] = 0.0;
  g[1] = -weight_ * clearance(x);
}

void DiscHinge::jacobians(int,
                          const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>&,
                          Eigen::Ref<Eigen::VectorXd> g,
                          Eigen::Ref<Eigen::MatrixXd> gx,
                          Eigen::Ref<Eigen::MatrixXd> gu) const {
  TRON_ASSERT(gx.rows() == x.size() && gx.cols() == 2 && gu.cols() == 2);
  const double dx = x[ix_] - centre_[0], dy = x[iy_] - centre_[1];
  const double r = std::sqrt(dx * dx + dy * dy);
  g[0] = 0.0;
  g[1] = weight_ * (radius_ - r);
  // Plain stores through the data pointers (the Refs are small and strided).
  const Eigen::Index n = gx.rows(), sx = gx.outerStride();
  double* c0 = gx.data();
  double* c1 = c0 + sx;
  for (Eigen::Index i = 0; i < n; ++i) c0[i] = c1[i] = 0.0;
  if (r > 0.0) {
    const double k = -weight_ / r;
    c1[ix_] = k * dx;
    c1[iy_] = k * dy;
  }
  const Eigen::Index m = gu.rows();
  if (m > 0) {
    double* u0 = gu.data();
    double* u1 = u0 + gu.outerStride();
    for (Eigen::Index i = 0; i < m; ++i) u0[i] = u1[i] = 0.0;
  }
}

void DiscHinge::add_weighted_hessians(int,
                                      const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>&,
                                      const Eigen::Ref<const Eigen::VectorXd>& w,
                                      Eigen::Ref<Eigen::MatrixXd> lxx,
                                      Eigen::Ref<Eigen::MatrixXd>,
                                      Eigen::Ref<Eigen::MatrixXd>) const {
  // w_2 weight hess(radius - r) = -(w_2 weight / r) (I - n n') = -(w_2 weight / r^3) (r^2 I - d d').
  const double dx = x[ix_] - centre_[0], dy = x[iy_] - centre_[1];
  const double r2 = dx * dx + dy * dy;
  if (!(r2 > 0.0) || w[1] == 0.0) return;
  const double r = std::sqrt(r2);
  const double k = -w[1] * weight_ / (r2 * r);
  lxx(ix_, ix_) += k * dy * dy;
  lxx(iy_, iy_) += k * dx * dx;
  lxx(ix_, iy_) -= k * dx * dy;
  lxx(iy_, ix_) -= k * dx * dy;
}

std::string DiscHinge::validate(int state_dim, int, int) const {
  if (std::max(ix_, iy_) >= state_dim) {
    return "DiscHinge: ix = " + std::to_string(ix_) + ", iy = " + std::to_string(iy_) +
           ": the state has size " + std::to_string(state_dim);
  }
  return {};
}

std::unique_ptr<MaxTerm> DiscHinge::clone() const { return std::make_unique<DiscHinge>(*this); }

std::unique_ptr<MaxTerm> disc_hinge(int ix, int iy, const Eigen::Vector2d& centre, double radius,
                                    double weight) {
  return std::make_unique<DiscHinge>(ix, iy, centre, radius, weight);
}

}  // namespace tron::ocp
