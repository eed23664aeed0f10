// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// QuadraticCost: values and derivatives by column sweeps (no temporaries, so no allocation),
// convexity by one symmetric eigen-decomposition per change of Q, R, N or the scale.
#include "tron/ocp/quadratic_cost.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "tron/core/assert.hpp"

namespace tron::ocp {
namespace {

std::string dims(const Eigen::MatrixXd& M) {
  return std::to_string(M.rows()) + " x " + std::to_string(M.cols());
}

void require_finite(const Eigen::MatrixXd& M, const char* name) {
  if (!M.allFinite()) {
    throw std::invalid_argument(std::string("QuadraticCost: ") + name + " has a non-finite entry");
  }
}

Eigen::MatrixXd symmetrised(Eigen::MatrixXd M, const char* name) {
  if (M.rows() != M.cols()) {
    throw std::invalid_argument(std::string("QuadraticCost: ") + name + " is " + dims(M) +
                                ": must be square");
  }
  require_finite(M, name);
  return 0.5 * (M + M.transpose());
}

// Column of a reference matrix used at step t: constant (one column) or column t.
inline Eigen::Index reference_column(const Eigen::MatrixXd& ref, int t) {
  TRON_ASSERT((ref.cols() == 1 || t < ref.cols()) && "QuadraticCost: reference too short");
  return ref.cols() == 1 ? 0 : t;
}

// How a weight matrix is applied: skipped, as its diagonal, or in full.
inline QuadraticCost::Structure structure_of(const Eigen::MatrixXd& M) {
  if (M.isZero(0.0)) return QuadraticCost::Structure::kZero;
  const Eigen::MatrixXd off = M - Eigen::MatrixXd(M.diagonal().asDiagonal());
  return off.isZero(0.0) ? QuadraticCost::Structure::kDiagonal : QuadraticCost::Structure::kDense;
}

// What the kernels below do with a gradient: nothing (value), add to it (add_derivatives) or
// write it (write_derivatives).
enum class Update { kNone, kAdd, kWrite };

// sum_i a_i (z_i - ref_i): by Eigen's dot for kNone and kAdd, in index order for kWrite (each
// keeps the rounding its callers' results were established with).
template <Update kUpdate, class A, class Z, class Ref>
inline double dot_difference(const A& a, const Z& z, const Ref& ref) {
  if constexpr (kUpdate == Update::kWrite) {
    double s = 0.0;
    for (Eigen::Index i = 0; i < z.size(); ++i) s += a[i] * (z[i] - ref[i]);
    return s;
  } else {
    return a.dot(z - ref);
  }
}

// Returns d'Md for d = z - ref (M symmetric) and updates `gradient` (z.size() entries; null for
// kNone) by factor * M d; kWrite sets every entry, also when M is zero. One pass over M; no
// temporaries. (Raw pointers: the callers' Refs then stay in registers.)
template <Update kUpdate>
inline double quadratic_form(const Eigen::MatrixXd& M,
                             QuadraticCost::Structure structure,
                             const Eigen::Ref<const Eigen::VectorXd>& z,
                             const Eigen::MatrixXd::ConstColXpr& ref,
                             double factor,
                             double* gradient) {
  auto update = [gradient](Eigen::Index i, double g) {
    if constexpr (kUpdate == Update::kAdd) gradient[i] += g;
    if constexpr (kUpdate == Update::kWrite) gradient[i] = g;
  };
  double v = 0.0;
  switch (structure) {
    case QuadraticCost::Structure::kZero:
      if constexpr (kUpdate == Update::kWrite) {
        for (Eigen::Index i = 0; i < z.size(); ++i) gradient[i] = 0.0;
      }
      break;
    case QuadraticCost::Structure::kDiagonal:
      for (Eigen::Index i = 0; i < z.size(); ++i) {
        const double d = z[i] - ref[i];
        const double md = M(i, i) * d;
        v += d * md;
        update(i, factor * md);
      }
      break;
    case QuadraticCost::Structure::kDense:
      for (Eigen::Index j = 0; j < z.size(); ++j) {
        const double md = dot_difference<kUpdate>(M.col(j), z, ref);  // (M d)_j, M symmetric
        v += (z[j] - ref[j]) * md;
        update(j, factor * md);
      }
      break;
  }
  return v;
}

// v + 2 (u - ur)'N(x - xr), each column's share added to v in turn; unless kNone also adds the
// gradient s2 N'(u - ur) to lx and s2 N (x - xr) to lu.
template <Update kUpdate>
inline double add_cross_term(double v,
                             const Eigen::MatrixXd& N,
                             const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::MatrixXd::ConstColXpr& xr,
                             const Eigen::Ref<const Eigen::VectorXd>& u,
                             const Eigen::MatrixXd::ConstColXpr& ur,
                             double s2,
                             double* lx,
                             double* lu) {
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double nte = dot_difference<kUpdate>(N.col(j), u, ur);  // (N'e)_j
    const double dj = x[j] - xr[j];
    v += 2.0 * dj * nte;
    if constexpr (kUpdate != Update::kNone) lx[j] += s2 * nte;
    if constexpr (kUpdate == Update::kAdd) {
      Eigen::Map<Eigen::VectorXd>(lu, u.size()) += (s2 * dj) * N.col(j);
    }
    if constexpr (kUpdate == Update::kWrite) {
      for (Eigen::Index i = 0; i < u.size(); ++i) lu[i] += (s2 * dj) * N(i, j);
    }
  }
  return v;
}

// to = from for same-sized blocks: one memcpy when `to` is contiguous (the usual case).
inline void copy(const Eigen::MatrixXd& from, Eigen::Ref<Eigen::MatrixXd>& to) {
  if (to.size() == 0) return;
  if (to.outerStride() == to.rows()) {
    std::memcpy(to.data(), from.data(), sizeof(double) * static_cast<std::size_t>(from.size()));
  } else {
    to = from;
  }
}

}  // namespace

