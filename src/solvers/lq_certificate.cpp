// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Stationarity, complementarity and the weak-duality lower bound of TRON's duals: the
// Lagrangian f + sum theta g as a StageObjective, differentiated once; its gradient by the
// adjoint pass and, on convex linear problems, its exact minimiser by one unregularised Riccati
// pass (the iLQR workspace's backward pass with mu = 0). With control bounds (all finite) the
// minimiser over the box comes from control-limited iLQR and the bound from convexity.
#include "tron/solvers/lq_certificate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ilqr_workspace.hpp"
#include "tron/solvers/detail/term_table.hpp"
#include "tron/solvers/stage_objective.hpp"

namespace tron::solvers {
namespace {

// Control-limited iLQR iterations spent on the Lagrangian's minimiser over the box.
constexpr int kBoxBoundIterations = 3;
constexpr double kInfiniteTime = std::numeric_limits<double>::infinity();

int largest_piece_count(const ocp::Problem& problem) {
  return std::max({1, problem.stage_cost().max_pieces(), problem.terminal_cost().max_pieces()});
}

// f + sum_ij theta_ij g_ij with fixed weights; accumulates the complementarity of its
// derivative pass.
class LagrangianObjective final : public StageObjective {
 public:
  explicit LagrangianObjective(const ocp::Problem& problem)
      : problem_(&problem),
        table_(problem),
        theta_(ocp::DualWeights(problem).flat().size()),
        g_(largest_piece_count(problem)),
        gx_(problem.state_dim(), largest_piece_count(problem)),
        gu_(problem.control_dim(), largest_piece_count(problem)) {
    // Offsets of each (t, i) in the flat layout.
    const ocp::DualWeights layout(problem);
    for (int t = 0; t <= problem.horizon(); ++t) {
      step_offset_.push_back(static_cast<int>(offsets_.size()));
      for (int i = 0; i < layout.num_terms(t); ++i) {
        offsets_.push_back(layout.log_theta(t, i).data() - layout.flat().data());
      }
    }
  }

  // Normalised weights theta = exp(log theta) per term.
  void set_duals(const ocp::DualWeights& duals) {
    theta_ = duals.flat();
    for (int t = 0; t <= problem_->horizon(); ++t) {
      for (int i = 0; i < duals.num_terms(t); ++i) {
        auto theta = weights(t, i, duals.log_theta(t, i).size());
        const double top = theta.maxCoeff();
        theta = (theta.array() - top).exp().matrix();
        theta /= theta.sum();
      }
    }
  }

  double complementarity = 0.0;

  double value(int t,
               const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& u) override {
    const ocp::Cost& cost = t < problem_->horizon() ? problem_->stage_cost()
                                                    : problem_->terminal_cost();
    double total = cost.smooth() != nullptr ? cost.smooth()->value(t, x, u) : 0.0;
    const int m = static_cast<int>(u.size());
    for (int i = 0; i < cost.num_max_terms(); ++i) {
      const detail::TermEntry& e = table_.entry(t, i);
      const auto theta = weights(t, i, e.pieces);
      if (e.kind == detail::TermKind::kControlAbs) {
        total += e.a * u[e.index] * (theta[0] - theta[1]);
        continue;
      }
      auto g = g_.head(e.pieces);
      piece_values(cost, e, i, t, x, u, m, g);
      total += theta.dot(g);
    }
    return total;
  }

  double derivatives(int t,
                     const Eigen::Ref<const Eigen::VectorXd>& x,
                     const Eigen::Ref<const Eigen::VectorXd>& u,
                     Eigen::Ref<Eigen::VectorXd> lx,
                     Eigen::Ref<Eigen::VectorXd> lu,
                     Eigen::Ref<Eigen::MatrixXd> lxx,
                     Eigen::Ref<Eigen::MatrixXd> lux,
                     Eigen::Ref<Eigen::MatrixXd> luu) override {
    const ocp::Cost& cost = t < problem_->horizon() ? problem_->stage_cost()
                                                    : problem_->terminal_cost();
    const int m = static_cast<int>(u.size());
    lx.setZero();
    lu.setZero();
    lxx.setZero();
    lux.setZero();
    luu.setZero();
    double total = 0.0;
    if (cost.smooth() != nullptr) total = cost.smooth()->add_derivatives(t, x, u, lx, lu, lxx, lux, luu);
    for (int i = 0; i < cost.num_max_terms(); ++i) {
      const detail::TermEntry& e = table_.entry(t, i);
      const auto theta = weights(t, i, e.pieces);
      if (e.kind == detail::TermKind::kControlAbs) {
        const double v = e.a * u[e.index];
        total += v * (theta[0] - theta[1]);
        lu[e.index] += e.a * (theta[0] - theta[1]);
        complementarity += 2.0 * std::abs(v) * (v >= 0.0 ? theta[1] : theta[0]);
        continue;
      }
      const int k = e.pieces;
      auto g = g_.head(k);
      auto gx = gx_.leftCols(k);
      auto gu = gu_.topLeftCorner(m, k);
      piece_jacobians(cost, e, i, t, x, u, m, g, gx, gu);
      total += theta.dot(g);
      lx.noalias() += gx * theta;
      if (m > 0) lu.noalias() += gu * theta;
      const ocp::MaxTerm& term = cost.max_term(i);
      if (e.kind == detail::TermKind::kGeneral && !term.is_affine()) {
        term.add_weighted_hessians(t, x, u, theta, lxx, lux, luu);
      }
      const double top = g.maxCoeff();
      for (int j = 0; j < k; ++j) complementarity += theta[j] * (top - g[j]);
    }
    return total;
  }

