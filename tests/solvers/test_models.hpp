// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Small, independent models for the solver tests: linear dynamics, a unicycle (analytic
// Jacobians and second derivatives), quadratic costs in z = (x, u), affine max-terms, a
// non-affine max-term, and the dense condensed form of a convex linear problem used as
// independent truth.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "tron/ocp/cost.hpp"
#include "tron/ocp/dynamics.hpp"
#include "tron/ocp/problem.hpp"

namespace tron::solvers::test {

/// x+ = A x + B u + c.
class TestLinear final : public ocp::Dynamics {
 public:
  TestLinear(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::VectorXd c)
      : A_(std::move(A)), B_(std::move(B)), c_(std::move(c)) {}
  int state_dim() const override { return static_cast<int>(A_.rows()); }
  int control_dim() const override { return static_cast<int>(B_.cols()); }
  void step(int, const Eigen::Ref<const Eigen::VectorXd>& x,
            const Eigen::Ref<const Eigen::VectorXd>& u,
            Eigen::Ref<Eigen::VectorXd> x_next) const override {
    x_next.noalias() = A_ * x;
    x_next.noalias() += B_ * u;
    x_next += c_;
  }
  void linearize(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> x_next,
                 Eigen::Ref<Eigen::MatrixXd> fx, Eigen::Ref<Eigen::MatrixXd> fu) const override {
    step(t, x, u, x_next);
    fx = A_;
    fu = B_;
  }
  bool is_linear() const override { return true; }
  std::unique_ptr<ocp::Dynamics> clone() const override {
    return std::make_unique<TestLinear>(*this);
  }
  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& B() const { return B_; }
  const Eigen::VectorXd& c() const { return c_; }

 private:
  Eigen::MatrixXd A_, B_;
  Eigen::VectorXd c_;
};

/// Unicycle (px, py, heading), controls (speed, turn rate), explicit Euler with step dt, plus
/// `pad` decoupled states z' = 0.9 z (so that the solvers' runtime-size code runs too). With
/// `second_order` it offers its second derivatives (has_second_order()):
/// d2px'/dh2 = -dt v cos h, d2px'/dh dv = -dt sin h, d2py'/dh2 = -dt v sin h,
/// d2py'/dh dv = dt cos h, everything else 0.
class TestUnicycle final : public ocp::Dynamics {
 public:
  explicit TestUnicycle(double dt, int pad = 0, bool second_order = false)
      : dt_(dt), pad_(pad), second_order_(second_order) {}
  int state_dim() const override { return 3 + pad_; }
  int control_dim() const override { return 2; }
  void step(int, const Eigen::Ref<const Eigen::VectorXd>& x,
            const Eigen::Ref<const Eigen::VectorXd>& u,
            Eigen::Ref<Eigen::VectorXd> x_next) const override {
    x_next[0] = x[0] + dt_ * u[0] * std::cos(x[2]);
    x_next[1] = x[1] + dt_ * u[0] * std::sin(x[2]);
    x_next[2] = x[2] + dt_ * u[1];
    for (int i = 3; i < 3 + pad_; ++i) x_next[i] = 0.9 * x[i];
  }
  void linearize(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> x_next,
                 Eigen::Ref<Eigen::MatrixXd> fx, Eigen::Ref<Eigen::MatrixXd> fu) const override {
    step(t, x, u, x_next);
    fx.setIdentity();
    for (int i = 3; i < 3 + pad_; ++i) fx(i, i) = 0.9;
    fx(0, 2) = -dt_ * u[0] * std::sin(x[2]);
    fx(1, 2) = dt_ * u[0] * std::cos(x[2]);
    fu.setZero();
    fu(0, 0) = dt_ * std::cos(x[2]);
    fu(1, 0) = dt_ * std::sin(x[2]);
    fu(2, 1) = dt_;
  }
  bool has_second_order() const override { return second_order_; }
  void add_second_order(int, const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& u,
                        const Eigen::Ref<const Eigen::VectorXd>& w, Eigen::Ref<Eigen::MatrixXd> qxx,
                        Eigen::Ref<Eigen::MatrixXd> qux, Eigen::Ref<Eigen::MatrixXd>) const override {
    const double c = std::cos(x[2]), s = std::sin(x[2]);
    qxx(2, 2) += -dt_ * u[0] * (w[0] * c + w[1] * s);
    qux(0, 2) += dt_ * (-w[0] * s + w[1] * c);
  }
  std::unique_ptr<ocp::Dynamics> clone() const override {
    return std::make_unique<TestUnicycle>(*this);
  }

