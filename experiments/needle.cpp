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

// I + alpha [r]x + beta [r]x^2, with [r]x^2 = r r' - |r|^2 I (entries written out: the
// symmetric part's products once each).
template <typename S>
Mat3<S> polynomial(const Vec3<S>& r, const S& r2, const S& alpha, const S& beta) {
  const S d = 1.0 - beta * r2;
  const S b0 = beta * r(0), b1 = beta * r(1);
  const S s01 = b0 * r(1), s02 = b0 * r(2), s12 = b1 * r(2);
  const S a0 = alpha * r(0), a1 = alpha * r(1), a2 = alpha * r(2);
  Mat3<S> M;
  M << b0 * r(0) + d, s01 - a2, s02 + a1,  //
      s01 + a2, b1 * r(1) + d, s12 - a0,   //
      s02 - a1, s12 + a0, beta * r(2) * r(2) + d;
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

// ---- The second-order term in closed form (NeedleModel::add_second_order_analytic) ----
//
// The step through its quaternions: with q = q(r) the orientation's unit quaternion,
// y = (o0, o2, L) = (v k dt, w dt, v dt) and p(y) = q(omega), omega = (o0, 0, o2), the step's,
//   lambda'F = lambda_p'p + Phi(q(r), y(u)),
//   Phi(q, y) = lambda_p' Rot(q) dp(y) + lambda_r' Log(s q (x) p(y)),
// Rot(q) = (qw^2 - |qv|^2) I + 2 qv qv' + 2 qw [qv]x (the rotation of a unit quaternion,
// quadratic in q), dp(y) the step's translation, (x) the quaternion product, s = +-1 the
// sign that keeps the product's scalar part >= 0 and Log(n) = G(nw, |nv|^2) nv with
// G = 2 atan2(|nv|, nw)/|nv|. The Hessian of lambda'F in (r, u) is then the chain rule through
// q(r) and y(u): Jq' Phi_qq Jq + sum_i Phi_q,i Hess q_i, Jq' Phi_qy Jy, and
// Jy' Phi_yy Jy + Phi_o0 dt (e_v e_k' + e_k e_v') (o0 = v k dt is the one curved entry of
// y(u)); nothing depends on p to second order. Every function of an angle is a function of
// its square, with series below 1e-2, as in the step.

using Vec4 = Eigen::Vector4d;
using Mat4 = Eigen::Matrix4d;
using Mat43 = Eigen::Matrix<double, 4, 3>;

// S = sin(th/2)/th and C = cos(th/2) as functions of rho = th^2, with dS/drho and
// d2S/drho2 (dC/drho = -S/4, d2C/drho2 = -S'/4).
struct HalfAngle {
  double S, C, S1, S2;
};

HalfAngle half_angle_with_slopes(double rho) {
  HalfAngle h;
  if (rho < 1e-2) {
    // S = sum_k (-1)^k rho^k / (2 4^k (2k+1)!), C = sum_k (-1)^k rho^k / (4^k (2k)!).
    constexpr double s5 = 81749606400.0, s6 = 51011754393600.0;
    h.S = 0.5 - rho * (1.0 / 48.0 - rho * (1.0 / 3840.0 - rho * (1.0 / 645120.0 -
                                                                   rho / 185794560.0)));
    h.C = 1.0 - rho * (1.0 / 8.0 - rho * (1.0 / 384.0 - rho * (1.0 / 46080.0 -
                                                                 rho / 10321920.0)));
    h.S1 = -1.0 / 48.0 +
           rho * (2.0 / 3840.0 -
                  rho * (3.0 / 645120.0 - rho * (4.0 / 185794560.0 - rho * (5.0 / s5))));
    h.S2 = 2.0 / 3840.0 -
           rho * (6.0 / 645120.0 -
                  rho * (12.0 / 185794560.0 - rho * (20.0 / s5 - rho * (30.0 / s6))));
  } else {
    const double th = std::sqrt(rho);
    h.S = std::sin(0.5 * th) / th;
    h.C = std::cos(0.5 * th);
    h.S1 = (h.C - 2.0 * h.S) / (4.0 * rho);
    h.S2 = -(0.25 * h.S + 6.0 * h.S1) / (4.0 * rho);
  }
  return h;
}

// The unit quaternion q(r) = (C, S r) of the rotation vector r, its Jacobian J (4 x 3) and
// the weighted Hessian sum_i c_i d2q_i/dr2 (3 x 3) for given weights c (4).
struct QuaternionMap {
  Vec4 q;
  Mat43 J;
  HalfAngle h;
  Eigen::Vector3d r;
  double rho;

  explicit QuaternionMap(const Eigen::Vector3d& rv) : r(rv), rho(rv.squaredNorm()) {
    h = half_angle_with_slopes(rho);
    q(0) = h.C;
    q.tail<3>() = h.S * r;
    J.row(0) = (-0.5 * h.S) * r.transpose();  // 2 dC/drho r'
    J.bottomRows<3>() = (2.0 * h.S1) * (r * r.transpose());
    J.bottomRows<3>().diagonal().array() += h.S;
  }

  // c_w (2 C' I + 4 C'' r r') + 2 S' (c_v r' + r c_v') + (c_v . r)(2 S' I + 4 S'' r r').
  Eigen::Matrix3d weighted_hessian(const Vec4& c) const {
    const Eigen::Vector3d cv = c.tail<3>();
    const double cr = cv.dot(r);
    const double diag = -0.5 * h.S * c(0) + 2.0 * h.S1 * cr;
    const double rr = -h.S1 * c(0) + 4.0 * h.S2 * cr;
    Eigen::Matrix3d H = rr * (r * r.transpose());
    H.noalias() += (2.0 * h.S1) * (cv * r.transpose() + r * cv.transpose());
    H.diagonal().array() += diag;
    return H;
  }
};

// b = (1 - cos th)/th^2 and c = (th - sin th)/th^3 as functions of rho = th^2 with their first
// and second derivatives in rho.
struct LeftJacobianSlopes {
  double b, c, db, dc, d2b, d2c;
};

LeftJacobianSlopes left_jacobian_slopes(double rho) {
  const RotationCoefficients<double> k = rotation_coefficients(rho);
  LeftJacobianSlopes s;
  s.b = k.b;
  s.c = k.c;
  coefficient_slopes(rho, k, s.db, s.dc);
  if (rho < 1e-2) {
    // b = sum_k (-1)^k rho^k / (2k+2)!, c = sum_k (-1)^k rho^k / (2k+3)!.
    s.d2b = 2.0 / 720.0 -
            rho * (6.0 / 40320.0 -
                   rho * (12.0 / 3628800.0 - rho * (20.0 / 479001600.0 - rho * (30.0 / 87178291200.0))));
    s.d2c = 2.0 / 5040.0 -
            rho * (6.0 / 362880.0 -
                   rho * (12.0 / 39916800.0 -
                          rho * (20.0 / 6227020800.0 - rho * (30.0 / 1307674368000.0))));
  } else {
    // da/drho = (cos th - a)/(2 rho), cos th = 1 - rho b; then b'' = (a' - 4 b')/(2 rho),
    // c'' = (b' - 5 c')/(2 rho).
    const double da = (1.0 - rho * k.b - k.a) / (2.0 * rho);
    s.d2b = (da - 4.0 * s.db) / (2.0 * rho);
    s.d2c = (s.db - 5.0 * s.dc) / (2.0 * rho);
  }
  return s;
}

// q (x) p = Q(p) q = P(q) p.
Mat4 left_product_matrix(const Vec4& q) {  // P(q)
  Mat4 P;
  P << q(0), -q(1), -q(2), -q(3),  //
      q(1), q(0), -q(3), q(2),     //
      q(2), q(3), q(0), -q(1),     //
      q(3), -q(2), q(1), q(0);
  return P;
}

Mat4 right_product_matrix(const Vec4& p) {  // Q(p)
  Mat4 Q;
  Q << p(0), -p(1), -p(2), -p(3),  //
      p(1), p(0), p(3), -p(2),     //
      p(2), -p(3), p(0), p(1),     //
      p(3), p(2), -p(1), p(0);
  return Q;
}

// The step's half-angle terms (S, C and S's slopes) and left-Jacobian slopes at rho = |omega|^2:
// half_angle_with_slopes and left_jacobian_slopes with the one sincos of th/2 they share.
void step_angle_terms(double rho, HalfAngle& h, LeftJacobianSlopes& j) {
  if (rho < 1e-2) {
    h = half_angle_with_slopes(rho);
    j = left_jacobian_slopes(rho);
    return;
  }
  const double th = std::sqrt(rho);
  const double sh = std::sin(0.5 * th), ch = std::cos(0.5 * th);
  h.S = sh / th;
  h.C = ch;
  h.S1 = (h.C - 2.0 * h.S) / (4.0 * rho);
  h.S2 = -(0.25 * h.S + 6.0 * h.S1) / (4.0 * rho);
  const double s = 2.0 * sh * ch;
  const RotationCoefficients<double> k{s / th, 2.0 * sh * sh / rho, (th - s) / (rho * th)};
  j.b = k.b;
  j.c = k.c;
  coefficient_slopes(rho, k, j.db, j.dc);
  const double da = (1.0 - rho * k.b - k.a) / (2.0 * rho);
  j.d2b = (da - 4.0 * j.db) / (2.0 * rho);
  j.d2c = (j.db - 5.0 * j.dc) / (2.0 * rho);
}

// Adds the rotation vector's block of sum_i lambda_i d2F_i/dx2 to hrr, d2/du dr to hur and
// d2/du2 to huu (every other entry of the Hessian is zero: F is affine in p).
//
// The chain rule is applied through the derivatives of the product n = q (x) p: with
// A = dn/dr = Q(p) Jq and B = dn/d(o0, o2) = P(q) Jp, the rotation part's Hessian blocks in
// (r, y) are A' Lam A, A' Lam B and B' Lam B (Lam the Hessian of lambda_r' Log in n), which
// is cheaper than forming the 4 x 4 Hessians of Phi in (q, p) first. p(y) does not depend on
// L and omega's middle entry is 0, so only two columns of p's Jacobian are formed. The blocks
// are assembled on their lower triangles and mirrored (exactly symmetric).
void add_needle_curvature(double dt,
                          const Eigen::Matrix<double, 6, 1>& x,
                          const Eigen::Vector3d& u,
                          const Eigen::Matrix<double, 6, 1>& lambda,
                          Eigen::Matrix3d& hrr,
                          Eigen::Matrix3d& hur,
                          Eigen::Matrix3d& huu) {
  using Mat42 = Eigen::Matrix<double, 4, 2>;
  const double v = u(0), w = u(1), k = u(2);
  const Eigen::Vector3d lp = lambda.head<3>(), lr = lambda.tail<3>();
  const QuaternionMap qr(Eigen::Vector3d(x.tail<3>()));
  const Vec4& q = qr.q;

  // The step: y = (o0, o2, L), its translation dp(y) with Jacobian Jd, its quaternion
  // p(y) = (C, S o0, 0, S o2) with Jacobian Jp in (o0, o2).
  const double o0 = v * k * dt, o2 = w * dt, L = v * dt;
  const double a2 = o0 * o0 + o2 * o2;
  HalfAngle h;
  LeftJacobianSlopes j;
  step_angle_terms(a2, h, j);
  const Vec4 pq(h.C, h.S * o0, 0.0, h.S * o2);
  Mat42 Jp;
  {
    const double s1 = 2.0 * h.S1;
    Jp << -0.5 * h.S * o0, -0.5 * h.S * o2,  //
        s1 * (o0 * o0) + h.S, s1 * (o0 * o2),  //
        0.0, 0.0,                              //
        s1 * (o2 * o0), s1 * (o2 * o2) + h.S;
  }
  const Eigen::Vector3d dp(j.c * o0 * o2 * L, -j.b * o0 * L, L * (1.0 - j.c * o0 * o0));
  Eigen::Matrix3d Jd;  // d(dp)/d(o0, o2, L)
  Jd << L * o2 * (j.c + 2.0 * o0 * o0 * j.dc), L * o0 * (j.c + 2.0 * o2 * o2 * j.dc),
      j.c * o0 * o2,  //
      -L * (j.b + 2.0 * o0 * o0 * j.db), -2.0 * L * o0 * o2 * j.db, -j.b * o0,  //
      -2.0 * L * o0 * (j.c + o0 * o0 * j.dc), -2.0 * L * o0 * o0 * o2 * j.dc,
      1.0 - j.c * o0 * o0;

  // Position part lambda_p' Rot(q) dp = q' M q, M = [[l.d, (d x l)'], [d x l, l d' + d l' - (l.d) I]].
  const double ld = lp.dot(dp);
  const Eigen::Vector3d dxl = detail::cross<double>(dp, lp);
  Mat4 M;
  M(0, 0) = ld;
  M.block<3, 1>(1, 0) = dxl;
  M.block<1, 3>(0, 1) = dxl.transpose();
  M.bottomRightCorner<3, 3>() = lp * dp.transpose() + dp * lp.transpose();
  M.bottomRightCorner<3, 3>().diagonal().array() -= ld;
  // beta = Rot(q)' lambda_p = d(q'Mq)/d(dp); column i of d(2 M q)/d(dp) is 2 M(lambda_p, e_i) q.
  const double qw = q(0);
  const Eigen::Vector3d qv = q.tail<3>();
  const Eigen::Vector3d beta =
      (qw * qw - qv.squaredNorm()) * lp + 2.0 * qv.dot(lp) * qv +
      2.0 * qw * detail::cross<double>(lp, qv);
  Mat43 Mqd;
  const double lq = lp.dot(qv);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d ei = Eigen::Vector3d::Unit(i);
    const Eigen::Vector3d eil = detail::cross<double>(ei, lp);
    Mqd(0, i) = 2.0 * (lp(i) * qw + eil.dot(qv));
    Mqd.block<3, 1>(1, i) = 2.0 * (qw * eil + qv(i) * lp + lq * ei - lp(i) * qv);
  }

  // Rotation part lambda_r' Log(n), n = s q (x) p: gradient mu and Hessian Lam in n.
  const Mat4 P = left_product_matrix(q);
  const Mat4 Q = right_product_matrix(pq);
  Vec4 n = P * pq;
  double sign = 1.0;
  if (n(0) < 0.0) {
    n = -n;
    sign = -1.0;
  }
  const double nw = n(0);
  const Eigen::Vector3d nv = n.tail<3>();
  const double sigma = nv.squaredNorm();
  const double N2 = nw * nw + sigma;
  double G, Gs, Gss;  // G and its derivatives in sigma = |nv|^2
  const double z = sigma / (nw * nw);
  if (z < 1e-2) {
    // G = (2/nw) A(z), A(z) = atan(sqrt z)/sqrt z = sum_k (-1)^k z^k/(2k+1).
    // Horner in z, terms up to z^8 (A, A') and z^7 (A''): truncation below 1e-15 relative
    // for z < 1e-2.
    const auto sgn = [](int i) { return i % 2 == 0 ? 1.0 : -1.0; };
    double A = 1.0 / 17.0, A1 = 8.0 / 17.0, A2 = -72.0 / 19.0;
    for (int i = 7; i >= 0; --i) A = sgn(i) / (2 * i + 1) + z * A;
    for (int i = 7; i >= 1; --i) A1 = sgn(i) * i / (2 * i + 1) + z * A1;
    for (int i = 8; i >= 2; --i) A2 = sgn(i) * i * (i - 1) / (2 * i + 1) + z * A2;
    const double nw2 = nw * nw;
    G = 2.0 * A / nw;
    Gs = 2.0 * A1 / (nw2 * nw);
    Gss = 2.0 * A2 / (nw2 * nw2 * nw);
  } else {
    const double sn = std::sqrt(sigma);
    G = 2.0 * std::atan2(sn, nw) / sn;
    Gs = (nw / N2 - 0.5 * G) / sigma;
    Gss = -(nw / (N2 * N2) + 1.5 * Gs) / sigma;
  }
  const double Gw = -2.0 / N2, Gww = 4.0 * nw / (N2 * N2), Gws = 2.0 / (N2 * N2);
  const double hr = lr.dot(nv);
  Vec4 mu;
  mu(0) = Gw * hr;
  mu.tail<3>() = (2.0 * Gs * hr) * nv + G * lr;
  Mat4 Lam;
  Lam(0, 0) = Gww * hr;
  const Eigen::Vector3d lwv = (2.0 * Gws * hr) * nv + Gw * lr;
  Lam.block<3, 1>(1, 0) = lwv;
  Lam.block<1, 3>(0, 1) = lwv.transpose();
  Lam.bottomRightCorner<3, 3>() = (4.0 * Gss * hr) * (nv * nv.transpose()) +
                                  (2.0 * Gs) * (nv * lr.transpose() + lr * nv.transpose());
  Lam.bottomRightCorner<3, 3>().diagonal().array() += 2.0 * Gs * hr;
  // d2(mu' (q (x) p))/dq dp (times the sign).
  const double mw = sign * mu(0);
  const Eigen::Vector3d mv = sign * mu.tail<3>();
  Mat4 C;
  C(0, 0) = mw;
  C.block<1, 3>(0, 1) = mv.transpose();
  C.block<3, 1>(1, 0) = mv;
  C.bottomRightCorner<3, 3>() << -mw, mv(2), -mv(1),  //
      -mv(2), -mw, mv(0),                              //
      mv(1), -mv(0), -mw;

  // Phi's gradients in q and p; n's Jacobians in r and in (o0, o2).
  Vec4 Phi_q = 2.0 * (M * q);
  Phi_q.noalias() += sign * (Q.transpose() * mu);
  const Vec4 nu = sign * (P.transpose() * mu);  // Phi_p
  Mat43 A;
  A.noalias() = Q * qr.J;
  Mat42 B;
  B.noalias() = P * Jp;
  Mat43 LA;
  LA.noalias() = Lam * A;
  Mat42 LB;
  LB.noalias() = Lam * B;

  // d2/dr2: Jq' (2 M) Jq + A' Lam A + sum_i Phi_q,i d2q_i/dr2.
  Mat43 MJ;
  MJ.noalias() = M * qr.J;
  Eigen::Matrix3d H;
  H.noalias() = 2.0 * (qr.J.transpose() * MJ);
  H.noalias() += A.transpose() * LA;
  H += qr.weighted_hessian(Phi_q);
  // d2/dr dy: Jq' (Mqd Jd + C Jp) + A' Lam B (the last two in the (o0, o2) columns only).
  Mat43 X;
  X.noalias() = Mqd * Jd;
  X.leftCols<2>().noalias() += C * Jp;
  Eigen::Matrix3d Phi_ry;
  Phi_ry.noalias() = qr.J.transpose() * X;
  Phi_ry.leftCols<2>().noalias() += A.transpose() * LB;
  // d2/dy2 in (o0, o2): B' Lam B + sum_i nu_i d2p_i/d(o0, o2)^2 + L d2(beta'dp/L).
  Eigen::Matrix2d Y;
  Y.noalias() = B.transpose() * LB;
  {
    // p(y)'s weighted Hessian (QuaternionMap::weighted_hessian at omega = (o0, 0, o2)).
    const double cr = nu(1) * o0 + nu(3) * o2;
    const double diag = -0.5 * h.S * nu(0) + 2.0 * h.S1 * cr;
    const double rr = -h.S1 * nu(0) + 4.0 * h.S2 * cr;
    Y(0, 0) += rr * (o0 * o0) + 2.0 * h.S1 * (2.0 * nu(1) * o0) + diag;
    Y(1, 0) += rr * (o2 * o0) + 2.0 * h.S1 * (nu(3) * o0 + o2 * nu(1));
    Y(1, 1) += rr * (o2 * o2) + 2.0 * h.S1 * (2.0 * nu(3) * o2) + diag;
  }
  // dp(y)'s weighted Hessian: beta'dp = L h(o0, o2), h = P c + B b + beta_2 with
  // P = beta0 o0 o2 - beta2 o0^2 and B = -beta1 o0, b and c functions of o0^2 + o2^2.
  double h0, h2;
  {
    const double Pc = beta(0) * o0 * o2 - beta(2) * o0 * o0, Bb = -beta(1) * o0;
    const double P0 = beta(0) * o2 - 2.0 * beta(2) * o0, P2 = beta(0) * o0;
    const double P00 = -2.0 * beta(2), P02 = beta(0);
    const double B0 = -beta(1);
    h0 = P0 * j.c + 2.0 * o0 * Pc * j.dc + B0 * j.b + 2.0 * o0 * Bb * j.db;
    h2 = P2 * j.c + 2.0 * o2 * Pc * j.dc + 2.0 * o2 * Bb * j.db;
    const double h00 = P00 * j.c + 4.0 * P0 * o0 * j.dc + Pc * (2.0 * j.dc + 4.0 * o0 * o0 * j.d2c) +
                       4.0 * B0 * o0 * j.db + Bb * (2.0 * j.db + 4.0 * o0 * o0 * j.d2b);
    const double h02 = P02 * j.c + 2.0 * (P0 * o2 + P2 * o0) * j.dc + Pc * 4.0 * o0 * o2 * j.d2c +
                       2.0 * B0 * o2 * j.db + Bb * 4.0 * o0 * o2 * j.d2b;
    const double h22 = 4.0 * P2 * o2 * j.dc + Pc * (2.0 * j.dc + 4.0 * o2 * o2 * j.d2c) +
                       Bb * (2.0 * j.db + 4.0 * o2 * o2 * j.d2b);
    Y(0, 0) += L * h00;
    Y(1, 0) += L * h02;
    Y(1, 1) += L * h22;
  }
  // Phi_yy = [[Y, (h0, h2)'], [(h0, h2), 0]] (dp is linear in L, p independent of it).
  const double Phi_o0 = Jd.col(0).dot(beta) + Jp.col(0).dot(nu);

  // Back to (r, u): y = (v k dt, w dt, v dt), so dy/dv = (k dt, 0, dt), dy/dw = (0, dt, 0),
  // dy/dk = (v dt, 0, 0), and o0 = v k dt adds Phi_o0 dt to d2/dv dk.
  const double kd = k * dt, vd = v * dt;
  for (int c = 0; c < 3; ++c) {
    hur(0, c) += kd * Phi_ry(c, 0) + dt * Phi_ry(c, 2);
    hur(1, c) += dt * Phi_ry(c, 1);
    hur(2, c) += vd * Phi_ry(c, 0);
  }
  const double uvv = kd * (kd * Y(0, 0) + 2.0 * dt * h0);
  const double uwv = dt * (kd * Y(1, 0) + dt * h2);
  const double ukv = vd * (kd * Y(0, 0) + dt * h0) + Phi_o0 * dt;
  const double uww = dt * dt * Y(1, 1);
  const double ukw = vd * dt * Y(1, 0);
  const double ukk = vd * vd * Y(0, 0);
  huu(0, 0) += uvv;
  huu(1, 0) += uwv;
  huu(0, 1) += uwv;
  huu(2, 0) += ukv;
  huu(0, 2) += ukv;
  huu(1, 1) += uww;
  huu(2, 1) += ukw;
  huu(1, 2) += ukw;
  huu(2, 2) += ukk;
  // Symmetric up to rounding: add the lower triangle to both sides.
  for (int c = 0; c < 3; ++c) {
    hrr(c, c) += H(c, c);
    for (int r = c + 1; r < 3; ++r) {
      hrr(r, c) += H(r, c);
      hrr(c, r) += H(r, c);
    }
  }
}

}  // namespace