 private:
  Eigen::Ref<Eigen::VectorXd> weights(int t, int i, Eigen::Index k) {
    return theta_.segment(offsets_[step_offset_[t] + i], k);
  }

  template <class G>
  void piece_values(const ocp::Cost& cost, const detail::TermEntry& e, int i, int t,
                    const Eigen::Ref<const Eigen::VectorXd>& x,
                    const Eigen::Ref<const Eigen::VectorXd>& u, int m, G& g) {
    if (e.kind == detail::TermKind::kAffine) {
      g = table_.b(e, m);
      g.noalias() += table_.gx(e).transpose() * x;
      if (m > 0) g.noalias() += table_.gu(e, m).transpose() * u;
    } else {
      cost.max_term(i).values(t, x, u, g);
    }
  }

  template <class G, class GX, class GU>
  void piece_jacobians(const ocp::Cost& cost, const detail::TermEntry& e, int i, int t,
                       const Eigen::Ref<const Eigen::VectorXd>& x,
                       const Eigen::Ref<const Eigen::VectorXd>& u, int m, G& g, GX& gx, GU& gu) {
    if (e.kind == detail::TermKind::kAffine) {
      piece_values(cost, e, i, t, x, u, m, g);
      gx = table_.gx(e);
      gu = table_.gu(e, m);
    } else {
      cost.max_term(i).jacobians(t, x, u, g, gx, gu);
    }
  }

  const ocp::Problem* problem_;
  detail::TermTable table_;
  Eigen::VectorXd theta_;
  std::vector<Eigen::Index> offsets_;
  std::vector<int> step_offset_;
  Eigen::VectorXd g_;
  Eigen::MatrixXd gx_, gu_;
};

}  // namespace

struct LqCertificate::Impl {
  explicit Impl(const ocp::Problem& problem_in)
      : problem(&problem_in),
        lagrangian(problem_in),
        workspace(make_ilqr_workspace(problem_in, IlqrOptions{})),
        u_star(problem_in.control_dim(), problem_in.horizon()),
        x_star(problem_in.state_dim(), problem_in.horizon() + 1),
        A(problem_in.state_dim(), problem_in.state_dim()),
        B(problem_in.state_dim(), problem_in.control_dim()),
        lx(problem_in.state_dim()),
        lu(problem_in.control_dim()),
        no_lu(0),
        lxx(problem_in.state_dim(), problem_in.state_dim()),
        lux(problem_in.control_dim(), problem_in.state_dim()),
        no_lux(0, problem_in.state_dim()),
        luu(problem_in.control_dim(), problem_in.control_dim()),
        no_luu(0, 0),
        p(problem_in.state_dim()),
        p_next(problem_in.state_dim()),
        grad(problem_in.control_dim()) {
    if (problem_in.dynamics().is_linear()) {
      Eigen::VectorXd c(problem_in.state_dim());
      problem_in.dynamics().linearize(0, Eigen::VectorXd::Zero(problem_in.state_dim()),
                                      Eigen::VectorXd::Zero(problem_in.control_dim()), c, A, B);
    }
  }

  // Control bounds: LB = L(v) + min over the box of grad L(v)'(w - v) <= min over the box of
  // L (convexity of L in the controls), at the box-constrained minimiser v = u_star computed
  // by control-limited iLQR. Exact at the exact minimiser (the KKT conditions of the box make
  // the linear term 0) and a valid bound at any v in the box. Needs every bound finite.
  double box_bound(double value) {
    const ocp::Problem& P = *problem;
    const int T = P.horizon();
    const Eigen::VectorXd& lo = P.control_min();
    const Eigen::VectorXd& hi = P.control_max();
    lagrangian.derivatives(T, x_star.col(T), no_u, lx, no_lu, lxx, no_lux, no_luu);
    p = lx;
    double linear = 0.0;
    for (int t = T - 1; t >= 0; --t) {
      lagrangian.derivatives(t, x_star.col(t), u_star.col(t), lx, lu, lxx, lux, luu);
      grad = lu;
      grad.noalias() += B.transpose() * p;
      for (Eigen::Index i = 0; i < grad.size(); ++i) {
        const double g = grad[i];
        const double v = u_star(i, t);
        linear += g > 0.0 ? g * (lo[i] - v) : (g < 0.0 ? g * (hi[i] - v) : 0.0);
      }
      p_next = lx;
      p_next.noalias() += A.transpose() * p;
      p.swap(p_next);
    }
    return value + linear;
  }

