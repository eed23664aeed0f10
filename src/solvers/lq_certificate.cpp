// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Stationarity, complementarity and the weak-duality lower bound of TRON's duals: the
// Lagrangian f + sum theta g as a StageObjective, differentiated once; its gradient by the
// adjoint pass and, on convex linear problems, its exact minimiser by one unregularised Riccati
// pass (the iLQR workspace's backward pass with mu = 0).
#include "tron/solvers/lq_certificate.hpp"

#include <algorithm>
#include <cmath>

#include "ilqr_workspace.hpp"
#include "tron/solvers/detail/term_table.hpp"
#include "tron/solvers/stage_objective.hpp"

namespace tron::solvers {
namespace {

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
  explicit Impl(const ocp::Problem& problem)
      : lagrangian(problem),
        workspace(make_ilqr_workspace(problem, IlqrOptions{})),
        u_star(problem.control_dim(), problem.horizon()),
        x_star(problem.state_dim(), problem.horizon() + 1) {}
  LagrangianObjective lagrangian;
  std::unique_ptr<IlqrWorkspace> workspace;
  ocp::ControlTrajectory u_star;
  ocp::StateTrajectory x_star;
};

LqCertificate::LqCertificate(const ocp::Problem& problem)
    : can_bound_(problem.is_convex_linear()), impl_(std::make_unique<Impl>(problem)) {}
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
  if (!bound || !can_bound_ || !std::isfinite(out.gradient_norm)) return out;
  double value = 0.0;
  out.strictly_convex =
      s.workspace->exact_step(s.lagrangian, u, x, rcond_threshold_, s.u_star, s.x_star, &value);
  out.lower_bound = out.strictly_convex && std::isfinite(value)
                        ? value
                        : -std::numeric_limits<double>::infinity();
  return out;
}

}  // namespace tron::solvers