QuadraticCost::QuadraticCost(Eigen::MatrixXd Q, Eigen::MatrixXd R)
    : Q_(symmetrised(std::move(Q), "Q")), R_(symmetrised(std::move(R), "R")) {
  if (Q_.rows() < 1) throw std::invalid_argument("QuadraticCost: Q is empty: must be n x n");
  N_ = Eigen::MatrixXd::Zero(R_.rows(), Q_.rows());
  x_ref_ = Eigen::MatrixXd::Zero(Q_.rows(), 1);
  u_ref_ = Eigen::MatrixXd::Zero(R_.rows(), 1);
  q_ = Eigen::VectorXd::Zero(Q_.rows());
  r_ = Eigen::VectorXd::Zero(R_.rows());
  q_structure_ = structure_of(Q_);
  r_structure_ = structure_of(R_);
  update_curvature();
}

QuadraticCost::QuadraticCost(Eigen::MatrixXd Q) : QuadraticCost(std::move(Q), Eigen::MatrixXd()) {}

QuadraticCost& QuadraticCost::set_state_reference(Eigen::MatrixXd x_ref) {
  if (x_ref.rows() != Q_.rows() || x_ref.cols() < 1) {
    throw std::invalid_argument("QuadraticCost: x_ref is " + dims(x_ref) + ": must be n x 1 or " +
                                "n x K with n = " + std::to_string(Q_.rows()));
  }
  require_finite(x_ref, "x_ref");
  x_ref_ = std::move(x_ref);
  return *this;
}

QuadraticCost& QuadraticCost::set_control_reference(Eigen::MatrixXd u_ref) {
  if (u_ref.rows() != R_.rows() || u_ref.cols() < 1) {
    throw std::invalid_argument("QuadraticCost: u_ref is " + dims(u_ref) + ": must be m x 1 or " +
                                "m x K with m = " + std::to_string(R_.rows()) +
                                " (the size of R)");
  }
  require_finite(u_ref, "u_ref");
  u_ref_ = std::move(u_ref);
  return *this;
}

QuadraticCost& QuadraticCost::set_cross(Eigen::MatrixXd N) {
  if (N.rows() != R_.rows() || N.cols() != Q_.rows()) {
    throw std::invalid_argument("QuadraticCost: N is " + dims(N) + ": must be m x n = " +
                                std::to_string(R_.rows()) + " x " + std::to_string(Q_.rows()));
  }
  require_finite(N, "N");
  N_ = std::move(N);
  has_cross_ = !N_.isZero(0.0);
  update_curvature();
  return *this;
}

QuadraticCost& QuadraticCost::set_linear(Eigen::VectorXd q, Eigen::VectorXd r) {
  if (q.size() != Q_.rows()) {
    throw std::invalid_argument("QuadraticCost: q has size " + std::to_string(q.size()) +
                                ": must be n = " + std::to_string(Q_.rows()));
  }
  if (r.size() == 0) r = Eigen::VectorXd::Zero(R_.rows());
  if (r.size() != R_.rows()) {
    throw std::invalid_argument("QuadraticCost: r has size " + std::to_string(r.size()) +
                                ": must be m = " + std::to_string(R_.rows()));
  }
  require_finite(q, "q");
  require_finite(r, "r");
  q_ = std::move(q);
  r_ = std::move(r);
  has_linear_ = !q_.isZero(0.0) || !r_.isZero(0.0);
  return *this;
}

