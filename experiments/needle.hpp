// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The steerable-needle task (paper section 6.3, EXPERIMENTS.md section 3): a bevel-tip needle
// on SE(3) with state (p, r) (position, rotation vector) and control (v, w, k) (insertion
// speed, spin rate, curvature); X_{t+1} = X_t expm(U dt) in closed form; an L1 cost 10|w_t| on
// the spin rate makes the optimal spin sparse.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <memory>

#include "tron/ocp/dynamics.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/solvers/admm.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace tron::experiments {

/// One exact step of the needle kinematics Xdot = X U over dt, with the body twist
/// angular (v k, 0, w), linear (0, 0, v) held constant:
///   R_{t+1} = R_t exp(skew(omega dt)),  p_{t+1} = p_t + R_t V(omega dt) (0, 0, v dt),
/// V the SE(3) left Jacobian. Rotations are composed as unit quaternions and mapped back to
/// the rotation vector (angle in [0, pi]); every function of an angle is written in its square
/// with a Taylor branch near 0, so values and derivatives stay exact at zero rotation.
/// Scalar-templated so that automatic differentiation gives the Jacobians
/// (ocp::make_autodiff_dynamics<6, 3>(NeedleModel{dt})); linearize() gives the same Jacobians
/// in closed form, about ten times cheaper (NeedleDynamics uses it).
struct NeedleModel {
  double dt = 0.1;

  template <typename Scalar>
  void operator()(const Eigen::Matrix<Scalar, 6, 1>& x,
                  const Eigen::Matrix<Scalar, 3, 1>& u,
                  Eigen::Matrix<Scalar, 6, 1>& x_next) const;

  /// x_next = F(x, u) (the double instance of operator()) and the analytic Jacobians
  ///   dp'/dp = I,  dp'/dr = -R [dp]x Jr(r),  dp'/du = R d(dp)/du,
  ///   dr'/dr = Jr(r')^-1 exp([w dt]x)' Jr(r),  dr'/du = Jr(r')^-1 Jr(w dt) d(w dt)/du,
  /// with R = exp([r]x), Jr the right Jacobian of SO(3)'s exponential
  /// (exp(r + d) = exp(r) exp(Jr(r) d) to first order) and dp = V(w dt) (0, 0, v dt) the step's
  /// translation. Singular only where the rotation vector is: at the angle |r'| = pi.
  void linearize(const Eigen::Matrix<double, 6, 1>& x,
                 const Eigen::Vector3d& u,
                 Eigen::Matrix<double, 6, 1>& x_next,
                 Eigen::Matrix<double, 6, 6>& fx,
                 Eigen::Matrix<double, 6, 3>& fu) const;

  /// Adds the second-order term of the step, sum_i lambda_i d2F_i/d(x,u)^2, to hxx (6 x 6),
  /// hux (3 x 6), huu (3 x 3): what a DDP backward pass adds to Q with lambda = V_x at t + 1
  /// (docs/benchmarks.md, "Needle": Gauss-Newton iLQR drops it, which is why it converges
  /// only linearly on this task). Exact: forward-mode autodiff of linearize()'s closed forms,
  /// about 47 k instructions per step, 20 times linearize(): a reference for a closed form,
  /// too slow to pay for DDP's fewer iterations. Not used by the library's iLQR.
  void add_second_order(const Eigen::Matrix<double, 6, 1>& x,
                        const Eigen::Vector3d& u,
                        const Eigen::Matrix<double, 6, 1>& lambda,
                        Eigen::Matrix<double, 6, 6>& hxx,
                        Eigen::Matrix<double, 3, 6>& hux,
                        Eigen::Matrix3d& huu) const;

  /// The same sum_i lambda_i d2F_i in closed form (what NeedleDynamics::add_second_order, and
  /// so DDP, uses): the chain rule through the quaternions of r and of the step's rotation,
  /// p' = p + Rot(q) V(omega) l and r' = Log(q (x) q(omega)), with the first and second
  /// derivatives of each map written out (needle.cpp); about 15 times cheaper than the
  /// reference above. Only the rotation-vector rows and columns of hxx and hux get anything:
  /// F is affine in p.
  void add_second_order_analytic(const Eigen::Matrix<double, 6, 1>& x,
                                 const Eigen::Vector3d& u,
                                 const Eigen::Matrix<double, 6, 1>& lambda,
                                 Eigen::Matrix<double, 6, 6>& hxx,
                                 Eigen::Matrix<double, 3, 6>& hux,
                                 Eigen::Matrix3d& huu) const;
};

