// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// TRON's smoothed objective: gradients and Hessians against central differences of its value
// (affine and curved pieces, 2 and 3 pieces, near ties, eta = 1, 1e-1, 1e-3), and its limit;
// the hinge fast path (ocp::disc_hinge, ocp::hinge) against the general path, the smoothing
// kernel and central differences, with extreme eta and underflowed duals.
#include "tron/solvers/smoothed_objective.hpp"

#include <gtest/gtest.h>

#include <random>
#include <utility>
#include <vector>

#include "solvers/test_models.hpp"
#include "tron/core/smoothing.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/solvers/active_piece_objective.hpp"
#include "tron/testing/derivative_check.hpp"

namespace tron::solvers {
namespace {

ocp::Problem curved_problem() {
  const int n = 3, m = 2;
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(n + m, n + m) * 0.3;
  ocp::Cost stage, terminal;
  stage.set_smooth(std::make_unique<test::TestQuadratic>(H, Eigen::VectorXd::Constant(n + m, 0.1)));
  stage.add_max_term(std::make_unique<test::TestQuadraticMax>(Eigen::Vector2d(0.1, -0.2), 0.8, 1.5, m, true));
  stage.add_max_term(test::abs_control(n, m, 1, 0.7));
  Eigen::MatrixXd Ax(n, 3), Au(m, 3);
  Ax << 0.5, -0.3, 0.1, 0.2, 0.4, -0.6, -0.1, 0.3, 0.2;
  Au << 0.7, -0.2, 0.1, -0.4, 0.3, 0.5;
  stage.add_max_term(std::make_unique<test::TestAffineMax>(Ax, Au, Eigen::Vector3d(0.1, -0.2, 0.05)));
  terminal.add_max_term(std::make_unique<test::TestQuadraticMax>(Eigen::Vector2d(0.0, 0.3), 0.5, 2.0, 0));
  return ocp::Problem(4, Eigen::Vector3d::Zero(), std::make_unique<test::TestUnicycle>(0.1),
                      std::move(stage), std::move(terminal));
}

TEST(SmoothedObjective, DerivativesMatchCentralDifferences) {
  const ocp::Problem problem = curved_problem();
  ocp::DualWeights duals(problem);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  for (Eigen::Index i = 0; i < duals.flat().size(); ++i) duals.flat()[i] = U(rng);
  const int n = problem.state_dim(), m = problem.control_dim();
  std::normal_distribution<double> N(0.0, 0.6);
  for (double eta : {1.0, 0.1, 1e-3}) {
    SmoothedObjective objective(problem, duals, eta);
    for (int trial = 0; trial < 8; ++trial) {
      for (int t : {1, 4}) {
        const int mt = t < 4 ? m : 0;
        Eigen::VectorXd z(n + mt);
        for (int i = 0; i < n + mt; ++i) z[i] = N(rng);
        if (trial == 0 && mt > 0) z[n + 1] = 1e-4 * eta;  // near the tie of |u_1|
        auto f = [&](const Eigen::VectorXd& v) { return objective.value(t, v.head(n), v.tail(mt)); };
        Eigen::VectorXd lx(n), lu(mt);
        Eigen::MatrixXd lxx(n, n), lux(mt, n), luu(mt, mt);
        const double v = objective.derivatives(t, z.head(n), z.tail(mt), lx, lu, lxx, lux, luu);
        EXPECT_NEAR(v, f(z), 1e-12 * std::max(1.0, std::abs(v)));
        Eigen::VectorXd grad(n + mt);
        grad.head(n) = lx;
        grad.tail(mt) = lu;
        Eigen::MatrixXd hess(n + mt, n + mt);
        hess.topLeftCorner(n, n) = lxx;
        hess.bottomLeftCorner(mt, n) = lux;
        hess.topRightCorner(n, mt) = lux.transpose();
        hess.bottomRightCorner(mt, mt) = luu;
        testing::DerivativeCheckOptions options;
        options.first_order_step = 1e-6 * std::min(1.0, eta * 100.0);
        options.tolerance = 1e-5;
        const Eigen::VectorXd numeric = testing::numeric_gradient(f, z, options);
        const double scale = std::max(1.0, grad.cwiseAbs().maxCoeff());
        EXPECT_LT((grad - numeric).cwiseAbs().maxCoeff() / scale, 1e-5) << "eta " << eta;
        // Hessian: central differences of the analytic gradient.
        auto gradient_of = [&](const Eigen::VectorXd& w) {
          Eigen::VectorXd gx(n), gu(mt);
          Eigen::MatrixXd a(n, n), b(mt, n), c(mt, mt);
          objective.derivatives(t, w.head(n), w.tail(mt), gx, gu, a, b, c);
          Eigen::VectorXd out(n + mt);
          out.head(n) = gx;
          out.tail(mt) = gu;
          return out;
        };
        const Eigen::MatrixXd numeric_hess = testing::numeric_jacobian(gradient_of, z, options);
        const double hscale = std::max(1.0, hess.cwiseAbs().maxCoeff());
        EXPECT_LT((hess - numeric_hess).cwiseAbs().maxCoeff() / hscale, 1e-4) << "eta " << eta;
      }
    }
  }
}

// Six |a_i u_j| terms per step (two of them on the same control): value, gradient and curvature against core::smooth_max per term
// and the closed forms a (lambda_1 - lambda_2), 4 a^2 lambda_1 lambda_2 / eta, at ties, far
// from the kink (exp underflows) and at random points, with random duals.
TEST(SmoothedObjective, ManyAbsoluteValueTermsMatchTheSmoothingKernel) {
  const int n = 2, m = 5;
  const std::vector<std::pair<int, double>> terms = {{0, 1.0}, {1, 0.5}, {2, 2.0},
                                                     {3, 0.25}, {4, 1.5}, {1, 3.0}};
  ocp::Cost stage, terminal;
  for (const auto& [i, a] : terms) stage.add_max_term(test::abs_control(n, m, i, a));
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Constant(n, m, 0.1);
  const ocp::Problem problem(3, Eigen::VectorXd::Zero(n),
                             std::make_unique<test::TestLinear>(A, B, Eigen::VectorXd::Zero(n)),
                             std::move(stage), std::move(terminal));
  ocp::DualWeights duals(problem);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  for (Eigen::Index i = 0; i < duals.flat().size(); ++i) duals.flat()[i] = U(rng);
  for (double eta : {1.0, 1e-2, 1e-6}) {
    SmoothedObjective objective(problem, duals, eta);
    for (int trial = 0; trial < 6; ++trial) {
      const int t = trial % 3;
      Eigen::VectorXd x = Eigen::VectorXd::Zero(n), u(m);
      for (int j = 0; j < m; ++j) u[j] = U(rng);
      if (trial == 0) u.setZero();                     // every term at its kink
      if (trial == 1) u *= 1e4;                        // far from the kinks
      if (trial == 2) u[1] = 1e-3 * eta;               // near a tie
      double value = 0.0;
      Eigen::VectorXd lu_ref = Eigen::VectorXd::Zero(m);
      Eigen::MatrixXd luu_ref = Eigen::MatrixXd::Zero(m, m);
      for (std::size_t k = 0; k < terms.size(); ++k) {
        const auto [i, a] = terms[k];
        const Eigen::Vector2d g(a * u[i], -a * u[i]);
        Eigen::VectorXd lambda(2);
        value += core::smooth_max(g, duals.log_theta(t, static_cast<int>(k)), eta, lambda);
        lu_ref[i] += a * (lambda[0] - lambda[1]);
        luu_ref(i, i) += 4.0 * a * a * lambda[0] * lambda[1] / eta;
      }
      Eigen::VectorXd lx(n), lu(m);
      Eigen::MatrixXd lxx(n, n), lux(m, n), luu(m, m);
      const double v = objective.derivatives(t, x, u, lx, lu, lxx, lux, luu);
      const double scale = std::max(1.0, std::abs(value));
      EXPECT_NEAR(v, value, 1e-13 * scale) << "eta " << eta << " trial " << trial;
      EXPECT_NEAR(objective.value(t, x, u), value, 1e-13 * scale);
      EXPECT_TRUE(lx.isZero(0.0));
      EXPECT_TRUE(lxx.isZero(0.0));
      EXPECT_TRUE(lux.isZero(0.0));
      for (int j = 0; j < m; ++j) {
        EXPECT_NEAR(lu[j], lu_ref[j], 1e-14 * (1.0 + std::abs(lu_ref[j]))) << j;
        for (int c = 0; c < m; ++c) {
          EXPECT_NEAR(luu(j, c), luu_ref(j, c), 1e-12 * std::abs(luu_ref(j, c)) + 1e-300)
              << "eta " << eta << " trial " << trial << " (" << j << ", " << c << ")";
        }
      }
    }
  }
}

TEST(SmoothedObjective, TendsToTheTrueObjectiveAsEtaShrinks) {
  const ocp::Problem problem = curved_problem();
  ocp::DualWeights duals(problem);
  ActivePieceObjective truth(problem);
  const Eigen::Vector3d x(0.3, -0.1, 0.2);
  const Eigen::Vector2d u(0.4, -0.3);
  for (double eta : {1e-2, 1e-5, 1e-9}) {
    SmoothedObjective objective(problem, duals, eta);
    // |smoothed - max| <= eta * log(K) for uniform duals.
    EXPECT_NEAR(objective.value(1, x, u), truth.value(1, x, u), eta * std::log(3.0) * 3 + 1e-14);
  }
  EXPECT_THROW(SmoothedObjective(problem, duals, 0.0), std::invalid_argument);
}

// A max-term that forwards to another one but hides what it is (not affine, not a DiscHinge),
// so that the objectives take their general path through the MaxTerm calls.
class Opaque final : public ocp::MaxTerm {
 public:
  explicit Opaque(std::unique_ptr<ocp::MaxTerm> inner) : inner_(std::move(inner)) {}
  int num_pieces() const override { return inner_->num_pieces(); }
  void values(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& u,
              Eigen::Ref<Eigen::VectorXd> g) const override {
    inner_->values(t, x, u, g);
  }
  void jacobians(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> g,
                 Eigen::Ref<Eigen::MatrixXd> gx, Eigen::Ref<Eigen::MatrixXd> gu) const override {
    inner_->jacobians(t, x, u, g, gx, gu);
  }
  void add_weighted_hessians(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>& u,
                             const Eigen::Ref<const Eigen::VectorXd>& w,
                             Eigen::Ref<Eigen::MatrixXd> lxx, Eigen::Ref<Eigen::MatrixXd> lux,
                             Eigen::Ref<Eigen::MatrixXd> luu) const override {
    inner_->add_weighted_hessians(t, x, u, w, lxx, lux, luu);
  }
  std::unique_ptr<ocp::MaxTerm> clone() const override {
    return std::make_unique<Opaque>(inner_->clone());
  }

