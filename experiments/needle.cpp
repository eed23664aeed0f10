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
const double kExpMinusBox = std::exp(-kBox);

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
      for (int i = 0; i < 3; ++i) {
        const double e = std::exp(-x(i));
        f += kExpMinusBox * (e + 1.0 / e);
      }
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
        const double e = std::exp(-x(i));  // one exp: the two walls are e^-3 e^(-+p)
        const double lower = kExpMinusBox * e;
        const double upper = kExpMinusBox / e;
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
// Templated on the scalar (double, or a forward-mode dual for NeedleModel::add_second_order).
template <typename S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <typename S>
using Mat3 = Eigen::Matrix<S, 3, 3>;

template <typename S>
struct RotationCoefficients {
  S a, b, c;
};

template <typename S>
RotationCoefficients<S> rotation_coefficients(const S& t2) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (t2 < 1e-2) {
    return {S(1.0 - t2 * (1.0 / 6.0 - t2 * (1.0 / 120.0 - t2 * (1.0 / 5040.0 - t2 / 362880.0)))),
            S(0.5 - t2 * (1.0 / 24.0 - t2 * (1.0 / 720.0 - t2 * (1.0 / 40320.0 - t2 / 3628800.0)))),
            S(1.0 / 6.0 -
              t2 * (1.0 / 120.0 - t2 * (1.0 / 5040.0 - t2 * (1.0 / 362880.0 - t2 / 39916800.0))))};
  }
  const S th = sqrt(t2);
  const S sh = sin(0.5 * th), ch = cos(0.5 * th);  // one sincos
  const S s = 2.0 * sh * ch;
  return {S(s / th), S(2.0 * sh * sh / t2), S((th - s) / (t2 * th))};
}

// db/d(th^2) = (a - 2b)/(2 th^2) and dc/d(th^2) = (b - 3c)/(2 th^2).
template <typename S>
void coefficient_slopes(const S& t2, const RotationCoefficients<S>& k, S& db, S& dc) {
  if (t2 < 1e-2) {
    db = -1.0 / 24.0 + t2 * (2.0 / 720.0 - t2 * (3.0 / 40320.0 - t2 * (4.0 / 3628800.0)));
    dc = -1.0 / 120.0 + t2 * (2.0 / 5040.0 - t2 * (3.0 / 362880.0 - t2 * (4.0 / 39916800.0)));
  } else {
    db = (k.a - 2.0 * k.b) / (2.0 * t2);
    dc = (k.b - 3.0 * k.c) / (2.0 * t2);
  }
}

// I + alpha [r]x + beta [r]x^2, with [r]x^2 = r r' - |r|^2 I.
template <typename S>
Mat3<S> polynomial(const Vec3<S>& r, const S& r2, const S& alpha, const S& beta) {
  Mat3<S> M;
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) M(i, j) = beta * r(i) * r(j);
    M(j, j) += 1.0 - beta * r2;
  }
  M(0, 1) -= alpha * r(2);
  M(0, 2) += alpha * r(1);
  M(1, 0) += alpha * r(2);
  M(1, 2) -= alpha * r(0);
  M(2, 0) -= alpha * r(1);
  M(2, 1) += alpha * r(0);
  return M;
}

// The Jacobians of NeedleModel::linearize, written straight into the caller's storage (fixed
// or runtime-size: NeedleDynamics passes the solver's blocks, no copies).
// Above the series switch (th^2 >= 1e-2, where the step's half-angle terms are closed forms
// too) the coefficients come from the step's own sin(th/2) and cos(th/2):
// a = 2 sin(th/2) cos(th/2) / th, b = 2 sin(th/2)^2 / th^2, c = (1 - a) / th^2.
template <typename S>
RotationCoefficients<S> coefficients_from_half_angle(const S& t2, const S& sin_half_over_th,
                                                     const S& cos_half) {
  if (t2 < 1e-2) return rotation_coefficients(t2);
  const S a = 2.0 * sin_half_over_th * cos_half;
  return {a, S(2.0 * sin_half_over_th * sin_half_over_th), S((1.0 - a) / t2)};
}

