// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Integrators: exact Jacobians through each rule, local errors against the exact discretisation
// of a linear ODE, and global orders of accuracy on a known nonlinear solution.
#include "tron/ocp/integrators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "models.hpp"
#include "tron/ocp/linear_dynamics.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/testing/derivative_check.hpp"

namespace tron::ocp {
namespace {

constexpr Integrator kAll[] = {Integrator::kEuler, Integrator::kRk3, Integrator::kRk4};

void expect_jacobians(const Dynamics& dynamics,
                      const Eigen::VectorXd& x,
                      const Eigen::VectorXd& u,
                      const std::string& name) {
  const int n = dynamics.state_dim(), m = dynamics.control_dim();
  Eigen::VectorXd next(n);
  Eigen::MatrixXd fx(n, n), fu(n, m);
  dynamics.linearize(0, x, u, next, fx, fu);
  auto in_x = [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd out(n);
    dynamics.step(0, y, u, out);
    return out;
  };
  auto in_u = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd out(n);
    dynamics.step(0, x, v, out);
    return out;
  };
  const auto rx = testing::check_jacobian(in_x, fx, x, name + " fx");
  const auto ru = testing::check_jacobian(in_u, fu, u, name + " fu");
  EXPECT_TRUE(rx.ok) << rx.log;
  EXPECT_TRUE(ru.ok) << ru.log;
}

TEST(Integrators, JacobiansMatchCentralDifferences) {
  for (Integrator integrator : kAll) {
    const auto unicycle = make_continuous_dynamics<3, 2>(test_models::UnicycleOde(), 0.2, integrator);
    const auto pendulum = make_continuous_dynamics<2, 1>(test_models::PendulumOde(), 0.05, integrator);
    for (unsigned seed = 1; seed <= 15; ++seed) {
      std::srand(seed);
      const Eigen::VectorXd x3 = 2.0 * Eigen::VectorXd::Random(3);
      const Eigen::VectorXd u2 = Eigen::VectorXd::Random(2);
      const Eigen::VectorXd x2 = 2.0 * Eigen::VectorXd::Random(2);
      const Eigen::VectorXd u1 = Eigen::VectorXd::Random(1);
      expect_jacobians(*unicycle, x3, u2, std::string("unicycle ") + to_string(integrator));
      expect_jacobians(*pendulum, x2, u1, std::string("pendulum ") + to_string(integrator));
    }
  }
}

TEST(Integrators, EulerIsOneExplicitStep) {
  const auto pendulum = make_continuous_dynamics<2, 1>(test_models::PendulumOde(), 0.1,
                                                       Integrator::kEuler);
  const Eigen::Vector2d x(0.5, -1.0);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.25);
  Eigen::VectorXd next(2);
  pendulum->step(0, x, u, next);
  EXPECT_NEAR(next[0], 0.5 + 0.1 * -1.0, 1e-15);
  EXPECT_NEAR(next[1], -1.0 + 0.1 * (-9.81 * std::sin(0.5) + 0.3 + 0.25), 1e-15);
}

// xdot = A x + B u with A a damped oscillator and a coupling: the exact step with u held is
// exp(M dt) applied to (x, u) with M = [[A, B], [0, 0]]; exp by a long Taylor series.
struct LinearOde {
  Eigen::Matrix3d A;
  Eigen::Matrix<double, 3, 2> B;
  LinearOde() {
    A << 0.0, 1.0, 0.0, -4.0, -0.4, 0.5, 0.2, 0.0, -1.0;
    B << 0.0, 0.0, 1.0, 0.0, 0.0, 2.0;
  }
  template <class S>
  void operator()(const Eigen::Matrix<S, 3, 1>& x,
                  const Eigen::Matrix<S, 2, 1>& u,
                  Eigen::Matrix<S, 3, 1>& xdot) const {
    for (int i = 0; i < 3; ++i) {
      xdot[i] = S(0.0);
      for (int j = 0; j < 3; ++j) xdot[i] += A(i, j) * x[j];
      for (int j = 0; j < 2; ++j) xdot[i] += B(i, j) * u[j];
    }
  }
  Eigen::Vector3d exact_step(const Eigen::Vector3d& x, const Eigen::Vector2d& u, double dt) const {
    Eigen::Matrix<double, 5, 5> M = Eigen::Matrix<double, 5, 5>::Zero();
    M.topLeftCorner<3, 3>() = A * dt;
    M.topRightCorner<3, 2>() = B * dt;
    Eigen::Matrix<double, 5, 5> term = Eigen::Matrix<double, 5, 5>::Identity();
    Eigen::Matrix<double, 5, 5> sum = term;
    for (int k = 1; k < 40; ++k) {
      term = (term * M / k).eval();
      sum += term;
    }
    Eigen::Matrix<double, 5, 1> z;
    z << x, u;
    return (sum * z).head<3>();
  }
};

