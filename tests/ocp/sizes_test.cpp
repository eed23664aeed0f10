// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// One set of derivative and rollout checks over several fixed sizes, including the edge cases
// n = 1, m = 1 and T = 1.
#include <gtest/gtest.h>

#include <cmath>

#include "tron/ocp/autodiff.hpp"
#include "tron/ocp/integrators.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/ocp/quadratic_cost.hpp"
#include "tron/testing/derivative_check.hpp"

namespace tron::ocp {
namespace {

template <int Nx_, int Nu_>
struct Sizes {
  static constexpr int Nx = Nx_;
  static constexpr int Nu = Nu_;
};

// A nonlinear ODE defined for any sizes; every state couples to another and to a control.
template <int Nx, int Nu>
struct GenericOde {
  template <class S>
  void operator()(const Eigen::Matrix<S, Nx, 1>& x,
                  const Eigen::Matrix<S, Nu, 1>& u,
                  Eigen::Matrix<S, Nx, 1>& xdot) const {
    using std::sin;
    for (int i = 0; i < Nx; ++i) {
      xdot[i] = sin(x[(i + 1) % Nx]) * u[i % Nu] - 0.1 * x[i] * x[i] + 0.5 * u[(i + 1) % Nu];
    }
  }
};

template <int Nx, int Nu>
struct GenericCost {
  template <class S>
  S operator()(int t, const Eigen::Matrix<S, Nx, 1>& x, const Eigen::Matrix<S, Nu, 1>& u) const {
    using std::exp;
    S total(0.01 * t);
    for (int i = 0; i < Nx; ++i) total += exp(0.3 * x[i] * u[i % Nu]) + x[i] * x[(i + 1) % Nx];
    for (int i = 0; i < Nu; ++i) total += u[i] * u[i] * u[(i + 1) % Nu];
    return total;
  }
};

template <int Nx, int Nu>
struct GenericPieces {
  template <class S>
  void operator()(const Eigen::Matrix<S, Nx, 1>& x,
                  const Eigen::Matrix<S, Nu, 1>& u,
                  Eigen::Matrix<S, 2, 1>& g) const {
    using std::cos;
    g[0] = x.squaredNorm() * u[0];
    g[1] = cos(x[0] - u[Nu - 1]) + x.sum();
  }
};

template <class T>
class FixedSizes : public ::testing::Test {};

using AllSizes = ::testing::Types<Sizes<1, 1>, Sizes<2, 1>, Sizes<3, 2>, Sizes<6, 3>>;
TYPED_TEST_SUITE(FixedSizes, AllSizes);

Eigen::VectorXd random_vector(int n, unsigned seed) {
  std::srand(seed);
  return Eigen::VectorXd::Random(n);
}

TYPED_TEST(FixedSizes, DynamicsJacobiansThroughEveryIntegrator) {
  constexpr int Nx = TypeParam::Nx, Nu = TypeParam::Nu;
  for (Integrator integrator : {Integrator::kEuler, Integrator::kRk3, Integrator::kRk4}) {
    const auto dynamics = make_continuous_dynamics<Nx, Nu>(GenericOde<Nx, Nu>(), 0.1, integrator);
    for (unsigned seed = 1; seed <= 5; ++seed) {
      const Eigen::VectorXd x = random_vector(Nx, seed), u = random_vector(Nu, 10 + seed);
      Eigen::VectorXd next(Nx);
      Eigen::MatrixXd fx(Nx, Nx), fu(Nx, Nu);
      dynamics->linearize(0, x, u, next, fx, fu);
      auto in_x = [&](const Eigen::VectorXd& y) {
        Eigen::VectorXd out(Nx);
        dynamics->step(0, y, u, out);
        return out;
      };
      auto in_u = [&](const Eigen::VectorXd& v) {
        Eigen::VectorXd out(Nx);
        dynamics->step(0, x, v, out);
        return out;
      };
      const auto rx = testing::check_jacobian(in_x, fx, x, "fx");
      const auto ru = testing::check_jacobian(in_u, fu, u, "fu");
      EXPECT_TRUE(rx.ok) << to_string(integrator) << ": " << rx.log;
      EXPECT_TRUE(ru.ok) << to_string(integrator) << ": " << ru.log;
    }
  }
}

TYPED_TEST(FixedSizes, CostGradientAndHessian) {
  constexpr int Nx = TypeParam::Nx, Nu = TypeParam::Nu, N = Nx + Nu;
  const AutoDiffSmoothCost<GenericCost<Nx, Nu>, Nx, Nu> cost;
  auto derivatives = [&](const Eigen::VectorXd& z, Eigen::VectorXd* g, Eigen::MatrixXd* H) {
    Eigen::VectorXd lx = Eigen::VectorXd::Zero(Nx), lu = Eigen::VectorXd::Zero(Nu);
    Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(Nx, Nx), lux = Eigen::MatrixXd::Zero(Nu, Nx);
    Eigen::MatrixXd luu = Eigen::MatrixXd::Zero(Nu, Nu);
    const double f = cost.add_derivatives(2, z.head(Nx), z.tail(Nu), lx, lu, lxx, lux, luu);
    g->resize(N);
    *g << lx, lu;
    if (H) {
      H->resize(N, N);
      *H << lxx, lux.transpose(), lux, luu;
    }
    return f;
  };
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Eigen::VectorXd z = random_vector(N, seed);
    Eigen::VectorXd g;
    Eigen::MatrixXd H;
    const double f = derivatives(z, &g, &H);
    auto value = [&](const Eigen::VectorXd& y) { return cost.value(2, y.head(Nx), y.tail(Nu)); };
    auto gradient = [&](const Eigen::VectorXd& y) {
      Eigen::VectorXd gy;
      derivatives(y, &gy, nullptr);
      return gy;
    };
    EXPECT_NEAR(f, value(z), 1e-13 * (1.0 + std::abs(f)));
    const auto rg = testing::check_gradient(value, g, z);
    const auto rh = testing::check_hessian_from_gradient(gradient, H, z);
    EXPECT_TRUE(rg.ok) << rg.log;
    EXPECT_TRUE(rh.ok) << rh.log;
  }
}

TYPED_TEST(FixedSizes, PieceJacobiansAndWeightedHessians) {
  constexpr int Nx = TypeParam::Nx, Nu = TypeParam::Nu, N = Nx + Nu;
  const AutoDiffMaxTerm<GenericPieces<Nx, Nu>, Nx, Nu, 2> term;
  const Eigen::Vector2d w(0.35, 0.65);
  auto weighted_gradient = [&](const Eigen::VectorXd& z) {
    Eigen::VectorXd g(2);
    Eigen::MatrixXd gx(Nx, 2), gu(Nu, 2);
    term.jacobians(0, z.head(Nx), z.tail(Nu), g, gx, gu);
    Eigen::VectorXd out(N);
    out << gx * w, gu * w;
    return out;
  };
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Eigen::VectorXd z = random_vector(N, seed);
    Eigen::VectorXd g(2);
    Eigen::MatrixXd gx(Nx, 2), gu(Nu, 2);
    term.jacobians(0, z.head(Nx), z.tail(Nu), g, gx, gu);
    auto pieces = [&](const Eigen::VectorXd& y) {
      Eigen::VectorXd out(2);
      term.values(0, y.head(Nx), y.tail(Nu), out);
      return out;
    };
    Eigen::MatrixXd J(2, N);
    J << gx.transpose(), gu.transpose();
    const auto rj = testing::check_jacobian(pieces, J, z);
    EXPECT_TRUE(rj.ok) << rj.log;
    Eigen::MatrixXd lxx = Eigen::MatrixXd::Zero(Nx, Nx), lux = Eigen::MatrixXd::Zero(Nu, Nx);
    Eigen::MatrixXd luu = Eigen::MatrixXd::Zero(Nu, Nu);
    term.add_weighted_hessians(0, z.head(Nx), z.tail(Nu), w, lxx, lux, luu);
    Eigen::MatrixXd H(N, N);
    H << lxx, lux.transpose(), lux, luu;
    const auto rh = testing::check_hessian_from_gradient(weighted_gradient, H, z);
    EXPECT_TRUE(rh.ok) << rh.log;
  }
}