/// The needle as ocp::Dynamics with NeedleModel::linearize()'s analytic Jacobians (an analytic
/// override of the autodiff path: the Dynamics interface implemented directly).
class NeedleDynamics final : public ocp::Dynamics {
 public:
  explicit NeedleDynamics(NeedleModel model = NeedleModel()) : model_(model) {}

  int state_dim() const override { return 6; }
  int control_dim() const override { return 3; }
  void step(int t,
            const Eigen::Ref<const Eigen::VectorXd>& x,
            const Eigen::Ref<const Eigen::VectorXd>& u,
            Eigen::Ref<Eigen::VectorXd> x_next) const override;
  void linearize(int t,
                 const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u,
                 Eigen::Ref<Eigen::VectorXd> x_next,
                 Eigen::Ref<Eigen::MatrixXd> fx,
                 Eigen::Ref<Eigen::MatrixXd> fu) const override;
  /// NeedleModel::add_second_order_analytic: DDP (IlqrOptions::second_order_dynamics).
  bool has_second_order() const override { return true; }
  void add_second_order(int t,
                        const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& u,
                        const Eigen::Ref<const Eigen::VectorXd>& weights,
                        Eigen::Ref<Eigen::MatrixXd> qxx,
                        Eigen::Ref<Eigen::MatrixXd> qux,
                        Eigen::Ref<Eigen::MatrixXd> quu) const override;
  std::unique_ptr<ocp::Dynamics> clone() const override {
    return std::make_unique<NeedleDynamics>(*this);
  }
  const NeedleModel& model() const { return model_; }

 private:
  NeedleModel model_;
};

/// ocp::make_autodiff_dynamics<6, 3>(model): the needle's Jacobians by automatic
/// differentiation (the reference for NeedleDynamics' closed forms).
std::unique_ptr<ocp::Dynamics> make_needle_autodiff_dynamics(const NeedleModel& model);

/// The needle task with EXPERIMENTS.md's settings; `iterations` may be lowered for tests.
struct NeedleTask {
  int horizon = 100;
  double dt = 0.1;
  /// Outer iterations of every solver (EXPERIMENTS.md: 100).
  int iterations = 100;
  double spin_weight = 10.0;  ///< the L1 weight on |w_t|
  double admm_rho = 100.0;
  /// The paper's fixed eta (EXPERIMENTS.md), used by paper_tron_options().
  double tron_paper_eta = 0.3;
  /// TRON's first eta. 0.2 rather than the paper's 0.3: 247 instead of 266 inner iterations
  /// (docs/benchmarks.md, "Needle"), and it ends at the better of the two local optima the
  /// schedules reach (128.697 instead of 128.836, 96 zeros either way).
  double tron_eta = 0.2;
  /// eta_{k+1} = max(tron_eta_min, tron_eta_decrease * eta_k). The paper keeps eta fixed
  /// (tron_eta_decrease = 1); a geometric decrease (Algorithm 1's schedule) is the default here
  /// because with eta fixed the iteration budget ends with near-zeros at 1e-7 instead of exact
  /// zeros (docs/experiments.md).
  double tron_eta_decrease = 0.7;
  double tron_eta_min = 1e-6;
  /// Inner tolerance schedule: tron_inner_tolerance at the first dual update, times
  /// tron_inner_tolerance_decrease per update. The needle keeps tight early inner solves (1e-3
  /// halved) rather than the library's loose default start (30): with eta starting at 0.2 the
  /// first smoothed problem is already stiff, and a loose start took 26 dual updates instead of 11
  /// with Gauss-Newton.
  double tron_inner_tolerance = 1e-3;
  double tron_inner_tolerance_decrease = 0.5;
  /// TRON stops when its stationarity measure is below this: the spin rates' zeros are exact
  /// and the objective settled to 1e-9 relative by then; the default 1e-9 spends most of the
  /// budget polishing digits that the task does not report.
  double tron_stationarity_tolerance = 1e-6;
  /// Inner iLQR iterations per dual update at most (the early outer iterations do not need a
  /// converged inner solve). With DDP from the third dual update and tron_eta = 0.2: cap 20
  /// takes 56 inner iterations (7 dual updates), 15 takes 50, 22 and 25 take 64, 30 takes 73,
  /// 18 takes 65 (and ends at 128.642). With Gauss-Newton throughout (tron_second_order =
  /// false): caps 22-30 take 241-247 (11 dual updates), 20 takes 268 (15).
  int tron_max_inner_iterations = 20;
  /// TRON's inner iLQR runs DDP (IlqrOptions::second_order_dynamics, the closed-form
  /// NeedleModel::add_second_order_analytic) from outer iteration tron_second_order_from on,
  /// Gauss-Newton before it. Our solver choice, not the paper's (EXPERIMENTS.md fixes eta and
  /// the iteration budget, not the inner Hessian): Gauss-Newton converges only linearly on this
  /// task (its large terminal residual makes the dropped curvature large), see
  /// docs/benchmarks.md, "Needle". Only with analytic_jacobians (autodiff gives none).
  /// From the third dual update rather than the second: the second inner solve is cheaper in
  /// Gauss-Newton (no curvature, and none of the failed factorisations that take DDP's
  /// regularisation from 0 to 10 at the switch), and over the caps 15-30 the whole solve takes
  /// 15% fewer instructions on average (callgrind; 20: 7 / 56 iterations instead of 8 / 51,
  /// the same objective to 1e-8 relative and 96 zeros; from the second, cap 15 ends at
  /// 128.642 after 62).
  bool tron_second_order = true;
  int tron_second_order_from = 3;
  /// The dynamics' Jacobians in closed form (NeedleDynamics); false: by automatic
  /// differentiation of NeedleModel (the same values to rounding, about ten times the work).
  bool analytic_jacobians = true;

