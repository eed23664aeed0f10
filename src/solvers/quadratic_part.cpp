// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// A QuadraticCost's value and gradient written in place, its constant Hessian copied; see
// detail/quadratic_part.hpp.
#include "tron/solvers/detail/quadratic_part.hpp"

#include <cstring>

#include "tron/core/assert.hpp"

namespace tron::solvers::detail {
namespace {

using Structure = ocp::QuadraticCost::Structure;

Structure structure_of(const Eigen::MatrixXd& M) {
  if (M.isZero(0.0)) return Structure::kZero;
  const Eigen::MatrixXd off = M - Eigen::MatrixXd(M.diagonal().asDiagonal());
  return off.isZero(0.0) ? Structure::kDiagonal : Structure::kDense;
}

// Column of a reference used at step t (constant or one per step), as QuadraticCost.
inline Eigen::Index column(const Eigen::MatrixXd& ref, int t) {
  TRON_ASSERT((ref.cols() == 1 || t < ref.cols()) && "QuadraticCost: reference too short");
  return ref.cols() == 1 ? 0 : t;
}

// d'Md for d = z - ref (M symmetric), and gradient = factor * M d (overwritten).
inline double form(const Eigen::MatrixXd& M,
                   Structure structure,
                   const Eigen::Ref<const Eigen::VectorXd>& z,
                   const double* ref,
                   double factor,
                   Eigen::Ref<Eigen::VectorXd> gradient) {
  double v = 0.0;
  const Eigen::Index size = z.size();
  switch (structure) {
    case Structure::kZero:
      for (Eigen::Index i = 0; i < size; ++i) gradient[i] = 0.0;
      break;
    case Structure::kDiagonal:
      for (Eigen::Index i = 0; i < size; ++i) {
        const double d = z[i] - ref[i];
        const double md = M(i, i) * d;
        v += d * md;
        gradient[i] = factor * md;
      }
      break;
    case Structure::kDense:
      for (Eigen::Index j = 0; j < size; ++j) {
        double md = 0.0;  // (M d)_j, M symmetric
        for (Eigen::Index i = 0; i < size; ++i) md += M(i, j) * (z[i] - ref[i]);
        v += (z[j] - ref[j]) * md;
        gradient[j] = factor * md;
      }
      break;
  }
  return v;
}

// to = from for same-sized blocks behind Refs: one memcpy when contiguous (the usual case).
inline void copy(const Eigen::MatrixXd& from, Eigen::Ref<Eigen::MatrixXd> to) {
  if (to.size() == 0) return;
  if (to.outerStride() == to.rows()) {
    std::memcpy(to.data(), from.data(), sizeof(double) * static_cast<std::size_t>(from.size()));
  } else {
    to = from;
  }
}

}  // namespace

QuadraticPart::QuadraticPart(const ocp::SmoothCost* smooth)
    : cost_(dynamic_cast<const ocp::QuadraticCost*>(smooth)) {
  if (cost_ == nullptr) return;
  const double s2 = 2.0 * cost_->scale();
  q_structure_ = structure_of(cost_->Q());
  r_structure_ = structure_of(cost_->R());
  has_cross_ = !cost_->N().isZero(0.0);
  has_linear_ = !cost_->q().isZero(0.0) || !cost_->r().isZero(0.0);
  hxx_ = s2 * cost_->Q();
  hux_ = s2 * cost_->N();
  huu_ = s2 * cost_->R();
  // Exactly what add_derivatives adds to a zero block (s2 * M entrywise, skipped when zero).
  if (q_structure_ == Structure::kZero) hxx_.setZero();
  if (r_structure_ == Structure::kZero) huu_.setZero();
  if (!has_cross_) hux_.setZero();
}

double QuadraticPart::evaluate(int t,
                               const Eigen::Ref<const Eigen::VectorXd>& x,
                               const Eigen::Ref<const Eigen::VectorXd>& u,
                               Eigen::Ref<Eigen::VectorXd> lx,
                               Eigen::Ref<Eigen::VectorXd> lu,
                               Eigen::Ref<Eigen::MatrixXd> lxx,
                               Eigen::Ref<Eigen::MatrixXd> lux,
                               Eigen::Ref<Eigen::MatrixXd> luu,
                               bool hessians) const {
  const ocp::QuadraticCost& c = *cost_;
  const Eigen::Index n = c.Q().rows(), m = c.R().rows();
  TRON_ASSERT(x.size() == n && lx.size() == n);
  const double scale = c.scale(), s2 = 2.0 * scale;
  const Eigen::MatrixXd& xref = c.state_reference();
  const double* xr = xref.data() + column(xref, t) * n;
  double v = form(c.Q(), q_structure_, x, xr, s2, lx);
  if (hessians) copy(hxx_, lxx);
  if (has_linear_) {
    for (Eigen::Index i = 0; i < n; ++i) lx[i] += scale * c.q()[i];
    v += c.q().dot(x);
  }
  const Eigen::Index mu = u.size();
  if (m == 0) {  // no control part (a terminal cost, or a stage cost without R)
    for (Eigen::Index i = 0; i < mu; ++i) lu[i] = 0.0;
    if (hessians) {
      lux.setZero();
      luu.setZero();
    }
    return scale * v;
  }
  TRON_ASSERT(mu == m && lu.size() == m);
  const Eigen::MatrixXd& uref = c.control_reference();
  const double* ur = uref.data() + column(uref, t) * m;
  v += form(c.R(), r_structure_, u, ur, s2, lu);
  if (hessians) {
    copy(huu_, luu);
    copy(hux_, lux);
  }
  if (has_cross_) {
    const Eigen::MatrixXd& N = c.N();
    for (Eigen::Index j = 0; j < n; ++j) {
      double nte = 0.0;  // (N'e)_j
      for (Eigen::Index i = 0; i < m; ++i) nte += N(i, j) * (u[i] - ur[i]);
      const double dj = x[j] - xr[j];
      v += 2.0 * dj * nte;
      lx[j] += s2 * nte;
      for (Eigen::Index i = 0; i < m; ++i) lu[i] += (s2 * dj) * N(i, j);
    }
  }
  if (has_linear_) {
    for (Eigen::Index i = 0; i < m; ++i) lu[i] += scale * c.r()[i];
    v += c.r().dot(u);
  }
  return scale * v;
}

}  // namespace tron::solvers::detail
