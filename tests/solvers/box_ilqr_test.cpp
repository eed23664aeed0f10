// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Control bounds in iLQR, TRON-iLQR and ADMM against independent solutions of the condensed
// problem (box_reference.hpp: accelerated proximal gradient plus an exact KKT-checked
// refinement), feasibility of every point the solvers evaluate, and the certificate with a box.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "solvers/box_reference.hpp"
#include "solvers/test_models.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/solvers/active_piece_objective.hpp"
#include "tron/solvers/admm.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/lq_certificate.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace tron::solvers {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::VectorXd tile(const Eigen::VectorXd& v, int T) { return v.replicate(T, 1); }

// A random LQ problem (no max-terms) and a box that cuts its unconstrained optimum: bounds at
// +-(fraction of the largest |u_i|), asymmetric, one side infinite when `open_side`.
struct BoxLq {
  test::ConvexData data;
  test::Condensed condensed;
  Eigen::VectorXd lo, hi;  // m
};

BoxLq random_box_lq(std::mt19937& rng, int T, int n, int m, bool open_side) {
  BoxLq p;
  p.data = test::random_convex(rng, T, n, m, 1.0);
  p.data.stage_terms.clear();
  p.data.terminal_terms.clear();
  p.data.x0 *= 3.0;
  p.condensed = test::condense(p.data);
  const Eigen::VectorXd free = p.condensed.Hc.llt().solve(-p.condensed.gc);
  const Eigen::MatrixXd U = test::as_controls(free, m, T);
  p.lo.resize(m);
  p.hi.resize(m);
  for (int i = 0; i < m; ++i) {
    const double top = U.row(i).cwiseAbs().maxCoeff();
    p.lo[i] = -0.4 * top;
    p.hi[i] = 0.6 * top;
  }
  if (open_side) p.hi[0] = kInf;
  return p;
}

// A StageObjective that forwards to the problem's own objective and records the largest box
// violation of any control it is evaluated at: every trial point of the line search.
class FeasibilityWatch final : public StageObjective {
 public:
  explicit FeasibilityWatch(const ocp::Problem& problem) : problem_(problem), inner_(problem) {}
  double value(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& u) override {
    watch(t, u);
    return inner_.value(t, x, u);
  }
  double derivatives(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                     const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> lx,
                     Eigen::Ref<Eigen::VectorXd> lu, Eigen::Ref<Eigen::MatrixXd> lxx,
                     Eigen::Ref<Eigen::MatrixXd> lux, Eigen::Ref<Eigen::MatrixXd> luu) override {
    watch(t, u);
    return inner_.derivatives(t, x, u, lx, lu, lxx, lux, luu);
  }
  double worst = 0.0;
  long evaluations = 0;

 private:
  void watch(int t, const Eigen::Ref<const Eigen::VectorXd>& u) {
    if (t >= problem_.horizon()) return;
    ++evaluations;
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      worst = std::max({worst, problem_.control_min()[i] - u[i], u[i] - problem_.control_max()[i]});
    }
  }
  const ocp::Problem& problem_;
  ActivePieceObjective inner_;
};

// iLQR with bounds on box-constrained LQ problems of every workspace size (fixed 2x1, 3x2,
// 4x2, 6x3 and dynamic 5x3) reaches the condensed optimum to 1e-8.
TEST(BoxIlqr, MatchesTheCondensedBoxQpOptimum) {
  const int sizes[][2] = {{2, 1}, {3, 2}, {4, 2}, {6, 3}, {5, 3}};
  int problems = 0, active_total = 0;
  for (const auto& size : sizes) {
    for (int seed = 0; seed < 3; ++seed) {
      std::mt19937 rng(1000 + 17 * seed + size[0] * 3 + size[1]);
      const int n = size[0], m = size[1], T = 8 + 3 * seed;
      const BoxLq p = random_box_lq(rng, T, n, m, seed == 2);
      const test::BoxReference truth =
          test::box_reference(p.condensed.Hc, p.condensed.gc, Eigen::VectorXd::Zero(m * T),
                              tile(p.lo, T), tile(p.hi, T));
      ASSERT_TRUE(truth.kkt) << "reference not converged";
      ocp::Problem problem = test::make_problem(p.data);
      problem.set_control_bounds(p.lo, p.hi);
      Ilqr ilqr(problem);
      const TrajectoryResult r = ilqr.solve(Eigen::MatrixXd::Zero(m, T));
      const Eigen::MatrixXd expected = test::as_controls(truth.u, m, T);
      const double scale = 1.0 + expected.cwiseAbs().maxCoeff();
      EXPECT_EQ(r.status, core::Status::kConverged) << r.message;
      EXPECT_LE((r.u - expected).cwiseAbs().maxCoeff(), 1e-8 * scale)
          << "n " << n << " m " << m << " seed " << seed << "\n" << r.full_report();
      EXPECT_EQ(problem.control_bound_violation(r.u), 0.0);
      EXPECT_NEAR(r.objective, truth.value + p.condensed.c0,
                  1e-10 * std::max(1.0, std::abs(truth.value)));
      // The stopping measure is the projected gradient: small although bounds are active.
      EXPECT_LE(r.stationarity, 1e-9);
      for (int t = 0; t < T; ++t) {
        for (int i = 0; i < m; ++i) {
          active_total += (r.u(i, t) == p.lo[i] || r.u(i, t) == p.hi[i]) ? 1 : 0;
        }
      }
      ++problems;
    }
  }
  EXPECT_EQ(problems, 15);
  EXPECT_GT(active_total, 30);  // the bounds bite
}