 private:
  double dt_;
  int pad_;
  bool second_order_;
};

/// 1/2 z' H z + h' z + c0 with z = (x, u) (u of size 0 for a terminal cost); H PSD.
class TestQuadratic final : public ocp::SmoothCost {
 public:
  TestQuadratic(Eigen::MatrixXd H, Eigen::VectorXd h, double c0 = 0.0)
      : H_(std::move(H)), h_(std::move(h)), c0_(c0), z_(H_.rows()), Hz_(H_.rows()) {}
  double value(int, const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& u) const override {
    stack(x, u);
    Hz_.noalias() = H_ * z_;
    return 0.5 * z_.dot(Hz_) + h_.dot(z_) + c0_;
  }
  double add_derivatives(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> lx,
                         Eigen::Ref<Eigen::VectorXd> lu, Eigen::Ref<Eigen::MatrixXd> lxx,
                         Eigen::Ref<Eigen::MatrixXd> lux,
                         Eigen::Ref<Eigen::MatrixXd> luu) const override {
    const double v = value(t, x, u);
    const Eigen::Index n = x.size(), m = u.size();
    Hz_ += h_;
    lx += Hz_.head(n);
    lu += Hz_.tail(m);
    lxx += H_.topLeftCorner(n, n);
    lux += H_.bottomLeftCorner(m, n);
    luu += H_.bottomRightCorner(m, m);
    return v;
  }
  bool is_convex_quadratic() const override { return true; }
  std::unique_ptr<ocp::SmoothCost> clone() const override {
    return std::make_unique<TestQuadratic>(*this);
  }
  const Eigen::MatrixXd& H() const { return H_; }
  const Eigen::VectorXd& h() const { return h_; }
  double c0() const { return c0_; }

 private:
  void stack(const Eigen::Ref<const Eigen::VectorXd>& x,
             const Eigen::Ref<const Eigen::VectorXd>& u) const {
    z_.head(x.size()) = x;
    z_.tail(u.size()) = u;
  }
  Eigen::MatrixXd H_;
  Eigen::VectorXd h_;
  double c0_;
  mutable Eigen::VectorXd z_, Hz_;  // scratch (tests are single-threaded)
};

/// max_j (ax_j' x + au_j' u + b_j): columns of Ax (n x K), Au (m x K), b (K).
class TestAffineMax final : public ocp::MaxTerm {
 public:
  TestAffineMax(Eigen::MatrixXd Ax, Eigen::MatrixXd Au, Eigen::VectorXd b)
      : Ax_(std::move(Ax)), Au_(std::move(Au)), b_(std::move(b)) {}
  int num_pieces() const override { return static_cast<int>(b_.size()); }
  void values(int, const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& u,
              Eigen::Ref<Eigen::VectorXd> g) const override {
    g = b_;
    g.noalias() += Ax_.transpose() * x;
    if (u.size() > 0) g.noalias() += Au_.transpose() * u;
  }
  void jacobians(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> g,
                 Eigen::Ref<Eigen::MatrixXd> gx, Eigen::Ref<Eigen::MatrixXd> gu) const override {
    values(t, x, u, g);
    gx = Ax_;
    if (u.size() > 0) gu = Au_;
  }
  bool is_affine() const override { return true; }
  std::unique_ptr<ocp::MaxTerm> clone() const override {
    return std::make_unique<TestAffineMax>(*this);
  }
  const Eigen::MatrixXd& Ax() const { return Ax_; }
  const Eigen::MatrixXd& Au() const { return Au_; }
  const Eigen::VectorXd& b() const { return b_; }

