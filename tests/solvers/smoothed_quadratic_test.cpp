// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The smoothed objective with a QuadraticCost smooth part (QuadraticCost::write_derivatives,
// tested itself in tests/ocp/quadratic_cost_write_test.cpp) against the same cost behind an
// opaque SmoothCost (the general path: zeroed blocks and add_derivatives), with L1 and hinge
// terms.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <string>

#include "ocp/random_quadratic.hpp"
#include "solvers/test_models.hpp"
#include "tron/ocp/dual_weights.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/quadratic_cost.hpp"
#include "tron/solvers/smoothed_objective.hpp"

namespace tron::solvers {
namespace {

using tron::test::gaussian_matrix;
using tron::test::random_weight;
using tron::test::relative_difference;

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
TEST(SmoothedObjectiveQuadratic, MatchesTheGeneralPath) {
  const int n = 4, m = 3, T = 4;
  std::mt19937 rng(4);
  for (bool mixed : {false, true}) {
    auto build = [&](bool opaque) {
      std::mt19937 r(9);  // the same costs for both
      auto stage_cost =
          std::make_unique<ocp::QuadraticCost>(random_weight(r, n, 2), random_weight(r, m, 1));
      stage_cost->set_cross(0.1 * gaussian_matrix(r, m, n));
      stage_cost->set_state_reference(gaussian_matrix(r, n, T + 1));
      stage_cost->set_scale(0.5);
      auto terminal_cost = std::make_unique<ocp::QuadraticCost>(random_weight(r, n, 1));
      terminal_cost->set_state_reference(gaussian_matrix(r, n, 1));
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
          const Eigen::VectorXd x = gaussian_matrix(rng, n, 1);
          Eigen::VectorXd u = gaussian_matrix(rng, mt, 1);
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
            EXPECT_LE(relative_difference(ax, bx), 1e-13) << where;
            EXPECT_LE(relative_difference(au, bu), 1e-13) << where;
            if (hessians) {
              EXPECT_LE(relative_difference(axx, bxx), 1e-13) << where;
              EXPECT_LE(relative_difference(aux, bux), 1e-13) << where;
              EXPECT_LE(relative_difference(auu, buu), 1e-13) << where;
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