  const ocp::Problem* problem;
  LagrangianObjective lagrangian;
  std::unique_ptr<IlqrWorkspace> workspace;
  ocp::ControlTrajectory u_star;
  ocp::StateTrajectory x_star;
  Eigen::MatrixXd A, B;
  Eigen::VectorXd lx, lu, no_lu, no_u;
  Eigen::MatrixXd lxx, lux, no_lux, luu, no_luu;
  Eigen::VectorXd p, p_next, grad;
};

LqCertificate::LqCertificate(const ocp::Problem& problem)
    : can_bound_(problem.is_convex_linear()), impl_(std::make_unique<Impl>(problem)) {}

bool LqCertificate::can_bound() const {
  if (!can_bound_) return false;
  const ocp::Problem& problem = *impl_->problem;
  if (!problem.has_control_bounds()) return true;
  return problem.control_min().allFinite() && problem.control_max().allFinite();
}
LqCertificate::~LqCertificate() = default;
LqCertificate::LqCertificate(LqCertificate&&) noexcept = default;
LqCertificate& LqCertificate::operator=(LqCertificate&&) noexcept = default;

const ocp::ControlTrajectory& LqCertificate::minimiser_controls() const { return impl_->u_star; }
const ocp::StateTrajectory& LqCertificate::minimiser_states() const { return impl_->x_star; }

DualCheck LqCertificate::evaluate(const ocp::DualWeights& duals,
                                  const ocp::StateTrajectory& x,
                                  const ocp::ControlTrajectory& u,
                                  bool bound) {
  DualCheck out;
  Impl& s = *impl_;
  s.lagrangian.set_duals(duals);
  s.lagrangian.complementarity = 0.0;
  out.gradient_norm = s.workspace->gradient(s.lagrangian, u, x);
  out.complementarity = s.lagrangian.complementarity;
  if (!bound || !can_bound() || !std::isfinite(out.gradient_norm)) return out;
  double value = 0.0;
  if (s.problem->has_control_bounds()) {
    // The Lagrangian's minimiser over the box is not one Riccati pass: iterate control-limited
    // iLQR on it (warm-started at u) and correct its value by the linearisation bound.
    // Stop at a projected gradient whose effect on the bound, at most gradient * (sum of the
    // box widths), is below 1e-10 |L(u)|: the linearisation term then costs nothing visible.
    const ocp::Problem& P = *s.problem;
    double here = 0.0;
    for (int t = 0; t < P.horizon(); ++t) here += s.lagrangian.value(t, x.col(t), u.col(t));
    here += s.lagrangian.value(P.horizon(), x.col(P.horizon()), s.no_u);
    const double widths = P.horizon() * (P.control_max() - P.control_min()).sum();
    const double tolerance = 1e-10 * std::max(1.0, std::abs(here)) / widths;
    // One step first (TRON's iterate is near the minimiser late in a solve), more only when
    // the bound is still loose. Every bound computed is valid; the best is kept.
    s.u_star = u;
    out.lower_bound = -std::numeric_limits<double>::infinity();
    for (const int iterations : {1, kBoxBoundIterations}) {
      s.workspace->mu = 0.0;
      const IlqrRun run = s.workspace->run(s.lagrangian, s.u_star, s.x_star, tolerance,
                                           iterations, kInfiniteTime, nullptr);
      // The bound holds at any v in the box (only convexity is used), converged or not.
      value = run.objective;
      if (!std::isfinite(value) || !s.x_star.allFinite() || !s.u_star.allFinite()) break;
      const double box = s.box_bound(value);
      if (std::isfinite(box)) out.lower_bound = std::max(out.lower_bound, box);
      if (value - box <= 1e-10 * std::max(1.0, std::abs(value))) break;
    }
    return out;
  }
  out.strictly_convex =
      s.workspace->exact_step(s.lagrangian, u, x, rcond_threshold_, s.u_star, s.x_star, &value);
  out.lower_bound = out.strictly_convex && std::isfinite(value)
                        ? value
                        : -std::numeric_limits<double>::infinity();
  return out;
}

}  // namespace tron::solvers
