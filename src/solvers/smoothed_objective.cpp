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
#include "two_piece_exp_log.hpp"

namespace tron::solvers {
SmoothedObjective::SmoothedObjective(const ocp::Problem& problem,
                                     const ocp::DualWeights& duals,
                                     double eta)
    : problem_(&problem),
      table_(problem),
      stage_quadratic_(dynamic_cast<const ocp::QuadraticCost*>(problem.stage_cost().smooth())),
      terminal_quadratic_(
          dynamic_cast<const ocp::QuadraticCost*>(problem.terminal_cost().smooth())),
      log_theta_offset_(problem.horizon() + 1, 0),
      all_abs_(problem.horizon() + 1, 0),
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
  // Where each step's log-weights start in the flat storage: the same for all duals sized for
  // the problem (set_duals() checks the sizes).
  for (int t = 0; t <= problem.horizon(); ++t) {
    if (duals.num_terms(t) > 0) log_theta_offset_[t] = duals.log_theta(t, 0).data() - duals.flat().data();
    bool abs_only = problem.control_dim() > 0;
    for (int i = 0; i < duals.num_terms(t); ++i) {
      abs_only = abs_only && table_.entry(t, i).kind == detail::TermKind::kControlAbs;
    }
    all_abs_[t] = abs_only ? 1 : 0;
  }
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

// When the exponents z = log theta + g / eta of a two-piece term differ by more than
// kNegligibleGap, the smaller piece's relative weight r = exp(-|z_1 - z_2|) is below
// exp(-708) < 2^-1021, i.e. below the smallest normal double, and it is taken as exactly 0
// without calling exp and log1p: the larger piece's weight 1 / (1 + r) rounds to 1 anyway and
// log1p(r) = r is far below the rounding error of the value, while what is dropped from the
// gradient (r grad g) and the Hessian (r hess g and r / eta (grad g_1 - grad g_2)(...)') is
// subnormal for derivatives and an eta of any sane scale (|grad g|^2 / eta < 1e290). This also
// keeps subnormals (slow on x86) out of the arithmetic. So a hinge max(0, h) whose h piece is
// that far below contributes exactly eta log theta_0 and no derivatives (only its h is
// evaluated), and one whose zero piece is that far below is h + eta log theta_h with the
// derivatives of h.
constexpr double kNegligibleGap = 708.0;

// Two pieces: eta log(theta_1 exp(g_1 / eta) + theta_2 exp(g_2 / eta)) and its weights, shifted
// by the larger exponent (as core::smooth_max; the first maximiser on ties), written as
// g_b + eta (log theta_b + log1p(r)) so that a large g / eta is never multiplied back by eta.
// exp and log1p are the inline kernels of two_piece_exp_log.hpp for exactly these ranges
// (r = exp(d), d in [-708, 0]; log1p(r), r in (0, 1]), within 0.51 and 0.78 ulp: about half the
// instructions of libm's calls with their errno wrappers. (Eigen's vectorised exp and log of
// four lanes at a time took more instructions and time than four scalar libm calls with SSE2.)
// Inlined: it is called once per term and step.
[[gnu::always_inline]] inline double smooth_max2(double g1,
                          double g2,
                          double log_theta1,
                          double log_theta2,
                          double eta,
                          double* lambda1,
                          double* lambda2) {
  const double z1 = log_theta1 + g1 / eta;
  const double z2 = log_theta2 + g2 / eta;
  if (z1 >= z2) {
    if (z2 - z1 < -kNegligibleGap) {
      *lambda1 = 1.0;
      *lambda2 = 0.0;
      return g1 + eta * log_theta1;
    }
    const double r = detail::exp_nonpositive(z2 - z1);
    *lambda1 = 1.0 / (1.0 + r);
    *lambda2 = r * *lambda1;
    return g1 + eta * (log_theta1 + detail::log1p_unit(r));
  }
  if (z1 - z2 < -kNegligibleGap) {  // false for a NaN, which goes on into the result
    *lambda1 = 0.0;
    *lambda2 = 1.0;
    return g2 + eta * log_theta2;
  }
  const double r = detail::exp_nonpositive(z1 - z2);
  *lambda2 = 1.0 / (1.0 + r);
  *lambda1 = r * *lambda2;
  return g2 + eta * (log_theta2 + detail::log1p_unit(r));
}

// A hinge max(0, h) of a step (HingeKind), with what its derivatives need: the disc's offset
// (dx, dy) from the centre and its length r.
struct Hinge {
  const detail::TermEntry* entry = nullptr;
  double h = 0.0;
  double dx = 0.0, dy = 0.0, r = 0.0;
};

inline Hinge evaluate_hinge(const detail::TermTable& table,
                            const detail::TermEntry& e,
                            int n,
                            const Eigen::Ref<const Eigen::VectorXd>& x,
                            const Eigen::Ref<const Eigen::VectorXd>& u) {
  Hinge hinge;
  hinge.entry = &e;
  if (e.hinge == detail::HingeKind::kDisc) {
    const detail::DiscData& d = table.disc(e);
    hinge.dx = x[d.ix] - d.cx;
    hinge.dy = x[d.iy] - d.cy;
    hinge.r = std::sqrt(hinge.dx * hinge.dx + hinge.dy * hinge.dy);
    hinge.h = d.weight * (d.radius - hinge.r);  // as ocp::DiscHinge
    return hinge;
  }
  const detail::HingeNonzero* nz = table.hinge_nonzeros(e);
  double h = e.hinge_b;
  for (int j = 0; j < e.hinge_count; ++j) h += nz[j].value * (nz[j].pos < n ? x[nz[j].pos] : u[nz[j].pos - n]);
  hinge.h = h;
  return hinge;
}

// lx, lu += w grad h; with `hessians`, lxx, lux, luu += w hess h + c grad h grad h' (c: the
// curvature lambda_0 lambda_h / eta of the smoothing; the lower blocks only, as everywhere).
inline void add_hinge_derivatives(const detail::TermTable& table,
                                  const Hinge& hinge,
                                  double w,
                                  double c,
                                  bool hessians,
                                  int n,
                                  Eigen::Ref<Eigen::VectorXd> lx,
                                  Eigen::Ref<Eigen::VectorXd> lu,
                                  Eigen::Ref<Eigen::MatrixXd> lxx,
                                  Eigen::Ref<Eigen::MatrixXd> lux,
                                  Eigen::Ref<Eigen::MatrixXd> luu) {
  const detail::TermEntry& e = *hinge.entry;
  if (e.hinge == detail::HingeKind::kDisc) {
    if (!(hinge.r > 0.0)) return;  // at the centre: zero gradient and Hessian (ocp::DiscHinge)
    const detail::DiscData& d = table.disc(e);
    const double k = -d.weight / hinge.r;
    const double gx = k * hinge.dx, gy = k * hinge.dy;
    lx[d.ix] += w * gx;
    lx[d.iy] += w * gy;
    if (!hessians) return;
    if (c != 0.0) {
      double s = c * gx;
      lxx(d.ix, d.ix) += s * gx;
      lxx(d.iy, d.ix) += s * gy;
      s = c * gy;
      lxx(d.ix, d.iy) += s * gx;
      lxx(d.iy, d.iy) += s * gy;
    }
    if (w != 0.0) {
      // w weight hess(radius - r) = -(w weight / r^3) (r^2 I - d d'), as ocp::DiscHinge.
      const double r2 = hinge.dx * hinge.dx + hinge.dy * hinge.dy;
      const double q = -w * d.weight / (r2 * hinge.r);
      lxx(d.ix, d.ix) += q * hinge.dy * hinge.dy;
      lxx(d.iy, d.iy) += q * hinge.dx * hinge.dx;
      lxx(d.ix, d.iy) -= q * hinge.dx * hinge.dy;
      lxx(d.iy, d.ix) -= q * hinge.dx * hinge.dy;
    }
    return;
  }
  const detail::HingeNonzero* nz = table.hinge_nonzeros(e);
  const int count = e.hinge_count;
  for (int j = 0; j < count; ++j) {
    const int p = nz[j].pos;
    if (p < n) {
      lx[p] += w * nz[j].value;
    } else {
      lu[p - n] += w * nz[j].value;
    }
  }
  if (!hessians || c == 0.0) return;
  for (int jc = 0; jc < count; ++jc) {
    const int col = nz[jc].pos;
    const double s = c * nz[jc].value;
    for (int jr = 0; jr < count; ++jr) {
      const int row = nz[jr].pos;
      if (row < n && col < n) {
        lxx(row, col) += s * nz[jr].value;
      } else if (row >= n && col < n) {
        lux(row - n, col) += s * nz[jr].value;
      } else if (row >= n) {
        luu(row - n, col - n) += s * nz[jr].value;
      }
    }
  }
}


}  // namespace