 private:
  Eigen::MatrixXd Ax_, Au_;
  Eigen::VectorXd b_;
};

/// w |u_i| as max(w u_i, -w u_i).
inline std::unique_ptr<TestAffineMax> abs_control(int n, int m, int i, double w) {
  Eigen::MatrixXd Au = Eigen::MatrixXd::Zero(m, 2);
  Au(i, 0) = w;
  Au(i, 1) = -w;
  return std::make_unique<TestAffineMax>(Eigen::MatrixXd::Zero(n, 2), Au, Eigen::VectorXd::Zero(2));
}

/// w |x_i| as max(w x_i, -w x_i) (m = 0 for terminal terms).
inline std::unique_ptr<TestAffineMax> abs_state(int n, int m, int i, double w) {
  Eigen::MatrixXd Ax = Eigen::MatrixXd::Zero(n, 2);
  Ax(i, 0) = w;
  Ax(i, 1) = -w;
  return std::make_unique<TestAffineMax>(Ax, Eigen::MatrixXd::Zero(m, 2), Eigen::VectorXd::Zero(2));
}

/// A non-affine max-term: max(0, c (|p - center|^2 - r^2)) on the first two states (an
/// obstacle-like penalty with curvature), or with three pieces when `third` is set:
/// max(0, c(...), s' x).
class TestQuadraticMax final : public ocp::MaxTerm {
 public:
  TestQuadraticMax(Eigen::Vector2d center, double r, double c, int m, bool third = false)
      : center_(center), r_(r), c_(c), m_(m), third_(third) {}
  int num_pieces() const override { return third_ ? 3 : 2; }
  void values(int, const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& u,
              Eigen::Ref<Eigen::VectorXd> g) const override {
    const Eigen::Vector2d d = x.head<2>() - center_;
    g[0] = 0.0;
    g[1] = c_ * (r_ * r_ - d.squaredNorm());
    if (third_) g[2] = 0.3 * x[0] - 0.2 * x[1] + (u.size() > 0 ? 0.5 * u[0] : 0.0);
  }
  void jacobians(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> g,
                 Eigen::Ref<Eigen::MatrixXd> gx, Eigen::Ref<Eigen::MatrixXd> gu) const override {
    values(t, x, u, g);
    gx.setZero();
    gu.setZero();
    const Eigen::Vector2d d = x.head<2>() - center_;
    gx.col(1).head<2>() = -2.0 * c_ * d;
    if (third_) {
      gx(0, 2) = 0.3;
      gx(1, 2) = -0.2;
      if (u.size() > 0) gu(0, 2) = 0.5;
    }
  }
  void add_weighted_hessians(int, const Eigen::Ref<const Eigen::VectorXd>&,
                             const Eigen::Ref<const Eigen::VectorXd>&,
                             const Eigen::Ref<const Eigen::VectorXd>& w,
                             Eigen::Ref<Eigen::MatrixXd> lxx, Eigen::Ref<Eigen::MatrixXd>,
                             Eigen::Ref<Eigen::MatrixXd>) const override {
    lxx(0, 0) += -2.0 * c_ * w[1];
    lxx(1, 1) += -2.0 * c_ * w[1];
  }
  std::unique_ptr<ocp::MaxTerm> clone() const override {
    return std::make_unique<TestQuadraticMax>(*this);
  }

 private:
  Eigen::Vector2d center_;
  double r_, c_;
  int m_;
  bool third_;
};

/// Data of a random convex linear problem, kept so that tests can condense it independently.
struct ConvexData {
  int T = 0, n = 0, m = 0;
  Eigen::MatrixXd A, B;
  Eigen::VectorXd c, x0;
  Eigen::MatrixXd H;  ///< stage Hessian in (x, u), (n+m)^2
  Eigen::VectorXd h;  ///< stage linear term
  Eigen::MatrixXd HT; ///< terminal Hessian n^2
  Eigen::VectorXd hT;
  /// stage max-terms: (Ax, Au, b); terminal ones have Au with 0 rows.
  std::vector<TestAffineMax> stage_terms, terminal_terms;
};

inline ocp::Problem make_problem(const ConvexData& d) {
  ocp::Cost stage, terminal;
  stage.set_smooth(std::make_unique<TestQuadratic>(d.H, d.h));
  for (const auto& term : d.stage_terms) stage.add_max_term(term.clone());
  terminal.set_smooth(std::make_unique<TestQuadratic>(d.HT, d.hT));
  for (const auto& term : d.terminal_terms) terminal.add_max_term(term.clone());
  return ocp::Problem(d.T, d.x0, std::make_unique<TestLinear>(d.A, d.B, d.c), std::move(stage),
                      std::move(terminal));
}

/// Random convex linear problem with L1 terms on controls and states, and max-of-affine terms.
/// `strength` scales the non-smooth terms.
inline ConvexData random_convex(std::mt19937& rng, int T, int n, int m, double strength,
                                bool l1_only = false) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.2, 1.0);
  auto randn = [&](int r, int c) {
    Eigen::MatrixXd M(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) M(i, j) = N(rng);
    return M;
  };
  ConvexData d;
  d.T = T;
  d.n = n;
  d.m = m;
  d.A = Eigen::MatrixXd::Identity(n, n) + 0.3 * randn(n, n);
  d.B = randn(n, m);
  d.c = 0.1 * randn(n, 1);
  d.x0 = randn(n, 1);
  const Eigen::MatrixXd L = randn(n + m, n + m);
  d.H = 0.2 * L * L.transpose() / (n + m);
  d.H.bottomRightCorner(m, m) += 0.5 * Eigen::MatrixXd::Identity(m, m);
  d.h = 0.3 * randn(n + m, 1);
  const Eigen::MatrixXd LT = randn(n, n);
  d.HT = LT * LT.transpose() / n + Eigen::MatrixXd::Identity(n, n);
  d.hT = 0.3 * randn(n, 1);
  for (int i = 0; i < m; ++i) d.stage_terms.push_back(*abs_control(n, m, i, strength * U(rng)));
  d.stage_terms.push_back(*abs_state(n, m, 0, strength * U(rng)));
  d.terminal_terms.push_back(*abs_state(n, 0, n - 1, strength * U(rng)));
  if (!l1_only) {
    const int K = 3;
    d.stage_terms.emplace_back(strength * randn(n, K), strength * randn(m, K),
                               strength * randn(K, 1));
    d.terminal_terms.emplace_back(strength * randn(n, K), Eigen::MatrixXd::Zero(0, K),
                                  strength * randn(K, 1));
  }
  return d;
}

}  // namespace tron::solvers::test