template <typename S, class FX, class FU>
void needle_jacobians(double dt,
                      const Eigen::Matrix<S, 6, 1>& x,
                      const Vec3<S>& u,
                      const Vec3<S>& r_next,
                      const detail::NeedleStepParts<S>& parts,
                      FX& fx,
                      FU& fu) {
  using std::sqrt;
  const S v = u(0), w = u(1), k = u(2);

  // The current orientation R = exp([r]x) and its right Jacobian.
  const Vec3<S> r = x.template tail<3>();
  const S r2 = r.squaredNorm();
  const RotationCoefficients<S> cr = coefficients_from_half_angle(r2, parts.s_r, parts.qw);
  const Mat3<S> R = polynomial<S>(r, r2, cr.a, cr.b);
  const Mat3<S> jr = polynomial<S>(r, r2, S(-cr.b), cr.c);

  // The step: rotation omega = (o0, 0, o2) = (v k, 0, w) dt, translation l = (0, 0, L),
  // L = v dt, and dp = V(omega) l = l + b omega x l + c omega x (omega x l)
  //                              = (c o0 o2 L, -b o0 L, L (1 - c o0^2)).
  const S o0 = v * k * dt, o2 = w * dt, L = v * dt;
  const S a2 = o0 * o0 + o2 * o2;
  RotationCoefficients<S> co = coefficients_from_half_angle(a2, parts.s_w, parts.dw);
  co.b = parts.b;  // the step's own left-Jacobian coefficients (the same series and forms)
  co.c = parts.c;
  S db, dc;
  coefficient_slopes(a2, co, db, dc);
  const Vec3<S> dp(co.c * o0 * o2 * L, -co.b * o0 * L, L * (1.0 - co.c * o0 * o0));
  // d(dp)/d(o0, o2, L), b and c depending on a2 = o0^2 + o2^2.
  Mat3<S> d_dp;
  d_dp << L * o2 * (co.c + 2.0 * o0 * o0 * dc), L * o0 * (co.c + 2.0 * o2 * o2 * dc),
      co.c * o0 * o2,  //
      -L * (co.b + 2.0 * o0 * o0 * db), -2.0 * L * o0 * o2 * db, -co.b * o0,  //
      -2.0 * L * o0 * (co.c + o0 * o0 * dc), -2.0 * L * o0 * o0 * o2 * dc,
      1.0 - co.c * o0 * o0;
  // d(o0, o2, L)/d(v, w, k) = [[k dt, 0, v dt], [0, dt, 0], [dt, 0, 0]].
  Mat3<S> ddp;
  ddp.col(0) = (k * dt) * d_dp.col(0) + dt * d_dp.col(2);
  ddp.col(1) = dt * d_dp.col(1);
  ddp.col(2) = (v * dt) * d_dp.col(0);

  // p' = p + R dp: dp'/dr = -R [dp]x Jr(r) (R(r + d) = R exp([Jr d]x)), dp'/du = R d(dp)/du.
  Mat3<S> minus_R_dp;  // -R [dp]x, column j = R (e_j x dp)
  minus_R_dp.col(0) = R.col(2) * dp(1) - R.col(1) * dp(2);
  minus_R_dp.col(1) = R.col(0) * dp(2) - R.col(2) * dp(0);
  minus_R_dp.col(2) = R.col(1) * dp(0) - R.col(0) * dp(1);
  fx.template topLeftCorner<3, 3>().setIdentity();
  fx.template block<3, 3>(0, 3).noalias() = minus_R_dp * jr;
  fu.template topRows<3>().noalias() = R * ddp;

  // r' = log(exp([r]x) exp([omega]x)):
  //   dr' = Jr(r')^-1 (exp([omega]x)' Jr(r) dr + Jr(omega) domega).
  const Vec3<S> omega(o0, S(0.0), o2);
  const Mat3<S> step_rotation = polynomial<S>(omega, a2, co.a, co.b);
  const Mat3<S> jr_omega = polynomial<S>(omega, a2, S(-co.b), co.c);
  const S n2 = r_next.squaredNorm();
  // r' = 2 atan2(s, nw) nv / s: sin(th'/2) = s, cos(th'/2) = nw, th' = |r'|.
  const RotationCoefficients<S> cn =
      n2 < 1e-2 ? rotation_coefficients(n2)
                : coefficients_from_half_angle(n2, S(parts.s / sqrt(n2)), parts.nw);
  // Jr^-1 = I + K/2 + e K^2, e = 1/th^2 - (1 + cos th)/(2 th sin th) = (b - 2c)/(2a).
  const Mat3<S> jr_inverse = polynomial<S>(r_next, n2, S(0.5), S((cn.b - 2.0 * cn.c) / (2.0 * cn.a)));
  Mat3<S> rotation_part;
  rotation_part.noalias() = step_rotation.transpose() * jr;
  fx.template bottomLeftCorner<3, 3>().setZero();
  fx.template bottomRightCorner<3, 3>().noalias() = jr_inverse * rotation_part;
  // Jr(omega) d(omega)/du: d(omega)/du = [[k dt, 0, v dt], [0, 0, 0], [0, dt, 0]].
  Mat3<S> jr_domega;
  jr_domega.col(0) = (k * dt) * jr_omega.col(0);
  jr_domega.col(1) = dt * jr_omega.col(2);
  jr_domega.col(2) = (v * dt) * jr_omega.col(0);
  fu.template bottomRows<3>().noalias() = jr_inverse * jr_domega;
}

}  // namespace