// Every control iLQR evaluates (initial, trial and accepted) lies in the box, on a nonlinear
// problem started far outside it; the optimum satisfies the box KKT conditions of the exact
// (finite-difference-free, adjoint) gradient.
TEST(BoxIlqr, EveryEvaluatedControlIsFeasibleOnANonlinearProblem) {
  const int T = 30;
  ocp::Cost stage, terminal;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(5, 5);
  H.diagonal() << 0.1, 0.1, 0.0, 0.2, 0.2;
  stage.set_smooth(std::make_unique<test::TestQuadratic>(H, Eigen::VectorXd::Zero(5)));
  const Eigen::Vector3d goal(2.0, 1.0, 0.0);
  terminal.set_smooth(std::make_unique<test::TestQuadratic>(
      20.0 * Eigen::MatrixXd::Identity(3, 3), -20.0 * goal, 10.0 * goal.squaredNorm()));
  ocp::Problem problem(T, Eigen::Vector3d::Zero(), std::make_unique<test::TestUnicycle>(0.1),
                       std::move(stage), std::move(terminal));
  problem.set_control_bounds(Eigen::Vector2d(-0.5, -1.0), Eigen::Vector2d(1.0, 1.0));
  FeasibilityWatch watch(problem);
  Ilqr ilqr(problem, watch);
  Eigen::MatrixXd u0(2, T);
  u0.row(0).setConstant(5.0);
  u0.row(1).setConstant(-3.0);
  const TrajectoryResult r = ilqr.solve(u0);
  EXPECT_EQ(r.status, core::Status::kConverged) << r.message;
  EXPECT_GT(watch.evaluations, 100);
  EXPECT_EQ(watch.worst, 0.0);
  EXPECT_EQ(problem.control_bound_violation(r.u), 0.0);
  // Box KKT by an independent adjoint pass with central-difference Jacobians of the dynamics.
  Eigen::MatrixXd x;
  ASSERT_TRUE(problem.rollout(r.u, x));
  const double dt = 0.1;
  Eigen::Vector3d p = 20.0 * (x.col(T) - goal);
  int active = 0;
  for (int t = T - 1; t >= 0; --t) {
    const double th = x(2, t), v = r.u(0, t);
    Eigen::Matrix<double, 3, 2> B;
    B << dt * std::cos(th), 0.0, dt * std::sin(th), 0.0, 0.0, dt;
    Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
    A(0, 2) = -dt * v * std::sin(th);
    A(1, 2) = dt * v * std::cos(th);
    const Eigen::Vector2d grad = Eigen::Vector2d(0.2 * r.u(0, t), 0.2 * r.u(1, t)) + B.transpose() * p;
    for (int i = 0; i < 2; ++i) {
      const bool at_lo = r.u(i, t) == problem.control_min()[i];
      const bool at_hi = r.u(i, t) == problem.control_max()[i];
      active += (at_lo || at_hi) ? 1 : 0;
      if (at_lo) EXPECT_GE(grad[i], -1e-7) << t;
      else if (at_hi) EXPECT_LE(grad[i], 1e-7) << t;
      else EXPECT_LE(std::abs(grad[i]), 1e-7) << t << " " << i;
    }
    p = Eigen::Vector3d(0.1 * x(0, t), 0.1 * x(1, t), 0.0) + A.transpose() * p;
  }
  EXPECT_GT(active, 0);
}

