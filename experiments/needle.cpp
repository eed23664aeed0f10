// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The steerable-needle problem built from the public API: exact SE(3) steps with analytic
// (or autodiff) Jacobians, a quadratic control cost plus a box barrier, and the L1 spin term.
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

// The coefficients of SO(3)'s exponential and its Jacobians at the angle th (given th^2):
// a = sin(th)/th, b = (1 - cos(th))/th^2, c = (th - sin(th))/th^3, with
//   exp([r]x) = I + a K + b K^2,  Jr(r) = I - b K + c K^2,  K = [r]x,
// and, for the step's own rotation, db/d(th^2) and dc/d(th^2). Series in th^2 below 1e-2
// (truncation error below 1e-17 there; the closed forms lose at most 1e-13 relative above).
struct RotationCoefficients {
  double a, b, c;
};

RotationCoefficients rotation_coefficients(double t2) {
  if (t2 < 1e-2) {
    return {1.0 - t2 * (1.0 / 6.0 - t2 * (1.0 / 120.0 - t2 * (1.0 / 5040.0 - t2 / 362880.0))),
            0.5 - t2 * (1.0 / 24.0 - t2 * (1.0 / 720.0 - t2 * (1.0 / 40320.0 - t2 / 3628800.0))),
            1.0 / 6.0 -
                t2 * (1.0 / 120.0 - t2 * (1.0 / 5040.0 - t2 * (1.0 / 362880.0 - t2 / 39916800.0)))};
  }
  const double th = std::sqrt(t2);
  const double s = std::sin(th);
  const double half = std::sin(0.5 * th);
  return {s / th, 2.0 * half * half / t2, (th - s) / (t2 * th)};
}

// db/d(th^2) = (a - 2b)/(2 th^2) and dc/d(th^2) = (b - 3c)/(2 th^2).
void coefficient_slopes(double t2, const RotationCoefficients& k, double& db, double& dc) {
  if (t2 < 1e-2) {
    db = -1.0 / 24.0 + t2 * (2.0 / 720.0 - t2 * (3.0 / 40320.0 - t2 * (4.0 / 3628800.0)));
    dc = -1.0 / 120.0 + t2 * (2.0 / 5040.0 - t2 * (3.0 / 362880.0 - t2 * (4.0 / 39916800.0)));
  } else {
    db = (k.a - 2.0 * k.b) / (2.0 * t2);
    dc = (k.b - 3.0 * k.c) / (2.0 * t2);
  }
}

Eigen::Vector3d cross3(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return detail::cross<double>(a, b);
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d K;
  K << 0.0, -v(2), v(1), v(2), 0.0, -v(0), -v(1), v(0), 0.0;
  return K;
}

// I + alpha K + beta K^2.
Eigen::Matrix3d polynomial(const Eigen::Matrix3d& K, const Eigen::Matrix3d& K2, double alpha,
                           double beta) {
  Eigen::Matrix3d M = alpha * K + beta * K2;
  M.diagonal().array() += 1.0;
  return M;
}

}  // namespace

