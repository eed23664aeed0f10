// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The satellite rendezvous task of the paper (EXPERIMENTS.md section 4), built here for the
// solver tests and benchmarks: Clohessy-Wiltshire dynamics with p2 radial, discretised exactly
// for the linear ODE by one RK4 step applied to the basis vectors (zero-order-hold controls),
// T = 100, dt = 6000/99, cost sum_t [1/2 u'u + 100 |u|_1] + 1/2 x_T'(100 I) x_T.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <memory>

#include "tron/ocp/linear_dynamics.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/ocp/quadratic_cost.hpp"

namespace tron::solvers::test {

/// Continuous CW model xdot = Ac x + Bc u.
inline void satellite_continuous(Eigen::MatrixXd* Ac, Eigen::MatrixXd* Bc) {
  const double mean_motion = std::sqrt(3.99e14 / std::pow(7.231e6, 3));
  const double mass = 4.6;
  Ac->setZero(6, 6);
  Bc->setZero(6, 3);
  (*Ac)(0, 3) = (*Ac)(1, 4) = (*Ac)(2, 5) = 1.0;
  (*Ac)(3, 4) = 2.0 * mean_motion;                      // v1' = 2n v2 + u1/m
  (*Ac)(4, 3) = -2.0 * mean_motion;                     // v2' = -2n v1 + 3n^2 p2 + u2/m
  (*Ac)(4, 1) = 3.0 * mean_motion * mean_motion;
  (*Ac)(5, 2) = -mean_motion * mean_motion;             // v3' = -n^2 p3 + u3/m
  (*Bc)(3, 0) = (*Bc)(4, 1) = (*Bc)(5, 2) = 1.0 / mass;
}

/// One classical RK4 step of xdot = Ac x + Bc u (u held), applied to basis vectors.
inline void satellite_discrete(double dt, Eigen::MatrixXd* A, Eigen::MatrixXd* B) {
  Eigen::MatrixXd Ac, Bc;
  satellite_continuous(&Ac, &Bc);
  auto rk4 = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
    auto f = [&](const Eigen::VectorXd& s) -> Eigen::VectorXd { return Ac * s + Bc * u; };
    const Eigen::VectorXd k1 = f(x);
    const Eigen::VectorXd k2 = f(x + 0.5 * dt * k1);
    const Eigen::VectorXd k3 = f(x + 0.5 * dt * k2);
    const Eigen::VectorXd k4 = f(x + dt * k3);
    return Eigen::VectorXd(x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
  };
  A->resize(6, 6);
  B->resize(6, 3);
  for (int i = 0; i < 6; ++i) A->col(i) = rk4(Eigen::VectorXd::Unit(6, i), Eigen::VectorXd::Zero(3));
  for (int j = 0; j < 3; ++j) B->col(j) = rk4(Eigen::VectorXd::Zero(6), Eigen::VectorXd::Unit(3, j));
}

inline Eigen::VectorXd satellite_x0() {
  Eigen::VectorXd x0(6);
  x0 << -0.9784410296423234, -0.20647857489084415, -0.004444054850698648, -0.960228995455973,
      0.2781013279142361, -0.02489834729357783;
  return x0;
}

inline ocp::Problem satellite_problem() {
  const int T = 100;
  Eigen::MatrixXd A, B;
  satellite_discrete(6000.0 / 99.0, &A, &B);
  ocp::Cost stage, terminal;
  auto stage_quadratic = std::make_unique<ocp::QuadraticCost>(Eigen::MatrixXd::Zero(6, 6),
                                                              Eigen::MatrixXd::Identity(3, 3));
  stage_quadratic->set_scale(0.5);
  stage.set_smooth(std::move(stage_quadratic));
  stage.add_max_terms(ocp::l1_controls(Eigen::VectorXd::Constant(3, 100.0)));
  auto terminal_quadratic =
      std::make_unique<ocp::QuadraticCost>(100.0 * Eigen::MatrixXd::Identity(6, 6));
  terminal_quadratic->set_scale(0.5);
  terminal.set_smooth(std::move(terminal_quadratic));
  return ocp::Problem(T, satellite_x0(), std::make_unique<ocp::LinearDynamics>(A, B),
                      std::move(stage), std::move(terminal));
}

}  // namespace tron::solvers::test

#include "test_models.hpp"

namespace tron::solvers::test {

/// The same satellite task as ConvexData (test-local cost classes), for condensing it
/// independently: 1/2 z'Hz with H = blkdiag(0, I) per stage, terminal 1/2 x'(100 I)x.
inline ConvexData satellite_data() {
  ConvexData d;
  d.T = 100;
  d.n = 6;
  d.m = 3;
  satellite_discrete(6000.0 / 99.0, &d.A, &d.B);
  d.c = Eigen::VectorXd::Zero(6);
  d.x0 = satellite_x0();
  d.H = Eigen::MatrixXd::Zero(9, 9);
  d.H.bottomRightCorner(3, 3).setIdentity();
  d.h = Eigen::VectorXd::Zero(9);
  d.HT = 100.0 * Eigen::MatrixXd::Identity(6, 6);
  d.hT = Eigen::VectorXd::Zero(6);
  for (int i = 0; i < 3; ++i) d.stage_terms.push_back(*abs_control(6, 3, i, 100.0));
  return d;
}

}  // namespace tron::solvers::test