// Problems whose optimum is interior give the same answer with and without a loose box.
TEST(BoxIlqr, LooseBoundsChangeNothing) {
  std::mt19937 rng(5);
  test::ConvexData d = test::random_convex(rng, 10, 3, 2, 1.0);
  d.stage_terms.clear();
  d.terminal_terms.clear();
  ocp::Problem free_problem = test::make_problem(d);
  ocp::Problem boxed = test::make_problem(d);
  boxed.set_control_bounds(Eigen::Vector2d(-1e3, -1e3), Eigen::Vector2d(1e3, 1e3));
  Ilqr a(free_problem), b(boxed);
  const TrajectoryResult ra = a.solve(Eigen::MatrixXd::Zero(2, 10));
  const TrajectoryResult rb = b.solve(Eigen::MatrixXd::Zero(2, 10));
  EXPECT_LE((ra.u - rb.u).cwiseAbs().maxCoeff(), 1e-10);
}

// L1 control costs + box on a convex problem: TRON-iLQR (defaults) and ADMM reach the optimum
// of the condensed composite problem (FISTA with the clipped soft threshold, refined).
struct BoxL1 {
  test::ConvexData data;
  test::Condensed condensed;
  Eigen::VectorXd w;  // L1 weight per condensed component
  Eigen::VectorXd lo, hi;
};

// The problem of BoxL1 with the library's |u_i| terms (which ADMM recognises as L1 terms).
ocp::Problem make_l1_problem(const BoxL1& p) {
  const test::ConvexData& d = p.data;
  ocp::Cost stage, terminal;
  stage.set_smooth(std::make_unique<test::TestQuadratic>(d.H, d.h));
  for (int i = 0; i < d.m; ++i) stage.add_max_term(ocp::abs_control(i, p.w[i]));
  terminal.set_smooth(std::make_unique<test::TestQuadratic>(d.HT, d.hT));
  ocp::Problem problem(d.T, d.x0, std::make_unique<test::TestLinear>(d.A, d.B, d.c),
                       std::move(stage), std::move(terminal));
  problem.set_control_bounds(p.lo, p.hi);
  return problem;
}

BoxL1 random_box_l1(std::mt19937& rng, int T, int n, int m) {
  BoxL1 p;
  p.data = test::random_convex(rng, T, n, m, 0.3, true);
  // Keep the |u_i| terms only.
  p.data.stage_terms.erase(p.data.stage_terms.begin() + m, p.data.stage_terms.end());
  p.data.terminal_terms.clear();
  p.data.x0 *= 3.0;
  test::Condensed c = test::condense(p.data);
  Eigen::VectorXd weight(m);
  for (int i = 0; i < m; ++i) weight[i] = p.data.stage_terms[i].Au()(i, 0);
  p.w = tile(weight, T);
  // The condensed smooth part; the |u| terms are handled by the prox.
  p.condensed.Hc = c.Hc;
  p.condensed.gc = c.gc;
  p.condensed.c0 = c.c0;
  const Eigen::MatrixXd U = test::as_controls(c.Hc.llt().solve(-c.gc), m, T);
  p.lo.resize(m);
  p.hi.resize(m);
  for (int i = 0; i < m; ++i) {
    const double top = U.row(i).cwiseAbs().maxCoeff();
    p.lo[i] = -0.5 * top;
    p.hi[i] = 0.5 * top;
  }
  return p;
}