  /// min sum_{t<T} [ 1/2 (u-ubar)'R(u-ubar) + 10|w_t| ] + sum_{0<t<T} B(p_t)
  ///     + 1/2 (x_T - g)'Q(x_T - g),  Q = 100 I, R = diag(1.5, 0.5, 1), ubar = (0.9, 0, 1),
  /// B(p) = sum_i exp(-(p_i + 3)) + exp(-(3 - p_i)), start p = (0, 0, -2.8), r = 0,
  /// goal p = (-1.5, -1.5, 2.8), r = 0.
  ocp::Problem problem() const;
  /// (0.45, 0, 0) at every step.
  ocp::ControlTrajectory initial_controls() const;
  /// Duals (0.55, 0.45), eta from tron_eta (schedule above), `iterations` outer iterations.
  solvers::TronIlqrOptions tron_options() const;
  /// The paper's own TRON setting: tron_options() with eta fixed at tron_paper_eta.
  solvers::TronIlqrOptions paper_tron_options() const;
  /// iLQR on the non-smooth cost, `iterations` iterations.
  solvers::IlqrOptions ilqr_options() const;
  /// ADMM splitting w with rho = 100, `iterations` iterations.
  solvers::AdmmOptions admm_options() const;
};

// ---- implementation of the scalar-templated model ----

namespace detail {

// sin(a/2)/a and cos(a/2) as functions of a^2 (the quaternion of a rotation by angle a).
template <typename Scalar>
void half_angle(const Scalar& a2, Scalar& sin_half_over_a, Scalar& cos_half) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (a2 < 1e-2) {
    sin_half_over_a = 0.5 - a2 * (1.0 / 48.0 - a2 * (1.0 / 3840.0 - a2 * (1.0 / 645120.0 -
                                                                           a2 / 185794560.0)));
    cos_half = 1.0 - a2 * (1.0 / 8.0 - a2 * (1.0 / 384.0 - a2 * (1.0 / 46080.0 -
                                                                   a2 / 10321920.0)));
  } else {
    const Scalar a = sqrt(a2);
    sin_half_over_a = sin(0.5 * a) / a;
    cos_half = cos(0.5 * a);
  }
}

// (1 - cos a)/a^2 and (a - sin a)/a^3 as functions of a^2 (SE(3) left Jacobian coefficients).
template <typename Scalar>
void left_jacobian_coefficients(const Scalar& a2, Scalar& b, Scalar& c) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (a2 < 1e-2) {
    b = 0.5 - a2 * (1.0 / 24.0 - a2 * (1.0 / 720.0 - a2 * (1.0 / 40320.0 - a2 / 3628800.0)));
    c = 1.0 / 6.0 -
        a2 * (1.0 / 120.0 - a2 * (1.0 / 5040.0 - a2 * (1.0 / 362880.0 - a2 / 39916800.0)));
  } else {
    const Scalar a = sqrt(a2);
    b = (1.0 - cos(a)) / a2;
    c = (a - sin(a)) / (a2 * a);
  }
}

template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> cross(const Eigen::Matrix<Scalar, 3, 1>& a,
                                  const Eigen::Matrix<Scalar, 3, 1>& b) {
  return Eigen::Matrix<Scalar, 3, 1>(a(1) * b(2) - a(2) * b(1), a(2) * b(0) - a(0) * b(2),
                                     a(0) * b(1) - a(1) * b(0));
}