double SmoothedObjective::value(int t,
                                const Eigen::Ref<const Eigen::VectorXd>& x,
                                const Eigen::Ref<const Eigen::VectorXd>& u) {
  const ocp::Cost& cost = t < problem_->horizon() ? problem_->stage_cost()
                                                  : problem_->terminal_cost();
  double total = cost.smooth() != nullptr ? cost.smooth()->value(t, x, u) : 0.0;
  const int terms = cost.num_max_terms();
  // The log-weights of the step's terms, one after another (DualWeights stores them flat).
  const double* log_theta = duals_->flat().data() + log_theta_offset_[t];
  double l1 = 0.0, l2 = 0.0;
  for (int i = 0; i < terms; ++i) {
    const detail::TermEntry& e = table_.entry(t, i);
    const int k = e.pieces;
    const double* lt = log_theta;
    log_theta += k;
    if (e.kind == detail::TermKind::kControlAbs) {
      const double g = e.a * u[e.index];
      total += smooth_max2(g, -g, lt[0], lt[1], eta_, &l1, &l2);
    } else if (e.hinge != detail::HingeKind::kNone) {
      total += smooth_max2(0.0, evaluate_hinge(table_, e, n_, x, u).h, lt[0], lt[1], eta_, &l1, &l2);
    } else {
      const auto g = table_.evaluate(cost, t, i, e, x, u, false, pieces_).g;
      total +=
          k == 2 ? smooth_max2(g[0], g[1], lt[0], lt[1], eta_, &l1, &l2)
                 : core::smooth_max_value(g, Eigen::Map<const Eigen::VectorXd>(lt, k), eta_);
    }
  }
  return total;
}