namespace tron::solvers::test {

/// The problem of ConvexData in the controls alone (x = Phi u + psi eliminated), built from the
/// data directly (independent of every solver): J(u) = 1/2 u'Hc u + gc'u + c0 + sum_r max_j
/// (P_r(:, j)' u + q_r(j)).
struct Condensed {
  Eigen::MatrixXd Hc;
  Eigen::VectorXd gc;
  double c0 = 0.0;
  std::vector<Eigen::MatrixXd> P;  ///< per max-term occurrence: (mT) x K
  std::vector<Eigen::VectorXd> q;  ///< K

  double value(const Eigen::VectorXd& u) const {
    double v = 0.5 * u.dot(Hc * u) + gc.dot(u) + c0;
    for (std::size_t r = 0; r < P.size(); ++r) v += (P[r].transpose() * u + q[r]).maxCoeff();
    return v;
  }
};

inline Condensed condense(const ConvexData& d) {
  const int T = d.T, n = d.n, m = d.m, N = m * T;
  Condensed c;
  c.Hc = Eigen::MatrixXd::Zero(N, N);
  c.gc = Eigen::VectorXd::Zero(N);
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Zero(n, N);
  Eigen::VectorXd psi = d.x0;
  for (int t = 0; t <= T; ++t) {
    if (t < T) {
      Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n + m, N);
      S.topRows(n) = Phi;
      S.block(n, m * t, m, m).setIdentity();
      Eigen::VectorXd s = Eigen::VectorXd::Zero(n + m);
      s.head(n) = psi;
      c.Hc += S.transpose() * d.H * S;
      c.gc += S.transpose() * (d.H * s + d.h);
      c.c0 += 0.5 * s.dot(d.H * s) + d.h.dot(s);
      for (const auto& term : d.stage_terms) {
        Eigen::MatrixXd G(n + m, term.num_pieces());
        G.topRows(n) = term.Ax();
        G.bottomRows(m) = term.Au();
        c.P.push_back(S.transpose() * G);
        c.q.push_back(term.b() + term.Ax().transpose() * psi);
      }
      Phi = (d.A * Phi).eval();
      Phi.block(0, m * t, n, m) += d.B;
      psi = d.A * psi + d.c;
    } else {
      c.Hc += Phi.transpose() * d.HT * Phi;
      c.gc += Phi.transpose() * (d.HT * psi + d.hT);
      c.c0 += 0.5 * psi.dot(d.HT * psi) + d.hT.dot(psi);
      for (const auto& term : d.terminal_terms) {
        c.P.push_back(Phi.transpose() * term.Ax());
        c.q.push_back(term.b() + term.Ax().transpose() * psi);
      }
    }
  }
  return c;
}

/// Controls of a condensed vector (mT) as m x T.
inline Eigen::MatrixXd as_controls(const Eigen::VectorXd& u, int m, int T) {
  return Eigen::Map<const Eigen::MatrixXd>(u.data(), m, T);
}

}  // namespace tron::solvers::test