TYPED_TEST(FixedSizes, RolloutAndObjectiveForShortHorizons) {
  constexpr int Nx = TypeParam::Nx, Nu = TypeParam::Nu;
  const GenericOde<Nx, Nu> ode;
  const GenericCost<Nx, Nu> stage_functor;
  for (int horizon : {1, 2, 5}) {
    Cost stage;
    stage.set_smooth(make_autodiff_cost<Nx, Nu>(stage_functor));
    stage.add_max_terms(l1_controls(Eigen::VectorXd::Constant(Nu, 0.5)));
    Cost terminal;
    terminal.set_smooth(std::make_unique<QuadraticCost>(2.0 * Eigen::MatrixXd::Identity(Nx, Nx)));
    terminal.add_max_term(abs_state(Nx - 1, 3.0));
    const Eigen::VectorXd x0 = random_vector(Nx, 3);
    const Problem problem(horizon, x0, make_continuous_dynamics<Nx, Nu>(ode, 0.2, Integrator::kEuler),
                          stage, terminal);
    const Eigen::MatrixXd u = Eigen::MatrixXd::Random(Nu, horizon);
    Eigen::MatrixXd x;
    ASSERT_TRUE(problem.rollout(u, x));
    // Independent truth: explicit Euler on the functor and the cost written out.
    Eigen::Matrix<double, Nx, 1> state = x0;
    double expected = 0.0;
    for (int t = 0; t < horizon; ++t) {
      const Eigen::Matrix<double, Nu, 1> ut = u.col(t);
      expected += stage_functor(t, state, ut) + 0.5 * ut.cwiseAbs().sum();
      Eigen::Matrix<double, Nx, 1> xdot;
      ode(state, ut, xdot);
      state += 0.2 * xdot;
      EXPECT_NEAR((x.col(t + 1) - state).norm(), 0.0, 1e-14);
    }
    expected += 2.0 * state.squaredNorm() + 3.0 * std::abs(state[Nx - 1]);
    EXPECT_NEAR(problem.objective(u), expected, 1e-12 * (1.0 + std::abs(expected)));
    EXPECT_NEAR(problem.objective(x, u), expected, 1e-12 * (1.0 + std::abs(expected)));
  }
}

}  // namespace
}  // namespace tron::ocp