QuadraticCost& QuadraticCost::set_scale(double scale) {
  if (!std::isfinite(scale) || scale < 0.0) {
    throw std::invalid_argument("QuadraticCost: scale = " + std::to_string(scale) +
                                ": must be finite and >= 0");
  }
  scale_ = scale;
  update_curvature();
  return *this;
}

void QuadraticCost::update_curvature() {
  const double s2 = 2.0 * scale_;
  hxx_ = s2 * Q_;
  hux_ = s2 * N_;
  huu_ = s2 * R_;
  // Exactly what add_derivatives adds to a zero block (s2 * M entrywise, skipped when zero).
  if (q_structure_ == Structure::kZero) hxx_.setZero();
  if (r_structure_ == Structure::kZero) huu_.setZero();
  if (!has_cross_) hux_.setZero();
  const Eigen::Index n = Q_.rows(), m = R_.rows();
  Eigen::MatrixXd H(n + m, n + m);
  H.topLeftCorner(n, n) = Q_;
  H.bottomRightCorner(m, m) = R_;
  H.bottomLeftCorner(m, n) = N_;
  H.topRightCorner(n, m) = N_.transpose();
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(
                                  H, Eigen::EigenvaluesOnly)
                                  .eigenvalues();
  const double size = std::max(1.0, eig.cwiseAbs().maxCoeff());
  convex_ = eig.minCoeff() >= -1e-12 * size;
}

double QuadraticCost::value(int t,
                            const Eigen::Ref<const Eigen::VectorXd>& x,
                            const Eigen::Ref<const Eigen::VectorXd>& u) const {
  const Eigen::Index m = R_.rows();
  TRON_ASSERT(x.size() == Q_.rows() && (m == 0 || u.size() == m));
  const auto xr = x_ref_.col(reference_column(x_ref_, t));
  double v = quadratic_form<Update::kNone>(Q_, q_structure_, x, xr, 0.0, nullptr);
  if (m > 0) {
    const auto ur = u_ref_.col(reference_column(u_ref_, t));
    v += quadratic_form<Update::kNone>(R_, r_structure_, u, ur, 0.0, nullptr);
    if (has_cross_) v = add_cross_term<Update::kNone>(v, N_, x, xr, u, ur, 0.0, nullptr, nullptr);
    if (has_linear_) v += r_.dot(u);
  }
  if (has_linear_) v += q_.dot(x);
  return scale_ * v;
}

// The Hessian blocks are added (from the cache: the same entries as s2 * Q etc.) or copied;
// vector updates keep the form each entry point has always used (Eigen's for add_derivatives,
// index loops for write_derivatives), so neither changes in its last bits.
template <bool kWrite>
inline double QuadraticCost::derivatives(int t,
                                         const Eigen::Ref<const Eigen::VectorXd>& x,
                                         const Eigen::Ref<const Eigen::VectorXd>& u,
                                         Eigen::Ref<Eigen::VectorXd>& lx,
                                         Eigen::Ref<Eigen::VectorXd>& lu,
                                         Eigen::Ref<Eigen::MatrixXd>& lxx,
                                         Eigen::Ref<Eigen::MatrixXd>& lux,
                                         Eigen::Ref<Eigen::MatrixXd>& luu,
                                         bool hessians) const {
  constexpr Update kUpdate = kWrite ? Update::kWrite : Update::kAdd;
  const Eigen::Index n = Q_.rows(), m = R_.rows();
  TRON_ASSERT(x.size() == n && lx.size() == n && lxx.rows() == n && lxx.cols() == n);
  const double s2 = 2.0 * scale_;
  const auto xr = x_ref_.col(reference_column(x_ref_, t));
  double v = quadratic_form<kUpdate>(Q_, q_structure_, x, xr, s2, lx.data());
  if constexpr (kWrite) {
    if (hessians) copy(hxx_, lxx);
  } else if (q_structure_ == Structure::kDiagonal) {
    lxx.diagonal() += hxx_.diagonal();
  } else if (q_structure_ == Structure::kDense) {
    lxx += hxx_;
  }
  if (has_linear_) {
    if constexpr (kWrite) {
      for (Eigen::Index i = 0; i < n; ++i) lx[i] += scale_ * q_[i];
    } else {
      lx += scale_ * q_;
    }
    v += q_.dot(x);
  }
  if (m == 0) {  // no control part (a terminal cost, or a stage cost without R)
    if constexpr (kWrite) {
      for (Eigen::Index i = 0; i < lu.size(); ++i) lu[i] = 0.0;
      if (hessians) {
        lux.setZero();
        luu.setZero();
      }
    }
    return scale_ * v;
  }
  TRON_ASSERT(u.size() == m && lu.size() == m && luu.rows() == m && lux.rows() == m);
  const auto ur = u_ref_.col(reference_column(u_ref_, t));
  v += quadratic_form<kUpdate>(R_, r_structure_, u, ur, s2, lu.data());
  if constexpr (kWrite) {
    if (hessians) {
      copy(huu_, luu);
      copy(hux_, lux);
    }
  } else {
    if (r_structure_ == Structure::kDiagonal) {
      luu.diagonal() += huu_.diagonal();
    } else if (r_structure_ == Structure::kDense) {
      luu += huu_;
    }
    if (has_cross_) lux += hux_;
  }
  if (has_cross_) v = add_cross_term<kUpdate>(v, N_, x, xr, u, ur, s2, lx.data(), lu.data());
  if (has_linear_) {
    if constexpr (kWrite) {
      for (Eigen::Index i = 0; i < m; ++i) lu[i] += scale_ * r_[i];
    } else {
      lu += scale_ * r_;
    }
    v += r_.dot(u);
  }
  return scale_ * v;
}

