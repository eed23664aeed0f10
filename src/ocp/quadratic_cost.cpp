// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// QuadraticCost: values and derivatives by column sweeps (no temporaries, so no allocation),
// convexity by one symmetric eigen-decomposition per change of Q, R, N or the scale.
#include "tron/ocp/quadratic_cost.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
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

// Returns d'Md for d = z - ref (M symmetric) and, when `gradient` is given, adds factor * M d
// to it. One pass over M; no temporaries.
template <class Gradient>
double quadratic_form(const Eigen::MatrixXd& M,
                      QuadraticCost::Structure structure,
                      const Eigen::Ref<const Eigen::VectorXd>& z,
                      const Eigen::MatrixXd::ConstColXpr& ref,
                      double factor,
                      Gradient* gradient) {
  double v = 0.0;
  switch (structure) {
    case QuadraticCost::Structure::kZero:
      break;
    case QuadraticCost::Structure::kDiagonal:
      for (Eigen::Index i = 0; i < z.size(); ++i) {
        const double d = z[i] - ref[i];
        const double md = M(i, i) * d;
        v += d * md;
        if (gradient) (*gradient)[i] += factor * md;
      }
      break;
    case QuadraticCost::Structure::kDense:
      for (Eigen::Index j = 0; j < z.size(); ++j) {
        const double md = M.col(j).dot(z - ref);  // (M d)_j, M symmetric
        v += (z[j] - ref[j]) * md;
        if (gradient) (*gradient)[j] += factor * md;
      }
      break;
  }
  return v;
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
  update_convexity();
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
  update_convexity();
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
  update_convexity();
  return *this;
}

void QuadraticCost::update_convexity() {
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
  const Eigen::Index n = Q_.rows(), m = R_.rows();
  TRON_ASSERT(x.size() == n && (m == 0 || u.size() == m));
  const auto xr = x_ref_.col(reference_column(x_ref_, t));
  Eigen::VectorXd* none = nullptr;
  double v = quadratic_form(Q_, q_structure_, x, xr, 0.0, none);
  if (m > 0) {
    const auto ur = u_ref_.col(reference_column(u_ref_, t));
    v += quadratic_form(R_, r_structure_, u, ur, 0.0, none);
    if (has_cross_) {
      for (Eigen::Index j = 0; j < n; ++j) v += 2.0 * (x[j] - xr[j]) * N_.col(j).dot(u - ur);
    }
    if (has_linear_) v += r_.dot(u);
  }
  if (has_linear_) v += q_.dot(x);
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
  const Eigen::Index n = Q_.rows(), m = R_.rows();
  TRON_ASSERT(x.size() == n && lx.size() == n && lxx.rows() == n && lxx.cols() == n);
  const double s2 = 2.0 * scale_;
  const auto xr = x_ref_.col(reference_column(x_ref_, t));
  double v = quadratic_form(Q_, q_structure_, x, xr, s2, &lx);
  if (q_structure_ == Structure::kDiagonal) {
    lxx.diagonal() += s2 * Q_.diagonal();
  } else if (q_structure_ == Structure::kDense) {
    lxx += s2 * Q_;
  }
  if (has_linear_) {
    lx += scale_ * q_;
    v += q_.dot(x);
  }
  if (m > 0) {
    TRON_ASSERT(u.size() == m && lu.size() == m && luu.rows() == m && lux.rows() == m);
    const auto ur = u_ref_.col(reference_column(u_ref_, t));
    v += quadratic_form(R_, r_structure_, u, ur, s2, &lu);
    if (r_structure_ == Structure::kDiagonal) {
      luu.diagonal() += s2 * R_.diagonal();
    } else if (r_structure_ == Structure::kDense) {
      luu += s2 * R_;
    }
    if (has_cross_) {
      for (Eigen::Index j = 0; j < n; ++j) {
        const double nte = N_.col(j).dot(u - ur);  // (N'e)_j
        const double dj = x[j] - xr[j];
        v += 2.0 * dj * nte;
        lx[j] += s2 * nte;
        lu += (s2 * dj) * N_.col(j);
      }
      lux += s2 * N_;
    }
    if (has_linear_) {
      lu += scale_ * r_;
      v += r_.dot(u);
    }
  }
  return scale_ * v;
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
