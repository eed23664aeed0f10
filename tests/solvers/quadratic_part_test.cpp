// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// detail::QuadraticPart (a QuadraticCost's value and gradient written in place, its constant
// Hessian copied) against QuadraticCost::add_derivatives on zeroed blocks, on random costs with
// every feature (dense, diagonal and zero Q and R, cross term, linear terms, per-step
// references, scale, a stage cost without R); and the smoothed objective with a QuadraticCost
// against the same cost behind an opaque SmoothCost (the general path), L1 and hinge terms.
#include "tron/solvers/detail/quadratic_part.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <string>

#include "solvers/test_models.hpp"
#include "tron/ocp/dual_weights.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/quadratic_cost.hpp"
#include "tron/solvers/smoothed_objective.hpp"

namespace tron::solvers {
namespace {

Eigen::MatrixXd random_matrix(std::mt19937& rng, Eigen::Index rows, Eigen::Index cols) {
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::MatrixXd M(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) M(i, j) = N(rng);
  return M;
}

// kind: 0 zero, 1 diagonal, 2 dense (symmetric PSD).
Eigen::MatrixXd weight(std::mt19937& rng, int size, int kind) {
  if (kind == 0) return Eigen::MatrixXd::Zero(size, size);
  if (kind == 1) return Eigen::MatrixXd(random_matrix(rng, size, 1).cwiseAbs().asDiagonal());
  const Eigen::MatrixXd A = random_matrix(rng, size, size);
  return A * A.transpose();
}

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.size() == 0) return 0.0;
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

TEST(QuadraticPart, MatchesQuadraticCostOnRandomCosts) {
  std::mt19937 rng(21);
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = trial % 2 == 0 ? 6 : 3;
    const int m = trial % 3;  // 0: terminal-style (no R)
    const int horizon = 5;
    std::unique_ptr<ocp::QuadraticCost> cost;
    if (m == 0) {
      cost = std::make_unique<ocp::QuadraticCost>(weight(rng, n, trial % 3));
    } else {
      cost = std::make_unique<ocp::QuadraticCost>(weight(rng, n, trial % 3),
                                                  weight(rng, m, (trial / 3) % 3));
      if (trial % 4 == 1) cost->set_cross(0.1 * random_matrix(rng, m, n));
      if (trial % 5 == 2) cost->set_control_reference(random_matrix(rng, m, trial % 2 ? 1 : horizon + 1));
    }
    if (trial % 4 == 2) {
      cost->set_linear(random_matrix(rng, n, 1), m > 0 ? Eigen::VectorXd(random_matrix(rng, m, 1))
                                                       : Eigen::VectorXd());
    }
    if (trial % 3 == 1) cost->set_state_reference(random_matrix(rng, n, trial % 2 ? horizon + 1 : 1));
    if (trial % 2 == 0) cost->set_scale(0.7);  // with the linear terms too (trial % 4 == 2)
    const detail::QuadraticPart part(cost.get());
    ASSERT_TRUE(part.active());
    // A stage of size mu with a cost that has no R (m = 0, mu = 2) must give lu = 0.
    const int mu = m == 0 && trial % 2 == 1 ? 2 : m;
    for (int t : {0, 3, horizon}) {
      const Eigen::VectorXd x = random_matrix(rng, n, 1), u = random_matrix(rng, mu, 1);
      Eigen::VectorXd lx = Eigen::VectorXd::Zero(n), lu = Eigen::VectorXd::Zero(mu);
      Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(n, n), lux = Eigen::MatrixXd::Zero(mu, n),
                      luu = Eigen::MatrixXd::Zero(mu, mu);
      const double v = cost->add_derivatives(t, x, u, lx, lu, lxx, lux, luu);
      EXPECT_NEAR(cost->value(t, x, u), v, 1e-12 * std::max(1.0, std::abs(v)));
      for (bool hessians : {true, false}) {
        Eigen::VectorXd gx = Eigen::VectorXd::Constant(n, 9.0), gu = Eigen::VectorXd::Constant(mu, 9.0);
        Eigen::MatrixXd hxx = Eigen::MatrixXd::Constant(n, n, 9.0);
        Eigen::MatrixXd hux = Eigen::MatrixXd::Constant(mu, n, 9.0);
        Eigen::MatrixXd huu = Eigen::MatrixXd::Constant(mu, mu, 9.0);
        const double w = part.evaluate(t, x, u, gx, gu, hxx, hux, huu, hessians);
        const std::string where = "trial " + std::to_string(trial) + " t " + std::to_string(t);
        EXPECT_NEAR(w, v, 1e-13 * std::max(1.0, std::abs(v))) << where;
        EXPECT_LE(rel(gx, lx), 1e-13) << where;
        EXPECT_LE(rel(gu, lu), 1e-13) << where;
        if (hessians) {
          EXPECT_LE(rel(hxx, lxx), 1e-15) << where;
          EXPECT_LE(rel(hux, lux), 1e-15) << where;
          EXPECT_LE(rel(huu, luu), 1e-15) << where;
        } else {
          EXPECT_TRUE((hxx.array() == 9.0).all()) << where;  // left as they were
        }
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 60 * 3 * 2);
  EXPECT_FALSE(detail::QuadraticPart(nullptr).active());
}

// Forwards to a QuadraticCost but is not one: the objectives' general path.
class OpaqueSmooth final : public ocp::SmoothCost {
 public:
  explicit OpaqueSmooth(std::unique_ptr<ocp::SmoothCost> inner) : inner_(std::move(inner)) {}
  double value(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& u) const override {
    return inner_->value(t, x, u);
  }
  double add_derivatives(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> lx,
                         Eigen::Ref<Eigen::VectorXd> lu, Eigen::Ref<Eigen::MatrixXd> lxx,
                         Eigen::Ref<Eigen::MatrixXd> lux,
                         Eigen::Ref<Eigen::MatrixXd> luu) const override {
    return inner_->add_derivatives(t, x, u, lx, lu, lxx, lux, luu);
  }
  std::unique_ptr<ocp::SmoothCost> clone() const override {
    return std::make_unique<OpaqueSmooth>(inner_->clone());
  }

 private:
  std::unique_ptr<ocp::SmoothCost> inner_;
};

// Satellite-shaped (L1 controls only: the objective's tight |u| loop) and mixed steps (a hinge
// too), QuadraticCost stage and terminal parts with references, against the general path.
TEST(QuadraticPart, SmoothedObjectiveMatchesTheGeneralPath) {
  const int n = 4, m = 3, T = 4;
  std::mt19937 rng(4);
  for (bool mixed : {false, true}) {
    auto build = [&](bool opaque) {
      std::mt19937 r(9);  // the same costs for both
      auto stage_cost = std::make_unique<ocp::QuadraticCost>(weight(r, n, 2), weight(r, m, 1));
      stage_cost->set_cross(0.1 * random_matrix(r, m, n));
      stage_cost->set_state_reference(random_matrix(r, n, T + 1));
      stage_cost->set_scale(0.5);
      auto terminal_cost = std::make_unique<ocp::QuadraticCost>(weight(r, n, 1));
      terminal_cost->set_state_reference(random_matrix(r, n, 1));
      ocp::Cost stage, terminal;
      if (opaque) {
        stage.set_smooth(std::make_unique<OpaqueSmooth>(std::move(stage_cost)));
        terminal.set_smooth(std::make_unique<OpaqueSmooth>(std::move(terminal_cost)));
      } else {
        stage.set_smooth(std::move(stage_cost));
        terminal.set_smooth(std::move(terminal_cost));
      }
      stage.add_max_terms(ocp::l1_controls(Eigen::Vector3d(100.0, 0.5, 2.0)));
      if (mixed) stage.add_max_term(ocp::disc_hinge(0, 1, Eigen::Vector2d(0.1, 0.2), 1.0, 3.0));
      return ocp::Problem(T, Eigen::VectorXd::Zero(n),
                          std::make_unique<test::TestLinear>(Eigen::MatrixXd::Identity(n, n),
                                                             Eigen::MatrixXd::Ones(n, m),
                                                             Eigen::VectorXd::Zero(n)),
                          std::move(stage), std::move(terminal));
    };
    const ocp::Problem fast_problem = build(false), general_problem = build(true);
    ocp::DualWeights duals(fast_problem);
    std::uniform_real_distribution<double> U(-2.0, 2.0);
    for (double eta : {1.0, 1e-8}) {
      for (int trial = 0; trial < 10; ++trial) {
        for (Eigen::Index i = 0; i < duals.flat().size(); ++i) duals.flat()[i] = U(rng);
        SmoothedObjective fast(fast_problem, duals, eta), general(general_problem, duals, eta);
        for (int t : {0, 2, T}) {
          const int mt = t < T ? m : 0;
          const Eigen::VectorXd x = random_matrix(rng, n, 1);
          Eigen::VectorXd u = random_matrix(rng, mt, 1);
          if (trial == 0) u.setZero();  // every |u_i| at its kink
          for (bool hessians : {true, false}) {
            Eigen::VectorXd ax(n), au(mt), bx(n), bu(mt);
            Eigen::MatrixXd axx(n, n), aux(mt, n), auu(mt, mt), bxx(n, n), bux(mt, n), buu(mt, mt);
            const double a = hessians ? fast.derivatives(t, x, u, ax, au, axx, aux, auu)
                                      : fast.gradient(t, x, u, ax, au, axx, aux, auu);
            const double b = hessians ? general.derivatives(t, x, u, bx, bu, bxx, bux, buu)
                                      : general.gradient(t, x, u, bx, bu, bxx, bux, buu);
            const std::string where = std::string(mixed ? "mixed" : "L1") + " eta " +
                                      std::to_string(eta) + " t " + std::to_string(t);
            EXPECT_NEAR(a, b, 1e-13 * std::max(1.0, std::abs(b))) << where;
            EXPECT_LE(rel(ax, bx), 1e-13) << where;
            EXPECT_LE(rel(au, bu), 1e-13) << where;
            if (hessians) {
              EXPECT_LE(rel(axx, bxx), 1e-13) << where;
              EXPECT_LE(rel(aux, bux), 1e-13) << where;
              EXPECT_LE(rel(auu, buu), 1e-13) << where;
            }
            EXPECT_NEAR(fast.value(t, x, u), a, 1e-13 * std::max(1.0, std::abs(a))) << where;
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace tron::solvers