double SmoothedObjective::evaluate(int t,
                                   const Eigen::Ref<const Eigen::VectorXd>& x,
                                   const Eigen::Ref<const Eigen::VectorXd>& u,
                                   Eigen::Ref<Eigen::VectorXd>& lx,
                                   Eigen::Ref<Eigen::VectorXd>& lu,
                                   Eigen::Ref<Eigen::MatrixXd>& lxx,
                                   Eigen::Ref<Eigen::MatrixXd>& lux,
                                   Eigen::Ref<Eigen::MatrixXd>& luu,
                                   bool hessians) {
  const ocp::Cost& cost = t < problem_->horizon() ? problem_->stage_cost()
                                                  : problem_->terminal_cost();
  const int m = static_cast<int>(u.size());  // 0 at the terminal step
  const ocp::QuadraticCost* quadratic =
      t < problem_->horizon() ? stage_quadratic_ : terminal_quadratic_;
  double total = 0.0;
  if (quadratic != nullptr) {
    // Writes lx, lu and (with `hessians`) its constant Hessian: no zeroing. Without
    // `hessians` lxx, lux, luu are scratch (StageObjective::gradient) and stay untouched.
    total = quadratic->write_derivatives_to(t, x, u, lx, lu, lxx, lux, luu, hessians);
  } else {
    detail::set_zero(lx);
    detail::set_zero(lu);
    detail::set_zero(lxx);
    detail::set_zero(lux);
    detail::set_zero(luu);
    if (cost.smooth() != nullptr) {
      total = cost.smooth()->add_derivatives(t, x, u, lx, lu, lxx, lux, luu);
    }
  }
  const int terms = cost.num_max_terms();
  // The log-weights of the step's terms, one after another (DualWeights stores them flat).
  const double* log_theta = duals_->flat().data() + log_theta_offset_[t];
  if (all_abs_[t]) {
    // Only |a u_i| terms (an L1 cost on the controls): one tight loop over the step's entries.
    const detail::TermEntry* e = terms > 0 ? &table_.entry(t, 0) : nullptr;
    double* lu_data = lu.data();
    double* luu_data = luu.data();
    const Eigen::Index diagonal_stride = luu.outerStride() + 1;
    for (int i = 0; i < terms; ++i, log_theta += 2) {
      const double a = e[i].a;
      const int r = e[i].index;
      const double g = a * u[r];
      double l1 = 0.0, l2 = 0.0;
      total += smooth_max2(g, -g, log_theta[0], log_theta[1], eta_, &l1, &l2);
      lu_data[r] += a * (l1 - l2);
      if (hessians) luu_data[r * diagonal_stride] += 4.0 * a * a * l1 * l2 / eta_;
    }
    return total;
  }
  for (int i = 0; i < terms; ++i) {
    const detail::TermEntry& e = table_.entry(t, i);
    const int k = e.pieces;
    const double* lt = log_theta;
    log_theta += k;
    double l1 = 0.0, l2 = 0.0;
    if (e.kind == detail::TermKind::kControlAbs) {
      // Gradient a (lambda_1 - lambda_2), curvature (1/eta) 4 a^2 lambda_1 lambda_2.
      const double a = e.a, g = a * u[e.index];
      total += smooth_max2(g, -g, lt[0], lt[1], eta_, &l1, &l2);
      lu[e.index] += a * (l1 - l2);
      if (hessians) luu(e.index, e.index) += 4.0 * a * a * l1 * l2 / eta_;
      continue;
    }
    if (e.hinge != detail::HingeKind::kNone) {
      // Gradient lambda_h grad h, Hessian lambda_h hess h + (lambda_0 lambda_h / eta) grad h
      // grad h'; nothing but the value when lambda_h = 0 (kNegligibleGap).
      const Hinge hinge = evaluate_hinge(table_, e, n_, x, u);
      total += smooth_max2(0.0, hinge.h, lt[0], lt[1], eta_, &l1, &l2);
      if (l2 != 0.0) {
        add_hinge_derivatives(table_, hinge, l2, l1 * l2 / eta_, hessians, n_, lx, lu, lxx, lux,
                              luu);
      }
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
  return total;
}

}  // namespace tron::solvers