void NeedleModel::add_second_order_analytic(const Eigen::Matrix<double, 6, 1>& x,
                                            const Eigen::Vector3d& u,
                                            const Eigen::Matrix<double, 6, 1>& lambda,
                                            Eigen::Matrix<double, 6, 6>& hxx,
                                            Eigen::Matrix<double, 3, 6>& hux,
                                            Eigen::Matrix3d& huu) const {
  Eigen::Matrix3d hrr = Eigen::Matrix3d::Zero(), hur = Eigen::Matrix3d::Zero();
  add_needle_curvature(dt, x, u, lambda, hrr, hur, huu);
  hxx.bottomRightCorner<3, 3>() += hrr;
  hux.rightCols<3>() += hur;
}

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

void NeedleDynamics::add_second_order(int,
                                      const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& u,
                                      const Eigen::Ref<const Eigen::VectorXd>& weights,
                                      Eigen::Ref<Eigen::MatrixXd> qxx,
                                      Eigen::Ref<Eigen::MatrixXd> qux,
                                      Eigen::Ref<Eigen::MatrixXd> quu) const {
  const Eigen::Matrix<double, 6, 1> xs = x, lambda = weights;
  const Eigen::Vector3d us = u;
  Eigen::Matrix3d hrr = Eigen::Matrix3d::Zero(), hur = Eigen::Matrix3d::Zero(),
                  huu = Eigen::Matrix3d::Zero();
  add_needle_curvature(model_.dt, xs, us, lambda, hrr, hur, huu);
  qxx.bottomRightCorner<3, 3>() += hrr;
  qux.rightCols<3>() += hur;
  quu += huu;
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
  options.schedule.eta_initial = tron_eta;
  options.schedule.eta_decrease = tron_eta_decrease;
  options.schedule.eta_min = std::min(tron_eta_min, tron_eta);
  options.initial_theta = Eigen::Vector2d(0.55, 0.45);
  options.stationarity_tolerance = tron_stationarity_tolerance;
  options.max_inner_iterations = tron_max_inner_iterations;
  options.schedule.inner_tolerance_initial = tron_inner_tolerance;
  options.schedule.inner_tolerance_decrease = tron_inner_tolerance_decrease;
  // DDP needs the closed-form second derivatives (NeedleDynamics).
  options.inner.second_order_dynamics = tron_second_order && analytic_jacobians;
  options.second_order_from_iteration = tron_second_order_from;
  return options;
}

solvers::TronIlqrOptions NeedleTask::paper_tron_options() const {
  solvers::TronIlqrOptions options = tron_options();
  options.schedule.eta_initial = options.schedule.eta_min = tron_paper_eta;
  options.schedule.eta_decrease = 1.0;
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