TEST(Integrators, LocalErrorOnALinearOdeHasTheRightOrder) {
  const LinearOde ode;
  const Eigen::Vector3d x(1.0, -0.5, 0.3);
  const Eigen::Vector2d u(0.7, -0.2);
  // Local error C dt^(p+1): halving dt divides it by 2^(p+1).
  const struct {
    Integrator integrator;
    int order;
  } cases[] = {{Integrator::kEuler, 1}, {Integrator::kRk3, 3}, {Integrator::kRk4, 4}};
  for (const auto& c : cases) {
    double previous = 0.0;
    for (double dt : {0.1, 0.05, 0.025}) {
      const auto dynamics = make_continuous_dynamics<3, 2>(ode, dt, c.integrator);
      Eigen::VectorXd next(3);
      dynamics->step(0, x, u, next);
      const double error = (next - ode.exact_step(x, u, dt)).norm();
      if (previous > 0.0) {
        const double ratio = previous / error;
        const double expected = std::pow(2.0, c.order + 1);
        EXPECT_GT(ratio, 0.75 * expected) << to_string(c.integrator) << " dt " << dt;
        EXPECT_LT(ratio, 1.33 * expected) << to_string(c.integrator) << " dt " << dt;
      }
      previous = error;
    }
  }
  // And RK4's local error is below a few dt^5 in absolute terms.
  const double dt = 0.01;
  const auto rk4 = make_continuous_dynamics<3, 2>(ode, dt, Integrator::kRk4);
  Eigen::VectorXd next(3);
  rk4->step(0, x, u, next);
  EXPECT_LT((next - ode.exact_step(x, u, dt)).norm(), 10.0 * std::pow(dt, 5));
}

TEST(Integrators, RungeKuttaOfALinearOdeIsExactlyLinear) {
  const LinearOde ode;
  const auto rk4 = make_continuous_dynamics<3, 2>(ode, 0.1, Integrator::kRk4);
  const LinearDynamics linear = linearization(*rk4, Eigen::Vector3d(0.3, 0.2, 0.1),
                                              Eigen::Vector2d(-1.0, 1.0));
  EXPECT_TRUE(linear.is_linear());
  EXPECT_NEAR(linear.c().norm(), 0.0, 1e-14);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    std::srand(seed);
    const Eigen::VectorXd x = Eigen::VectorXd::Random(3), u = Eigen::VectorXd::Random(2);
    Eigen::VectorXd a(3), b(3);
    rk4->step(0, x, u, a);
    linear.step(0, x, u, b);
    EXPECT_NEAR((a - b).norm(), 0.0, 1e-14);
  }
  EXPECT_THROW(linearization(*rk4, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()),
               std::invalid_argument);
}

// A coupled nonlinear ODE with a closed-form solution for constant u: the logistic equation
// x' = u x (1 - x), and y' = x y, so that y = y0 (1 - x0 + x0 exp(u t))^(1/u).
// (The unicycle is no good here: with constant controls its RK stages reduce to quadrature,
// where Kutta's rule is Simpson's and shows order 4.)
struct LogisticOde {
  template <class S>
  void operator()(const Eigen::Matrix<S, 2, 1>& z,
                  const Eigen::Matrix<S, 1, 1>& u,
                  Eigen::Matrix<S, 2, 1>& zdot) const {
    zdot[0] = u[0] * z[0] * (S(1.0) - z[0]);
    zdot[1] = z[0] * z[1];
  }
};

Eigen::Vector2d logistic_exact(const Eigen::Vector2d& z0, double u, double time) {
  const double growth = std::exp(u * time);
  const double denominator = 1.0 - z0[0] + z0[0] * growth;
  return Eigen::Vector2d(z0[0] * growth / denominator, z0[1] * std::pow(denominator, 1.0 / u));
}

TEST(Integrators, GlobalOrderOfAccuracyOnAKnownSolution) {
  const Eigen::Vector2d z0(0.2, 1.0);
  const double u = 1.5, final_time = 2.0;
  const Eigen::Vector2d exact = logistic_exact(z0, u, final_time);
  const struct {
    Integrator integrator;
    int order;
  } cases[] = {{Integrator::kEuler, 1}, {Integrator::kRk3, 3}, {Integrator::kRk4, 4}};
  for (const auto& c : cases) {
    double previous = 0.0;
    for (int steps : {40, 80, 160}) {
      const Problem problem(steps, z0,
                            make_continuous_dynamics<2, 1>(LogisticOde(), final_time / steps,
                                                           c.integrator),
                            Cost(), Cost());
      Eigen::MatrixXd controls = Eigen::MatrixXd::Constant(1, steps, u), z;
      ASSERT_TRUE(problem.rollout(controls, z));
      const double error = (z.col(steps) - exact).norm();
      if (previous > 0.0) {
        const double observed_order = std::log2(previous / error);
        EXPECT_NEAR(observed_order, c.order, 0.2) << to_string(c.integrator) << " " << steps;
      }
      previous = error;
    }
  }
}

TEST(Integrators, RejectBadSteps) {
  EXPECT_THROW((make_continuous_dynamics<3, 2>(test_models::UnicycleOde(), 0.0)),
               std::invalid_argument);
  EXPECT_THROW((make_continuous_dynamics<3, 2>(test_models::UnicycleOde(), -0.1)),
               std::invalid_argument);
  EXPECT_THROW((make_continuous_dynamics<3, 2>(test_models::UnicycleOde(), std::nan(""))),
               std::invalid_argument);
  EXPECT_STREQ(to_string(Integrator::kRk3), "rk3");
  const Discretization<test_models::UnicycleOde, 3, 2> d(test_models::UnicycleOde(), 0.5,
                                                         Integrator::kRk3);
  EXPECT_EQ(d.dt(), 0.5);
  EXPECT_EQ(d.integrator(), Integrator::kRk3);
}

}  // namespace
}  // namespace tron::ocp