void NeedleModel::linearize(const Eigen::Matrix<double, 6, 1>& x,
                            const Eigen::Vector3d& u,
                            Eigen::Matrix<double, 6, 1>& x_next,
                            Eigen::Matrix<double, 6, 6>& fx,
                            Eigen::Matrix<double, 6, 3>& fu) const {
  (*this)(x, u, x_next);
  const double v = u(0), w = u(1), k = u(2);

  // The current orientation R = exp([r]x) and its right Jacobian.
  const Eigen::Vector3d r = x.tail<3>();
  const RotationCoefficients cr = rotation_coefficients(r.squaredNorm());
  const Eigen::Matrix3d K = skew(r);
  const Eigen::Matrix3d K2 = K * K;
  const Eigen::Matrix3d R = polynomial(K, K2, cr.a, cr.b);
  const Eigen::Matrix3d jr = polynomial(K, K2, -cr.b, cr.c);

  // The step's rotation omega = w dt (angular (v k, 0, w) dt), translation l = (0, 0, v dt),
  // dp = V(omega) l = l + b omega x l + c omega x (omega x l).
  const Eigen::Vector3d omega(v * k * dt, 0.0, w * dt);
  const Eigen::Vector3d l(0.0, 0.0, v * dt);
  const double a2 = omega.squaredNorm();
  const RotationCoefficients co = rotation_coefficients(a2);
  double db, dc;
  coefficient_slopes(a2, co, db, dc);
  const Eigen::Vector3d wl = cross3(omega, l);
  const Eigen::Vector3d wwl = cross3(omega, wl);
  const Eigen::Vector3d dp = l + co.b * wl + co.c * wwl;

  // d omega / du and d l / du (columns v, w, k).
  Eigen::Matrix3d domega = Eigen::Matrix3d::Zero();
  domega(0, 0) = k * dt;
  domega(2, 1) = dt;
  domega(0, 2) = v * dt;
  Eigen::Matrix3d ddp;  // d(dp)/du
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d dw = domega.col(j);
    const Eigen::Vector3d dl(0.0, 0.0, j == 0 ? dt : 0.0);
    const Eigen::Vector3d dwl = cross3(dw, l) + cross3(omega, dl);
    const Eigen::Vector3d dwwl = cross3(dw, wl) + cross3(omega, dwl);
    const double da2 = 2.0 * omega.dot(dw);
    ddp.col(j) = dl + (db * da2) * wl + co.b * dwl + (dc * da2) * wwl + co.c * dwwl;
  }

  fx.setZero();
  fx.topLeftCorner<3, 3>().setIdentity();
  fx.block<3, 3>(0, 3).noalias() = -(R * skew(dp)) * jr;
  fu.topRows<3>().noalias() = R * ddp;

  // r' = log(exp([r]x) exp([omega]x)): dr' = Jr(r')^-1 (exp([omega]x)' Jr(r) dr + Jr(omega) domega).
  const Eigen::Matrix3d Ko = skew(omega);
  const Eigen::Matrix3d Ko2 = Ko * Ko;
  const Eigen::Matrix3d step_rotation = polynomial(Ko, Ko2, co.a, co.b);
  const Eigen::Matrix3d jr_omega = polynomial(Ko, Ko2, -co.b, co.c);
  const Eigen::Vector3d r_next = x_next.tail<3>();
  const RotationCoefficients cn = rotation_coefficients(r_next.squaredNorm());
  // Jr^-1 = I + K/2 + e K^2, e = 1/th^2 - (1 + cos th)/(2 th sin th) = (b - 2c)/(2a).
  const Eigen::Matrix3d Kn = skew(r_next);
  const Eigen::Matrix3d jr_inverse = polynomial(Kn, Kn * Kn, 0.5, (cn.b - 2.0 * cn.c) / (2.0 * cn.a));
  fx.bottomRightCorner<3, 3>().noalias() = jr_inverse * (step_rotation.transpose() * jr);
  fu.bottomRows<3>().noalias() = jr_inverse * (jr_omega * domega);
}

void NeedleDynamics::step(int,
                          const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>& u,
                          Eigen::Ref<Eigen::VectorXd> x_next) const {
  const Eigen::Matrix<double, 6, 1> xs = x;
  const Eigen::Vector3d us = u;
  Eigen::Matrix<double, 6, 1> next;
  model_(xs, us, next);
  x_next = next;
}

void NeedleDynamics::linearize(int,
                               const Eigen::Ref<const Eigen::VectorXd>& x,
                               const Eigen::Ref<const Eigen::VectorXd>& u,
                               Eigen::Ref<Eigen::VectorXd> x_next,
                               Eigen::Ref<Eigen::MatrixXd> fx,
                               Eigen::Ref<Eigen::MatrixXd> fu) const {
  const Eigen::Matrix<double, 6, 1> xs = x;
  const Eigen::Vector3d us = u;
  Eigen::Matrix<double, 6, 1> next;
  Eigen::Matrix<double, 6, 6> a;
  Eigen::Matrix<double, 6, 3> b;
  model_.linearize(xs, us, next, a, b);
  x_next = next;
  fx = a;
  fu = b;
}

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

  std::unique_ptr<ocp::Dynamics> dynamics;
  if (analytic_jacobians) {
    dynamics = std::make_unique<NeedleDynamics>(NeedleModel{dt});
  } else {
    dynamics = ocp::make_autodiff_dynamics<6, 3>(NeedleModel{dt});
  }
  return ocp::Problem(horizon, x0, std::move(dynamics), std::move(stage), std::move(terminal));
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