double QuadraticCost::add_derivatives(int t,
                                      const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& u,
                                      Eigen::Ref<Eigen::VectorXd> lx,
                                      Eigen::Ref<Eigen::VectorXd> lu,
                                      Eigen::Ref<Eigen::MatrixXd> lxx,
                                      Eigen::Ref<Eigen::MatrixXd> lux,
                                      Eigen::Ref<Eigen::MatrixXd> luu) const {
  return derivatives<false>(t, x, u, lx, lu, lxx, lux, luu, true);
}

double QuadraticCost::write_derivatives(int t,
                                        const Eigen::Ref<const Eigen::VectorXd>& x,
                                        const Eigen::Ref<const Eigen::VectorXd>& u,
                                        Eigen::Ref<Eigen::VectorXd> lx,
                                        Eigen::Ref<Eigen::VectorXd> lu,
                                        Eigen::Ref<Eigen::MatrixXd> lxx,
                                        Eigen::Ref<Eigen::MatrixXd> lux,
                                        Eigen::Ref<Eigen::MatrixXd> luu,
                                        bool hessians) const {
  return derivatives<true>(t, x, u, lx, lu, lxx, lux, luu, hessians);
}

double QuadraticCost::write_derivatives_to(int t,
                                           const Eigen::Ref<const Eigen::VectorXd>& x,
                                           const Eigen::Ref<const Eigen::VectorXd>& u,
                                           Eigen::Ref<Eigen::VectorXd>& lx,
                                           Eigen::Ref<Eigen::VectorXd>& lu,
                                           Eigen::Ref<Eigen::MatrixXd>& lxx,
                                           Eigen::Ref<Eigen::MatrixXd>& lux,
                                           Eigen::Ref<Eigen::MatrixXd>& luu,
                                           bool hessians) const {
  return derivatives<true>(t, x, u, lx, lu, lxx, lux, luu, hessians);
}

std::string QuadraticCost::validate(int state_dim, int control_dim, int last_step) const {
  if (Q_.rows() != state_dim) {
    return "QuadraticCost: Q is " + dims(Q_) + ", the state has size " + std::to_string(state_dim);
  }
  if (R_.rows() != 0 && R_.rows() != control_dim) {
    return "QuadraticCost: R is " + dims(R_) +
           (control_dim == 0 ? std::string(": a terminal cost takes no control")
                             : ", the control has size " + std::to_string(control_dim));
  }
  if (x_ref_.cols() != 1 && x_ref_.cols() <= last_step) {
    return "QuadraticCost: x_ref has " + std::to_string(x_ref_.cols()) +
           " columns: needs 1 or > " + std::to_string(last_step) + " (one per step)";
  }
  if (u_ref_.rows() > 0 && u_ref_.cols() != 1 && u_ref_.cols() <= last_step) {
    return "QuadraticCost: u_ref has " + std::to_string(u_ref_.cols()) +
           " columns: needs 1 or > " + std::to_string(last_step) + " (one per step)";
  }
  return {};
}

std::unique_ptr<SmoothCost> QuadraticCost::clone() const {
  return std::make_unique<QuadraticCost>(*this);
}

}  // namespace tron::ocp