 private:
  std::unique_ptr<ocp::MaxTerm> inner_;
};

// n = 4, m = 2: disc hinges on (x0, x1) and on (x3, x2) (iy < ix), affine hinges on x and u
// and on x alone, an |u_1| term and a curved general term between them; the terminal cost
// has a disc hinge and an affine hinge. `opaque` hides every hinge from the fast path.
ocp::Problem hinge_problem(bool opaque) {
  const int n = 4, m = 2;
  const auto wrap = [&](std::unique_ptr<ocp::MaxTerm> term) -> std::unique_ptr<ocp::MaxTerm> {
    if (opaque) return std::make_unique<Opaque>(std::move(term));
    return term;
  };
  ocp::Cost stage, terminal;
  stage.set_smooth(std::make_unique<test::TestQuadratic>(
      Eigen::MatrixXd::Identity(n + m, n + m) * 0.2, Eigen::VectorXd::Constant(n + m, 0.1)));
  stage.add_max_term(wrap(ocp::disc_hinge(0, 1, Eigen::Vector2d(0.3, -0.2), 1.0, 10.0)));
  stage.add_max_term(wrap(ocp::hinge(Eigen::Vector4d(0.5, -1.0, 0.0, 2.0), Eigen::Vector2d(0.0, 1.5),
                                     0.2, 3.0)));
  stage.add_max_term(test::abs_control(n, m, 1, 0.7));
  stage.add_max_term(std::make_unique<test::TestQuadraticMax>(Eigen::Vector2d(0.1, -0.2), 0.8,
                                                              1.5, m, true));
  stage.add_max_term(wrap(ocp::disc_hinge(3, 2, Eigen::Vector2d(-0.4, 0.5), 0.7, 2.0)));
  stage.add_max_term(wrap(ocp::hinge(Eigen::Vector3d(0.0, 0.0, -1.0), Eigen::VectorXd(), 0.1)));
  terminal.add_max_term(wrap(ocp::disc_hinge(1, 0, Eigen::Vector2d(0.2, 0.1), 0.5, 4.0)));
  terminal.add_max_term(wrap(ocp::hinge(Eigen::Vector2d(1.0, 1.0), Eigen::VectorXd(), -0.3)));
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n), B = Eigen::MatrixXd::Constant(n, m, 0.1);
  return ocp::Problem(3, Eigen::VectorXd::Zero(n),
                      std::make_unique<test::TestLinear>(A, B, Eigen::VectorXd::Zero(n)),
                      std::move(stage), std::move(terminal));
}

struct Derivs {
  double value = 0.0;
  Eigen::VectorXd lx, lu;
  Eigen::MatrixXd lxx, lux, luu;
};

Derivs derivatives_of(StageObjective& objective, int t, const Eigen::VectorXd& x,
                      const Eigen::VectorXd& u, bool hessians) {
  Derivs d;
  const Eigen::Index n = x.size(), m = u.size();
  d.lx = Eigen::VectorXd::Constant(n, 7.0);  // overwritten
  d.lu = Eigen::VectorXd::Constant(m, 7.0);
  d.lxx = Eigen::MatrixXd::Constant(n, n, 7.0);
  d.lux = Eigen::MatrixXd::Constant(m, n, 7.0);
  d.luu = Eigen::MatrixXd::Constant(m, m, 7.0);
  d.value = hessians ? objective.derivatives(t, x, u, d.lx, d.lu, d.lxx, d.lux, d.luu)
                     : objective.gradient(t, x, u, d.lx, d.lu, d.lxx, d.lux, d.luu);
  return d;
}

double max_rel_diff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.size() == 0) return 0.0;
  const double scale = std::max(1.0, b.cwiseAbs().maxCoeff());
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

