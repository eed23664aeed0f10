// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The satellite-rendezvous problem built from the public API: LinearDynamics from the RK4
// matrices of Clohessy-Wiltshire, QuadraticCost and L1 control terms.
#include "experiments/satellite.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "tron/ocp/linear_dynamics.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/quadratic_cost.hpp"

namespace tron::experiments {

Eigen::Matrix<double, 6, 6> ClohessyWiltshire::Ac() const {
  const double n = mean_motion;
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  A.topRightCorner<3, 3>().setIdentity();
  A(3, 4) = 2.0 * n;
  A(4, 3) = -2.0 * n;
  A(4, 1) = 3.0 * n * n;
  A(5, 2) = -n * n;
  return A;
}

Eigen::Matrix<double, 6, 3> ClohessyWiltshire::Bc() const {
  Eigen::Matrix<double, 6, 3> B = Eigen::Matrix<double, 6, 3>::Zero();
  B.bottomRows<3>().diagonal().setConstant(1.0 / mass);
  return B;
}

void ClohessyWiltshire::rk4(double h,
                            Eigen::Matrix<double, 6, 6>& A,
                            Eigen::Matrix<double, 6, 3>& B) const {
  const Eigen::Matrix<double, 6, 6> M = h * Ac();
  const Eigen::Matrix<double, 6, 6> I = Eigen::Matrix<double, 6, 6>::Identity();
  const Eigen::Matrix<double, 6, 6> M2 = M * M;
  const Eigen::Matrix<double, 6, 6> M3 = M2 * M;
  const Eigen::Matrix<double, 6, 6> M4 = M3 * M;
  A = I + M + M2 / 2.0 + M3 / 6.0 + M4 / 24.0;
  B = h * (I + M / 2.0 + M2 / 6.0 + M3 / 24.0) * Bc();
}

ClohessyWiltshire SatelliteTask::model() {
  return {std::sqrt(3.99e14 / std::pow(7.231e6, 3)), 4.6};
}

Eigen::Matrix<double, 6, 1> SatelliteTask::x0() {
  Eigen::Matrix<double, 6, 1> x;
  x << -0.9784410296423234, -0.20647857489084415, -0.004444054850698648, -0.960228995455973,
      0.2781013279142361, -0.02489834729357783;
  return x;
}

ocp::Problem SatelliteTask::problem() const {
  Eigen::Matrix<double, 6, 6> A;
  Eigen::Matrix<double, 6, 3> B;
  model().rk4(dt, A, B);

  auto effort = std::make_unique<ocp::QuadraticCost>(Eigen::MatrixXd::Zero(6, 6),
                                                     Eigen::MatrixXd::Identity(3, 3));
  effort->set_scale(0.5);
  ocp::Cost stage;
  stage.set_smooth(std::move(effort));
  stage.add_max_terms(ocp::l1_controls(Eigen::Vector3d::Constant(l1_weight)));

  auto arrival =
      std::make_unique<ocp::QuadraticCost>(terminal_weight * Eigen::MatrixXd::Identity(6, 6));
  arrival->set_scale(0.5);
  ocp::Cost terminal;
  terminal.set_smooth(std::move(arrival));

  return ocp::Problem(horizon, x0(), std::make_unique<ocp::LinearDynamics>(A, B),
                      std::move(stage), std::move(terminal));
}

ocp::ControlTrajectory SatelliteTask::initial_controls() const {
  return ocp::ControlTrajectory::Ones(3, horizon);
}

solvers::TronIlqrOptions SatelliteTask::tron_options() const {
  solvers::TronIlqrOptions options;
  options.max_iterations = iterations;
  options.schedule.eta_initial = tron_eta;
  options.schedule.eta_decrease = tron_eta_decrease;
  options.schedule.eta_min = std::min(tron_eta_min, tron_eta);
  options.initial_theta = Eigen::Vector2d(0.5, 0.5);
  options.schedule.inner_tolerance_initial = tron_inner_tolerance;
  options.schedule.inner_tolerance_decrease = tron_inner_tolerance_decrease;
  options.schedule.inner_tolerance_min = std::min(options.schedule.inner_tolerance_min, tron_inner_tolerance);
  options.gap_tolerance = tron_gap_tolerance;
  options.certify = true;
  return options;
}

solvers::TronIlqrOptions SatelliteTask::paper_tron_options() const {
  solvers::TronIlqrOptions options = tron_options();
  options.schedule.eta_initial = options.schedule.eta_min = tron_paper_eta;
  options.schedule.eta_decrease = 1.0;
  const solvers::TronIlqrOptions defaults;
  options.schedule.inner_tolerance_initial = defaults.schedule.inner_tolerance_initial;
  options.schedule.inner_tolerance_decrease = defaults.schedule.inner_tolerance_decrease;
  options.schedule.inner_tolerance_min = defaults.schedule.inner_tolerance_min;
  return options;
}

solvers::IlqrOptions SatelliteTask::ilqr_options() const {
  solvers::IlqrOptions options;
  options.max_iterations = iterations;
  return options;
}

solvers::AdmmOptions SatelliteTask::admm_options() const {
  solvers::AdmmOptions options;
  options.max_iterations = iterations;
  options.rho = admm_rho;
  return options;
}

}  // namespace tron::experiments
