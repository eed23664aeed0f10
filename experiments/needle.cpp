// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The steerable-needle problem built from the public API: exact SE(3) steps with autodiff
// Jacobians, a quadratic control cost plus a box barrier, and the L1 spin-rate term.
#include "experiments/needle.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "tron/ocp/autodiff.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/quadratic_cost.hpp"

namespace tron::experiments {
namespace {

const Eigen::Vector3d kNominalControl(0.9, 0.0, 1.0);
const Eigen::Vector3d kControlWeight(1.5, 0.5, 1.0);  // R = diag(...)
constexpr double kBox = 3.0;                          // the barrier keeps |p_i| < 3

// 1/2 (u - ubar)'R(u - ubar) + [t > 0] sum_i exp(-(p_i + 3)) + exp(-(3 - p_i)).
class NeedleStageCost final : public ocp::SmoothCost {
 public:
  double value(int t,
               const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& u) const override {
    double f = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double du = u(i) - kNominalControl(i);
      f += 0.5 * kControlWeight(i) * du * du;
    }
    if (t > 0) {
      for (int i = 0; i < 3; ++i) f += std::exp(-(x(i) + kBox)) + std::exp(-(kBox - x(i)));
    }
    return f;
  }

  double add_derivatives(int t,
                         const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& u,
                         Eigen::Ref<Eigen::VectorXd> lx,
                         Eigen::Ref<Eigen::VectorXd> lu,
                         Eigen::Ref<Eigen::MatrixXd> lxx,
                         Eigen::Ref<Eigen::MatrixXd>,
                         Eigen::Ref<Eigen::MatrixXd> luu) const override {
    double f = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double du = u(i) - kNominalControl(i);
      f += 0.5 * kControlWeight(i) * du * du;
      lu(i) += kControlWeight(i) * du;
      luu(i, i) += kControlWeight(i);
    }
    if (t > 0) {
      for (int i = 0; i < 3; ++i) {
        const double lower = std::exp(-(x(i) + kBox));
        const double upper = std::exp(-(kBox - x(i)));
        f += lower + upper;
        lx(i) += upper - lower;
        lxx(i, i) += upper + lower;
      }
    }
    return f;
  }

  std::unique_ptr<ocp::SmoothCost> clone() const override {
    return std::make_unique<NeedleStageCost>(*this);
  }
};

}  // namespace

ocp::Problem NeedleTask::problem() const {
  Eigen::VectorXd x0(6);
  x0 << 0.0, 0.0, -2.8, 0.0, 0.0, 0.0;
  Eigen::VectorXd goal(6);
  goal << -1.5, -1.5, 2.8, 0.0, 0.0, 0.0;

  ocp::Cost stage;
  stage.set_smooth(std::make_unique<NeedleStageCost>());
  stage.add_max_term(ocp::abs_control(1, spin_weight));

  auto terminal_quadratic =
      std::make_unique<ocp::QuadraticCost>(100.0 * Eigen::MatrixXd::Identity(6, 6));
  terminal_quadratic->set_state_reference(goal).set_scale(0.5);
  ocp::Cost terminal;
  terminal.set_smooth(std::move(terminal_quadratic));

  return ocp::Problem(horizon, x0, ocp::make_autodiff_dynamics<6, 3>(NeedleModel{dt}),
                      std::move(stage), std::move(terminal));
}

ocp::ControlTrajectory NeedleTask::initial_controls() const {
  ocp::ControlTrajectory u(3, horizon);
  u.row(0).setConstant(0.45);
  u.row(1).setZero();
  u.row(2).setZero();
  return u;
}

solvers::TronIlqrOptions NeedleTask::tron_options() const {
  solvers::TronIlqrOptions options;
  options.max_iterations = iterations;
  options.eta_initial = tron_eta;
  options.eta_decrease = tron_eta_decrease;
  options.eta_min = std::min(tron_eta_min, tron_eta);
  options.initial_theta = Eigen::Vector2d(0.55, 0.45);
  options.stationarity_tolerance = tron_stationarity_tolerance;
  options.max_inner_iterations = tron_max_inner_iterations;
  return options;
}

solvers::TronIlqrOptions NeedleTask::paper_tron_options() const {
  solvers::TronIlqrOptions options = tron_options();
  options.eta_initial = options.eta_min = tron_paper_eta;
  options.eta_decrease = 1.0;
  return options;
}

solvers::IlqrOptions NeedleTask::ilqr_options() const {
  solvers::IlqrOptions options;
  options.max_iterations = iterations;
  return options;
}

solvers::AdmmOptions NeedleTask::admm_options() const {
  solvers::AdmmOptions options;
  options.max_iterations = iterations;
  options.rho = admm_rho;
  return options;
}

}  // namespace tron::experiments