// Hinges (disc and affine) take the fast path; it must give what the general path through the
// MaxTerm calls gives, to rounding, at random points and duals, deep inside and far outside
// the obstacles (one piece's weight underflows: the path that skips it), at a disc's centre,
// with duals at the floor kMinLogWeight (an underflowed theta) and for eta down to 1e-8.
TEST(SmoothedObjective, HingeFastPathMatchesTheGeneralPath) {
  const ocp::Problem fast_problem = hinge_problem(false);
  const ocp::Problem general_problem = hinge_problem(true);
  const int n = 4, m = 2, T = fast_problem.horizon();
  ocp::DualWeights duals(fast_problem);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> U(-1.5, 1.5);
  int compared = 0;
  for (double eta : {3.0, 0.1, 1e-3, 1e-8}) {
    for (int trial = 0; trial < 24; ++trial) {
      for (Eigen::Index i = 0; i < duals.flat().size(); ++i) duals.flat()[i] = 3.0 * U(rng);
      if (trial % 4 == 1) {
        for (Eigen::Index i = 0; i < duals.flat().size(); i += 2) duals.flat()[i] = core::kMinLogWeight;
      }
      if (trial % 4 == 2) {
        for (Eigen::Index i = 1; i < duals.flat().size(); i += 2) duals.flat()[i] = core::kMinLogWeight;
      }
      SmoothedObjective fast(fast_problem, duals, eta);
      SmoothedObjective general(general_problem, duals, eta);
      for (int t : {0, 2, T}) {
        const int mt = t < T ? m : 0;
        Eigen::VectorXd x(n), u(mt);
        for (int i = 0; i < n; ++i) x[i] = U(rng);
        for (int i = 0; i < mt; ++i) u[i] = U(rng);
        if (trial % 6 == 3) x *= 50.0;                         // far outside / inside: h huge
        if (trial % 6 == 4) x.head(2) << 0.3, -0.2;            // the first disc's centre
        if (trial % 6 == 5) x.head(2) << 0.3 + 1.0, -0.2;      // on its rim: h = 0
        for (bool hessians : {true, false}) {
          const Derivs a = derivatives_of(fast, t, x, u, hessians);
          const Derivs b = derivatives_of(general, t, x, u, hessians);
          const std::string where = "eta " + std::to_string(eta) + " trial " +
                                    std::to_string(trial) + " t " + std::to_string(t);
          ASSERT_TRUE(std::isfinite(a.value)) << where;
          EXPECT_NEAR(a.value, b.value, 1e-13 * std::max(1.0, std::abs(b.value))) << where;
          EXPECT_LE(max_rel_diff(a.lx, b.lx), 1e-13) << where;
          EXPECT_LE(max_rel_diff(a.lu, b.lu), 1e-13) << where;
          if (hessians) {
            EXPECT_LE(max_rel_diff(a.lxx, b.lxx), 1e-12) << where;
            EXPECT_LE(max_rel_diff(a.lux, b.lux), 1e-12) << where;
            EXPECT_LE(max_rel_diff(a.luu, b.luu), 1e-12) << where;
            EXPECT_TRUE(a.lxx.allFinite() && a.lux.allFinite() && a.luu.allFinite()) << where;
          }
          EXPECT_NEAR(fast.value(t, x, u), a.value, 1e-13 * std::max(1.0, std::abs(a.value)));
          EXPECT_NEAR(general.value(t, x, u), b.value, 1e-13 * std::max(1.0, std::abs(b.value)));
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 4 * 24 * 3 * 2);
}

// A horizon-2 problem on x (n), u (m) with identity dynamics, u entering every state, and
// `term` as the only part of the stage cost.
ocp::Problem one_term_problem(int n, int m, std::unique_ptr<ocp::MaxTerm> term) {
  ocp::Cost stage, terminal;
  stage.add_max_term(std::move(term));
  return ocp::Problem(2, Eigen::VectorXd::Zero(n),
                      std::make_unique<test::TestLinear>(Eigen::MatrixXd::Identity(n, n),
                                                         Eigen::MatrixXd::Ones(n, m),
                                                         Eigen::VectorXd::Zero(n)),
                      std::move(stage), std::move(terminal));
}

// The smoothed hinge max(0, h) for duals log_theta and eta, from the smoothing kernel
// core::smooth_max (which evaluates every exponential): value, weights lambda, gradient
// lambda_h grad h and Hessian lambda_h hess h + (lambda_0 lambda_h / eta) grad h grad h'.
struct SmoothedHinge {
  double value = 0.0;
  Eigen::VectorXd lambda, grad;
  Eigen::MatrixXd hess;
};

SmoothedHinge smoothed_hinge(double h, const Eigen::VectorXd& grad_h, const Eigen::MatrixXd& hess_h,
                             const Eigen::Ref<const Eigen::VectorXd>& log_theta, double eta) {
  SmoothedHinge s;
  s.lambda.resize(2);
  s.value = core::smooth_max(Eigen::Vector2d(0.0, h), log_theta, eta, s.lambda);
  s.grad = s.lambda[1] * grad_h;
  s.hess = s.lambda[1] * hess_h + (s.lambda[0] * s.lambda[1] / eta) * grad_h * grad_h.transpose();
  return s;
}

// One disc hinge alone, against closed forms from the smoothing kernel core::smooth_max (which
// evaluates every exponential): value, gradient lambda_h grad h and Hessian
// lambda_h hess h + (lambda_0 lambda_h / eta) grad h grad h', where grad h and hess h are
// written out here from h = w (R - |p - c|). Includes points where a piece's weight is far
// below 2^-1022 (skipped by the fast path), and the Hessian against central differences of
// the gradient where it is moderate.
TEST(SmoothedObjective, DiscHingeMatchesTheSmoothingKernelAndDifferences) {
  const int n = 3, m = 1;
  const Eigen::Vector2d c(0.5, -1.0);
  const double R = 2.0, w = 10.0;
  const ocp::Problem problem = one_term_problem(n, m, ocp::disc_hinge(0, 2, c, R, w));
  ocp::DualWeights duals(problem);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-4.0, 4.0);
  int skipped = 0;
  for (double eta : {1.0, 1e-2, 1e-8}) {
    for (int trial = 0; trial < 30; ++trial) {
      duals.log_theta(0, 0) << U(rng), U(rng);
      if (trial == 1) duals.log_theta(0, 0)[1] = core::kMinLogWeight;
      if (trial == 2) duals.log_theta(0, 0)[0] = core::kMinLogWeight;
      SmoothedObjective objective(problem, duals, eta);
      Eigen::VectorXd x(n), u = Eigen::VectorXd::Zero(m);
      x << c[0] + U(rng), 0.7, c[1] + U(rng);
      if (trial == 3) x[0] = c[0] + R + 1e-3 * eta;  // just outside the rim
      const Eigen::Vector2d d(x[0] - c[0], x[2] - c[1]);
      const double r = d.norm();
      const double h = w * (R - r);
      Eigen::Vector3d grad_h(-w * d[0] / r, 0.0, -w * d[1] / r);
      Eigen::Matrix3d hess_h = Eigen::Matrix3d::Zero();
      const Eigen::Vector2d nrm = d / r;
      const Eigen::Matrix2d block = -(w / r) * (Eigen::Matrix2d::Identity() - nrm * nrm.transpose());
      hess_h(0, 0) = block(0, 0);
      hess_h(0, 2) = block(0, 1);
      hess_h(2, 0) = block(1, 0);
      hess_h(2, 2) = block(1, 1);
      const SmoothedHinge reference = smoothed_hinge(h, grad_h, hess_h, duals.log_theta(0, 0), eta);
      const double value = reference.value;
      const Eigen::VectorXd& grad = reference.grad;
      const Eigen::MatrixXd& hess = reference.hess;
      if (reference.lambda[0] < 1e-300 || reference.lambda[1] < 1e-300) ++skipped;
      const Derivs got = derivatives_of(objective, 0, x, u, true);
      const std::string where = "eta " + std::to_string(eta) + " trial " + std::to_string(trial);
      EXPECT_NEAR(got.value, value, 1e-13 * std::max(1.0, std::abs(value))) << where;
      EXPECT_LE(max_rel_diff(got.lx, grad), 1e-13) << where;
      EXPECT_TRUE(got.lu.isZero(0.0) && got.lux.isZero(0.0) && got.luu.isZero(0.0)) << where;
      EXPECT_LE((got.lxx - hess).cwiseAbs().maxCoeff(),
                1e-12 * std::max(1.0, hess.cwiseAbs().maxCoeff())) << where;
      if (eta == 1.0) {
        auto gradient_of = [&](const Eigen::VectorXd& v) {
          return Eigen::VectorXd(derivatives_of(objective, 0, v, u, false).lx);
        };
        testing::DerivativeCheckOptions options;
        const Eigen::MatrixXd numeric = testing::numeric_jacobian(gradient_of, x, options);
        EXPECT_LE(max_rel_diff(got.lxx, numeric), 1e-6) << where;
      }
    }
  }
  EXPECT_GT(skipped, 10);  // the skipping path was exercised
}

// The affine hinge max(0, a'(x, u) + b) in closed form: gradient lambda_h a, Hessian
// (lambda_0 lambda_h / eta) a a' over the stacked (x, u), split into lxx, lux, luu.
TEST(SmoothedObjective, AffineHingeMatchesTheSmoothingKernel) {
  const int n = 3, m = 2;
  Eigen::VectorXd ax(n), au(m);
  ax << 0.5, 0.0, -2.0;
  au << 0.0, 1.5;
  const double b = 0.3, weight = 4.0;
  const ocp::Problem problem = one_term_problem(n, m, ocp::hinge(ax, au, b, weight));
  ocp::DualWeights duals(problem);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  Eigen::VectorXd a(n + m);
  a << weight * ax, weight * au;
  for (double eta : {1.0, 1e-3, 1e-8}) {
    for (int trial = 0; trial < 20; ++trial) {
      duals.log_theta(1, 0) << U(rng), U(rng);
      SmoothedObjective objective(problem, duals, eta);
      Eigen::VectorXd z(n + m);
      for (int i = 0; i < n + m; ++i) z[i] = U(rng);
      if (trial == 0) z *= 1e-9;
      const double h = a.dot(z) + weight * b;
      const Eigen::MatrixXd hess_h = Eigen::MatrixXd::Zero(n + m, n + m);  // affine
      const SmoothedHinge reference = smoothed_hinge(h, a, hess_h, duals.log_theta(1, 0), eta);
      const double value = reference.value;
      const Eigen::VectorXd& grad = reference.grad;
      const Eigen::MatrixXd& hess = reference.hess;
      const Derivs got = derivatives_of(objective, 1, z.head(n), z.tail(m), true);
      EXPECT_NEAR(got.value, value, 1e-13 * std::max(1.0, std::abs(value)));
      EXPECT_LE(max_rel_diff(got.lx, grad.head(n)), 1e-13);
      EXPECT_LE(max_rel_diff(got.lu, grad.tail(m)), 1e-13);
      const double hs = std::max(1.0, hess.cwiseAbs().maxCoeff());
      EXPECT_LE((got.lxx - hess.topLeftCorner(n, n)).cwiseAbs().maxCoeff(), 1e-12 * hs);
      EXPECT_LE((got.lux - hess.bottomLeftCorner(m, n)).cwiseAbs().maxCoeff(), 1e-12 * hs);
      EXPECT_LE((got.luu - hess.bottomRightCorner(m, m)).cwiseAbs().maxCoeff(), 1e-12 * hs);
    }
  }
}

}  // namespace
}  // namespace tron::solvers