// Intermediate values of one step that the closed-form Jacobians reuse (needle.cpp): the
// half-angle terms of r and of the step's rotation, its left-Jacobian coefficients, and the
// next orientation's quaternion (nw >= 0, s = |nv|; s is set only when |nv|^2 >= 1e-8).
template <typename Scalar>
struct NeedleStepParts {
  Scalar s_r, qw, b, c, s_w, dw, nw, s;
};

template <typename Scalar>
void needle_step(double dt,
                 const Eigen::Matrix<Scalar, 6, 1>& x,
                 const Eigen::Matrix<Scalar, 3, 1>& u,
                 Eigen::Matrix<Scalar, 6, 1>& x_next,
                 NeedleStepParts<Scalar>* parts);

}  // namespace detail

template <typename Scalar>
void NeedleModel::operator()(const Eigen::Matrix<Scalar, 6, 1>& x,
                             const Eigen::Matrix<Scalar, 3, 1>& u,
                             Eigen::Matrix<Scalar, 6, 1>& x_next) const {
  detail::needle_step<Scalar>(dt, x, u, x_next, nullptr);
}

template <typename Scalar>
void detail::needle_step(double dt,
                         const Eigen::Matrix<Scalar, 6, 1>& x,
                         const Eigen::Matrix<Scalar, 3, 1>& u,
                         Eigen::Matrix<Scalar, 6, 1>& x_next,
                         NeedleStepParts<Scalar>* parts) {
  using std::atan2;
  using std::sqrt;
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  const Vec3 p = x.template head<3>();
  const Vec3 r = x.template tail<3>();
  // Orientation quaternion (qw, qv) of R_t = exp(skew(r)).
  Scalar s_r, qw;
  detail::half_angle<Scalar>(r.squaredNorm(), s_r, qw);
  const Vec3 qv = s_r * r;
  if (parts != nullptr) {
    parts->s_r = s_r;
    parts->qw = qw;
  }
  // The step's rotation vector omega dt and translation V (0, 0, v dt).
  const Vec3 omega(u(0) * u(2) * dt, Scalar(0.0), u(1) * dt);
  const Vec3 linear(Scalar(0.0), Scalar(0.0), u(0) * dt);
  const Scalar a2 = omega.squaredNorm();
  Scalar b, c;
  detail::left_jacobian_coefficients<Scalar>(a2, b, c);
  if (parts != nullptr) {
    parts->b = b;
    parts->c = c;
  }
  const Vec3 wl = detail::cross<Scalar>(omega, linear);
  const Vec3 dp = linear + b * wl + c * detail::cross<Scalar>(omega, wl);
  // p_{t+1} = p_t + R_t dp (quaternion rotation).
  const Vec3 t1 = 2.0 * detail::cross<Scalar>(qv, dp);
  const Vec3 rotated = dp + qw * t1 + detail::cross<Scalar>(qv, t1);
  x_next.template head<3>() = p + rotated;
  // q_{t+1} = q_t * q_step.
  Scalar s_w, dw;
  detail::half_angle<Scalar>(a2, s_w, dw);
  if (parts != nullptr) {
    parts->s_w = s_w;
    parts->dw = dw;
  }
  const Vec3 dv = s_w * omega;
  Scalar nw = qw * dw - qv.dot(dv);
  Vec3 nv = qw * dv + dw * qv + detail::cross<Scalar>(qv, dv);
  if (nw < 0.0) {  // the same rotation; keeps the angle in [0, pi]
    nw = -nw;
    nv = -nv;
  }
  // Rotation vector = 2 atan2(|nv|, nw) nv / |nv|, with atan(y)/y's series near 0.
  const Scalar s2 = nv.squaredNorm();
  Scalar factor;
  if (s2 < 1e-8) {
    const Scalar y2 = s2 / (nw * nw);
    factor = (2.0 / nw) * (1.0 - y2 * (1.0 / 3.0 - y2 * (1.0 / 5.0 - y2 / 7.0)));
  } else {
    const Scalar s = sqrt(s2);
    // Both arguments plain Scalars: picks ocp/autodiff.hpp's allocation-free atan2.
    factor = 2.0 * atan2(Scalar(s), Scalar(nw)) / s;
    if (parts != nullptr) parts->s = s;
  }
  if (parts != nullptr) parts->nw = nw;
  x_next.template tail<3>() = factor * nv;
}

}  // namespace tron::experiments