TEST(BoxTron, TronAndAdmmWithBoundsAndL1MatchTheIndependentOptimum) {
  int active_total = 0;
  for (int seed = 0; seed < 4; ++seed) {
    std::mt19937 rng(300 + seed);
    const int T = 8 + seed, n = 2 + seed % 2, m = 1 + seed % 2;
    const BoxL1 p = random_box_l1(rng, T, n, m);
    const test::BoxReference truth =
        test::box_reference(p.condensed.Hc, p.condensed.gc, p.w, tile(p.lo, T), tile(p.hi, T));
    ASSERT_TRUE(truth.kkt) << "reference not converged";
    const double optimum = truth.value + p.condensed.c0;
    const double scale = std::max(1.0, std::abs(optimum));
    const ocp::Problem problem = make_l1_problem(p);
    // The composite objective through the problem agrees with the condensed one.
    ASSERT_NEAR(problem.objective(test::as_controls(truth.u, m, T)), optimum, 1e-9 * scale);

    TronIlqr tron(problem);
    ASSERT_TRUE(tron.certifies());
    const Eigen::MatrixXd u0 = Eigen::MatrixXd::Constant(m, T, 10.0);  // outside the box
    const TrajectoryResult r = tron.solve(u0);
    EXPECT_EQ(r.status, core::Status::kConverged) << r.message;
    EXPECT_EQ(problem.control_bound_violation(r.u), 0.0);
    EXPECT_LE((r.objective - optimum) / scale, 1e-6) << r.full_report();
    EXPECT_GE(r.objective, optimum - 1e-10 * scale);
    // The certificate with a box: a valid bound (below the optimum) and a small gap.
    EXPECT_LE(r.lower_bound, optimum + 1e-10 * scale) << r.full_report();
    EXPECT_LE(r.gap, 1e-6);
    for (const auto& row : r.history) EXPECT_LE(row.lower_bound, optimum + 1e-10 * scale);

    AdmmOptions ao;
    ao.verbosity = 0;
    ao.max_iterations = 3000;
    ao.primal_tolerance = ao.dual_tolerance = 1e-9;
    Admm admm(problem, ao);
    const TrajectoryResult ra = admm.solve(u0);
    EXPECT_EQ(problem.control_bound_violation(ra.u), 0.0);
    EXPECT_LE(std::abs(ra.objective - optimum) / scale, 1e-6) << ra.message;
    const Eigen::MatrixXd expected = test::as_controls(truth.u, m, T);
    for (int t = 0; t < T; ++t)
      for (int i = 0; i < m; ++i)
        active_total += (expected(i, t) == p.lo[i] || expected(i, t) == p.hi[i]) ? 1 : 0;
  }
  EXPECT_GT(active_total, 4);
}

// A box with an infinite side: no certificate (NaN), never a wrong one.
TEST(BoxTron, NoCertificateWithAnOpenBox) {
  std::mt19937 rng(9);
  BoxL1 p = random_box_l1(rng, 8, 2, 1);
  ocp::Problem problem = test::make_problem(p.data);
  Eigen::VectorXd hi = p.hi;
  hi[0] = kInf;
  problem.set_control_bounds(p.lo, hi);
  TronIlqr tron(problem);
  EXPECT_FALSE(tron.certifies());
  const TrajectoryResult r = tron.solve(Eigen::MatrixXd::Zero(1, 8));
  EXPECT_TRUE(std::isnan(r.lower_bound));
  EXPECT_NE(r.certificate_note.find("infinite side"), std::string::npos) << r.certificate_note;
  EXPECT_EQ(problem.control_bound_violation(r.u), 0.0);
}

// The bound for random duals and a box: below the box-constrained Lagrangian minimum computed
// independently, and equal to it to 1e-9 (the certificate minimises over the box exactly).
TEST(BoxCertificate, BoundIsTheBoxConstrainedLagrangianMinimum) {
  std::mt19937 rng(12);
  const BoxL1 p = random_box_l1(rng, 9, 3, 2);
  ocp::Problem problem = test::make_problem(p.data);
  problem.set_control_bounds(p.lo, p.hi);
  LqCertificate certificate(problem);
  ASSERT_TRUE(certificate.can_bound());
  ocp::DualWeights duals(problem);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  for (int trial = 0; trial < 4; ++trial) {
    // |u_i| = max(a u_i, -a u_i) with weights (theta, 1 - theta): the Lagrangian's term is
    // a (2 theta - 1) u_i, linear in u.
    Eigen::VectorXd g = p.condensed.gc;
    for (int t = 0; t < 9; ++t) {
      for (int i = 0; i < 2; ++i) {
        const double theta = 1.0 / (1.0 + std::exp(-U(rng)));
        duals.log_theta(t, i)[0] = std::log(theta);
        duals.log_theta(t, i)[1] = std::log(1.0 - theta);
        g[2 * t + i] += p.w[2 * t + i] * (2.0 * theta - 1.0);
      }
    }
    const test::BoxReference truth = test::box_reference(
        p.condensed.Hc, g, Eigen::VectorXd::Zero(18), tile(p.lo, 9), tile(p.hi, 9));
    ASSERT_TRUE(truth.kkt);
    const double minimum = truth.value + p.condensed.c0;
    Eigen::MatrixXd u = Eigen::MatrixXd::Zero(2, 9), x;
    ASSERT_TRUE(problem.rollout(u, x));
    const DualCheck check = certificate.evaluate(duals, x, u, true);
    const double scale = std::max(1.0, std::abs(minimum));
    EXPECT_LE(check.lower_bound, minimum + 1e-12 * scale);
    EXPECT_GE(check.lower_bound, minimum - 1e-9 * scale);
  }
}

}  // namespace
}  // namespace tron::solvers