void NeedleModel::linearize(const Eigen::Matrix<double, 6, 1>& x,
                            const Eigen::Vector3d& u,
                            Eigen::Matrix<double, 6, 1>& x_next,
                            Eigen::Matrix<double, 6, 6>& fx,
                            Eigen::Matrix<double, 6, 3>& fu) const {
  detail::NeedleStepParts<double> parts;
  detail::needle_step<double>(dt, x, u, x_next, &parts);
  needle_jacobians<double>(dt, x, u, Eigen::Vector3d(x_next.tail<3>()), parts, fx, fu);
}

void NeedleModel::add_second_order(const Eigen::Matrix<double, 6, 1>& x,
                                   const Eigen::Vector3d& u,
                                   const Eigen::Matrix<double, 6, 1>& lambda,
                                   Eigen::Matrix<double, 6, 6>& hxx,
                                   Eigen::Matrix<double, 3, 6>& hux,
                                   Eigen::Matrix3d& huu) const {
  // z = (x, u) as 9 forward-mode directions; row j of the Hessian of lambda'F is the
  // derivative of (J' lambda)_j, J = [fx fu].
  // A derivative type of its own (DontAlign; 9 doubles are not a vectorised size anyway), so
  // that these instantiations of needle_step are not the ones AutoDiffDynamics<NeedleModel>
  // (needle_autodiff.cpp) links to.
  using D = Eigen::AutoDiffScalar<Eigen::Matrix<double, 9, 1, Eigen::DontAlign>>;
  Eigen::Matrix<D, 6, 1> xs;
  Vec3<D> us;
  for (int i = 0; i < 6; ++i) xs(i) = D(x(i), 9, i);
  for (int i = 0; i < 3; ++i) us(i) = D(u(i), 9, 6 + i);
  Eigen::Matrix<D, 6, 1> next;
  detail::NeedleStepParts<D> parts;
  detail::needle_step<D>(dt, xs, us, next, &parts);
  Eigen::Matrix<D, 6, 6> fx;
  Eigen::Matrix<D, 6, 3> fu;
  needle_jacobians<D>(dt, xs, us, Vec3<D>(next.tail<3>()), parts, fx, fu);
  Eigen::Matrix<double, 9, 9> H;
  for (int j = 0; j < 9; ++j) {
    D g = D(0.0);
    for (int i = 0; i < 6; ++i) g += lambda(i) * (j < 6 ? fx(i, j) : fu(i, j - 6));
    H.row(j) = g.derivatives().transpose();
  }
  hxx += 0.5 * (H.topLeftCorner<6, 6>() + H.topLeftCorner<6, 6>().transpose());
  hux += 0.5 * (H.bottomLeftCorner<3, 6>() + H.topRightCorner<6, 3>().transpose());
  huu += 0.5 * (H.bottomRightCorner<3, 3>() + H.bottomRightCorner<3, 3>().transpose());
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
  detail::NeedleStepParts<double> parts;
  detail::needle_step<double>(model_.dt, xs, us, next, &parts);
  x_next = next;
  needle_jacobians<double>(model_.dt, xs, us, Eigen::Vector3d(next.tail<3>()), parts, fx, fu);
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
    dynamics = make_needle_autodiff_dynamics(NeedleModel{dt});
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
