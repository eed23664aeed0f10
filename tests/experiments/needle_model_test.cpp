// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The needle's closed-form SE(3) step against a matrix exponential of the twist computed by
// scaling and squaring, and its autodiff and analytic Jacobians against central differences
// and each other (also at zero rotation, where the series branches are used).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <random>
#include <string>

#include "experiments/needle.hpp"
#include "tron/ocp/autodiff.hpp"
#include "tron/testing/derivative_check.hpp"

namespace tron::experiments {
namespace {

using Mat4 = Eigen::Matrix4d;

// exp(M) by scaling and squaring a 20-term Taylor series: independent of the closed form.
Mat4 expm(const Mat4& M) {
  int squarings = 0;
  double norm = M.lpNorm<Eigen::Infinity>();
  while (norm > 0.1) {
    norm /= 2.0;
    ++squarings;
  }
  const Mat4 S = M / std::pow(2.0, squarings);
  Mat4 term = Mat4::Identity(), sum = Mat4::Identity();
  for (int k = 1; k <= 20; ++k) {
    term = term * S / k;
    sum += term;
  }
  for (int i = 0; i < squarings; ++i) sum = sum * sum;
  return sum;
}

Eigen::Matrix3d rotation(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
}

Mat4 pose(const Eigen::Matrix<double, 6, 1>& x) {
  Mat4 X = Mat4::Identity();
  X.topLeftCorner<3, 3>() = rotation(x.tail<3>());
  X.topRightCorner<3, 1>() = x.head<3>();
  return X;
}

Mat4 twist(const Eigen::Vector3d& u) {
  const double v = u(0), w = u(1), k = u(2);
  Mat4 U = Mat4::Zero();
  // Angular (v k, 0, w): skew matrix; linear (0, 0, v).
  U(0, 1) = -w;
  U(1, 0) = w;
  U(1, 2) = -v * k;
  U(2, 1) = v * k;
  U(2, 3) = v;
  return U;
}

Eigen::Matrix<double, 6, 1> step(const NeedleModel& model,
                                 const Eigen::Matrix<double, 6, 1>& x,
                                 const Eigen::Vector3d& u) {
  Eigen::Matrix<double, 6, 1> next;
  model(x, u, next);
  return next;
}

std::vector<std::pair<Eigen::Matrix<double, 6, 1>, Eigen::Vector3d>> sample_points() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<std::pair<Eigen::Matrix<double, 6, 1>, Eigen::Vector3d>> points;
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
  x(2) = -2.8;
  points.push_back({x, Eigen::Vector3d(0.45, 0.0, 0.0)});  // the task's start: no rotation
  points.push_back({x, Eigen::Vector3d(0.9, 1e-7, 1.0)});  // tiny spin
  for (int i = 0; i < 20; ++i) {
    Eigen::Matrix<double, 6, 1> xi;
    for (int j = 0; j < 6; ++j) xi(j) = 2.0 * unit(rng);
    if (i % 4 == 0) xi.tail<3>() *= 1e-3;  // near-zero rotations (series branch)
    const Eigen::Vector3d ui(1.0 + unit(rng), 3.0 * unit(rng), 2.0 * unit(rng));
    points.push_back({xi, ui});
  }
  return points;
}

// fx, fu (the Jacobians of the step at (x, u)) against central differences of the step.
void expect_jacobians_match_differences(const NeedleModel& model,
                                        const Eigen::Matrix<double, 6, 1>& x,
                                        const Eigen::Vector3d& u,
                                        const Eigen::MatrixXd& fx,
                                        const Eigen::MatrixXd& fu) {
  const Eigen::VectorXd xd = x, ud = u;
  auto fx_check = testing::check_jacobian(
      [&](const Eigen::VectorXd& xv) { return Eigen::VectorXd(step(model, xv, u)); }, fx, xd,
      "fx");
  auto fu_check = testing::check_jacobian(
      [&](const Eigen::VectorXd& uv) { return Eigen::VectorXd(step(model, x, uv)); }, fu, ud,
      "fu");
  EXPECT_TRUE(fx_check.ok) << fx_check.log;
  EXPECT_TRUE(fu_check.ok) << fu_check.log;
}

// A random multiplier lambda (entries in [-20, 20]).
Eigen::Matrix<double, 6, 1> random_lambda(std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::Matrix<double, 6, 1> lambda;
  for (int i = 0; i < 6; ++i) lambda(i) = 20.0 * unit(rng);
  return lambda;
}

// The second-order term sum_i lambda_i d2F_i at (x, u) (blocks hxx, hux, huu) against central
// differences of J(z)' lambda, J = [fx fu] the analytic Jacobians.
void expect_second_order_matches_differences(const NeedleModel& model,
                                             const Eigen::Matrix<double, 6, 1>& x,
                                             const Eigen::Vector3d& u,
                                             const Eigen::Matrix<double, 6, 1>& lambda,
                                             const Eigen::Matrix<double, 6, 6>& hxx,
                                             const Eigen::Matrix<double, 3, 6>& hux,
                                             const Eigen::Matrix3d& huu,
                                             const std::string& where) {
  Eigen::Matrix<double, 9, 9> H;
  H << hxx, hux.transpose(), hux, huu;
  const auto gradient = [&](const Eigen::VectorXd& z) {
    Eigen::Matrix<double, 6, 1> next;
    Eigen::Matrix<double, 6, 6> fx;
    Eigen::Matrix<double, 6, 3> fu;
    model.linearize(z.head<6>(), z.tail<3>(), next, fx, fu);
    Eigen::VectorXd g(9);
    g << fx.transpose() * lambda, fu.transpose() * lambda;
    return g;
  };
  Eigen::VectorXd z(9);
  z << x, u;
  testing::DerivativeCheckOptions options;
  options.tolerance = 1e-6;
  auto check = testing::check_hessian_from_gradient(gradient, H, z, "lambda'F", options);
  EXPECT_TRUE(check.ok) << where << "\n" << check.log;
}

TEST(NeedleModel, StepEqualsMatrixExponentialOfTheTwist) {
  const NeedleModel model;
  for (const auto& [x, u] : sample_points()) {
    const Mat4 expected = pose(x) * expm(twist(u) * model.dt);
    const Eigen::Matrix<double, 6, 1> next = step(model, x, u);
    const Mat4 got = pose(next);
    EXPECT_LT((got - expected).lpNorm<Eigen::Infinity>(), 1e-12)
        << "x = " << x.transpose() << ", u = " << u.transpose();
    EXPECT_LE(next.tail<3>().norm(), M_PI + 1e-12);  // rotation vector angle in [0, pi]
  }
}

TEST(NeedleModel, LongRolloutMatchesMatrixExponentials) {
  const NeedleModel model;
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
  x(2) = -2.8;
  Mat4 X = pose(x);
  for (int t = 0; t < 100; ++t) {
    const Eigen::Vector3d u(0.9, 2.0 * std::sin(0.1 * t), 1.0);  // spins past angle pi
    x = step(model, x, u);
    X = X * expm(twist(u) * model.dt);
  }
  EXPECT_LT((pose(x) - X).lpNorm<Eigen::Infinity>(), 1e-10);
}

TEST(NeedleModel, JacobiansMatchCentralDifferences) {
  const NeedleModel model;
  const auto dynamics_ptr = ocp::make_autodiff_dynamics<6, 3>(model);
  const ocp::Dynamics& dynamics = *dynamics_ptr;
  for (const auto& [x, u] : sample_points()) {
    Eigen::VectorXd next(6);
    Eigen::MatrixXd fx(6, 6), fu(6, 3);
    dynamics.linearize(0, x, u, next, fx, fu);
    EXPECT_LT((next - step(model, x, u)).norm(), 1e-15);
    expect_jacobians_match_differences(model, x, u, fx, fu);
  }
}

// The closed-form Jacobians of NeedleModel::linearize (through NeedleDynamics, as the solvers
// call them) against central differences of the step and against automatic differentiation.
TEST(NeedleModel, AnalyticJacobiansMatchDifferencesAndAutodiff) {
  const NeedleModel model;
  const NeedleDynamics analytic(model);
  const auto autodiff = ocp::make_autodiff_dynamics<6, 3>(model);
  auto points = sample_points();
  // Rotations near the identity on both sides of the series switch (th^2 = 1e-2), a large
  // step rotation, and a state whose rotation vector is longer than pi.
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
  x.tail<3>() << 0.0999, 0.0, 0.0;
  points.push_back({x, Eigen::Vector3d(0.9, 0.0, 1.001)});
  points.push_back({x, Eigen::Vector3d(0.9, 1.0001, 0.0)});
  x.tail<3>() << 0.06, -0.08, 0.0;
  points.push_back({x, Eigen::Vector3d(1.0, 0.99, 0.2)});
  x.tail<3>() << 2.0, -2.0, 1.5;
  points.push_back({x, Eigen::Vector3d(1.5, 10.0, -3.0)});
  int compared = 0;
  for (const auto& [xp, up] : points) {
    Eigen::VectorXd next(6), next_ad(6);
    Eigen::MatrixXd fx(6, 6), fu(6, 3), fx_ad(6, 6), fu_ad(6, 3);
    analytic.linearize(0, xp, up, next, fx, fu);
    autodiff->linearize(0, xp, up, next_ad, fx_ad, fu_ad);
    EXPECT_EQ((next - step(model, xp, up)).norm(), 0.0);
    Eigen::VectorXd stepped(6);
    analytic.step(0, xp, up, stepped);
    EXPECT_EQ((stepped - next).norm(), 0.0);
    // Near the angle pi of r' the log map's Jacobian grows like 1/sin: compare relatively.
    const double scale = std::max(1.0, fx_ad.lpNorm<Eigen::Infinity>());
    EXPECT_LT((fx - fx_ad).lpNorm<Eigen::Infinity>(), 1e-11 * scale)
        << "x = " << xp.transpose() << ", u = " << up.transpose() << "\n" << fx << "\n" << fx_ad;
    EXPECT_LT((fu - fu_ad).lpNorm<Eigen::Infinity>(), 1e-11 * scale)
        << "x = " << xp.transpose() << ", u = " << up.transpose() << "\n" << fu << "\n" << fu_ad;
    expect_jacobians_match_differences(model, xp, up, fx, fu);
    ++compared;
  }
  EXPECT_EQ(compared, 26);
}

// sum_i lambda_i d2F_i against central differences of the analytic Jacobians, J(z)' lambda.
TEST(NeedleModel, SecondOrderTermMatchesDifferencesOfTheJacobians) {
  const NeedleModel model;
  std::mt19937 rng(11);
  int compared = 0;
  for (const auto& [x, u] : sample_points()) {
    const Eigen::Matrix<double, 6, 1> lambda = random_lambda(rng);
    Eigen::Matrix<double, 6, 6> hxx = Eigen::Matrix<double, 6, 6>::Identity();
    Eigen::Matrix<double, 3, 6> hux = Eigen::Matrix<double, 3, 6>::Zero();
    Eigen::Matrix3d huu = Eigen::Matrix3d::Zero();
    model.add_second_order(x, u, lambda, hxx, hux, huu);
    hxx -= Eigen::Matrix<double, 6, 6>::Identity();  // it adds
    expect_second_order_matches_differences(model, x, u, lambda, hxx, hux, huu, "");
    ++compared;
  }
  EXPECT_EQ(compared, 22);
}

// The closed-form second-order term against the autodiff reference and against central
// differences of the analytic Jacobians, at the sample points plus points on both sides of
// every series switch (|r|^2, the step's angle^2 and |r'|'s quaternion ratio at 1e-2) and a
// large rotation; through NeedleDynamics (the solvers' path) it must add the same.
TEST(NeedleModel, AnalyticSecondOrderMatchesReferenceAndDifferences) {
  const NeedleModel model;
  const NeedleDynamics dynamics(model);
  EXPECT_TRUE(dynamics.has_second_order());
  auto points = sample_points();
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
  for (double r2 : {1e-2 * (1 - 1e-7), 1e-2 * (1 + 1e-7)}) {
    x.tail<3>() << std::sqrt(r2), 0.0, 0.0;
    points.push_back({x, Eigen::Vector3d(0.9, 0.3, 0.5)});
    x.tail<3>().setZero();
    // Step angle^2 = (v k dt)^2 + (w dt)^2 = r2.
    points.push_back({x, Eigen::Vector3d(1.0, 0.0, std::sqrt(r2) / model.dt)});
    points.push_back({x, Eigen::Vector3d(0.7, std::sqrt(r2) / model.dt, 0.0)});
  }
  // |r'| with tan(|r'|/2)^2 = 1e-2 on both sides (the Log's series switch).
  for (double f : {1.0 - 1e-7, 1.0 + 1e-7}) {
    x.tail<3>() << 2.0 * std::atan(0.1 * f), 0.0, 0.0;
    points.push_back({x, Eigen::Vector3d(0.5, 0.0, 0.0)});
  }
  x.tail<3>() << 2.0, -2.0, 1.5;
  points.push_back({x, Eigen::Vector3d(1.5, 10.0, -3.0)});
  std::mt19937 rng(13);
  int compared = 0;
  for (const auto& [xp, up] : points) {
    const Eigen::Matrix<double, 6, 1> lambda = random_lambda(rng);
    Eigen::Matrix<double, 6, 6> hxx = Eigen::Matrix<double, 6, 6>::Identity(), hxx_ref = hxx;
    Eigen::Matrix<double, 3, 6> hux = Eigen::Matrix<double, 3, 6>::Constant(2.0), hux_ref = hux;
    Eigen::Matrix3d huu = Eigen::Matrix3d::Constant(-1.0), huu_ref = huu;
    model.add_second_order_analytic(xp, up, lambda, hxx, hux, huu);
    model.add_second_order(xp, up, lambda, hxx_ref, hux_ref, huu_ref);
    const double scale = std::max({1.0, hxx_ref.lpNorm<Eigen::Infinity>(),
                                   hux_ref.lpNorm<Eigen::Infinity>(),
                                   huu_ref.lpNorm<Eigen::Infinity>()});
    const std::string where = "x = " + ::testing::PrintToString(xp.transpose().eval()) +
                              ", u = " + ::testing::PrintToString(up.transpose().eval());
    EXPECT_LT((hxx - hxx_ref).lpNorm<Eigen::Infinity>(), 1e-10 * scale)
        << where << "\n" << hxx << "\n" << hxx_ref;
    EXPECT_LT((hux - hux_ref).lpNorm<Eigen::Infinity>(), 1e-10 * scale)
        << where << "\n" << hux << "\n" << hux_ref;
    EXPECT_LT((huu - huu_ref).lpNorm<Eigen::Infinity>(), 1e-10 * scale)
        << where << "\n" << huu << "\n" << huu_ref;
    // Exactly symmetric where the blocks are square.
    EXPECT_EQ((hxx - hxx.transpose()).lpNorm<Eigen::Infinity>(), 0.0);
    EXPECT_EQ((huu - huu.transpose()).lpNorm<Eigen::Infinity>(), 0.0);

    // Central differences of J(z)' lambda, J = [fx fu] the analytic Jacobians.
    hxx -= Eigen::Matrix<double, 6, 6>::Identity();
    hux -= Eigen::Matrix<double, 3, 6>::Constant(2.0);
    huu -= Eigen::Matrix3d::Constant(-1.0);
    expect_second_order_matches_differences(model, xp, up, lambda, hxx, hux, huu, where);

    // Through the Dynamics interface, into runtime-size blocks (added to what is there).
    Eigen::MatrixXd qxx = Eigen::MatrixXd::Ones(6, 6), qux = Eigen::MatrixXd::Ones(3, 6),
                    quu = Eigen::MatrixXd::Ones(3, 3);
    dynamics.add_second_order(0, xp, up, lambda, qxx, qux, quu);
    EXPECT_LT((qxx - Eigen::MatrixXd::Ones(6, 6) - hxx).lpNorm<Eigen::Infinity>(), 1e-14 * scale);
    EXPECT_LT((qux - Eigen::MatrixXd::Ones(3, 6) - hux).lpNorm<Eigen::Infinity>(), 1e-14 * scale);
    EXPECT_LT((quu - Eigen::MatrixXd::Ones(3, 3) - huu).lpNorm<Eigen::Infinity>(), 1e-14 * scale);
    ++compared;
  }
  EXPECT_EQ(compared, 22 + 6 + 2 + 1);
}

TEST(NeedleModel, TaskUsesAnalyticJacobiansUnlessAskedForAutodiff) {
  NeedleTask task;
  Eigen::VectorXd x(6);
  x << 0.3, -0.7, 1.9, 0.2, -0.4, 0.1;
  const Eigen::Vector3d u(0.8, 0.3, 0.9);
  Eigen::VectorXd next(6), next_ad(6);
  Eigen::MatrixXd fx(6, 6), fu(6, 3), fx_ad(6, 6), fu_ad(6, 3);
  const ocp::Problem analytic = task.problem();
  EXPECT_NE(dynamic_cast<const NeedleDynamics*>(&analytic.dynamics()), nullptr);
  analytic.dynamics().linearize(0, x, u, next, fx, fu);
  task.analytic_jacobians = false;
  const ocp::Problem autodiff = task.problem();
  EXPECT_EQ(dynamic_cast<const NeedleDynamics*>(&autodiff.dynamics()), nullptr);
  autodiff.dynamics().linearize(0, x, u, next_ad, fx_ad, fu_ad);
  EXPECT_EQ((next - next_ad).norm(), 0.0);
  EXPECT_LT((fx - fx_ad).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_LT((fu - fu_ad).lpNorm<Eigen::Infinity>(), 1e-12);
}

TEST(NeedleModel, SeriesAndClosedFormsAgreeAtTheirSwitch) {
  // Both sides of the a^2 = 1e-2 switch of the half-angle and left-Jacobian coefficients.
  for (double a2 : {1e-2 * (1 - 1e-9), 1e-2 * (1 + 1e-9)}) {
    double s, c, b, cc;
    detail::half_angle<double>(a2, s, c);
    detail::left_jacobian_coefficients<double>(a2, b, cc);
    const double a = std::sqrt(a2);
    EXPECT_NEAR(s, std::sin(a / 2) / a, 1e-15);
    EXPECT_NEAR(c, std::cos(a / 2), 1e-15);
    EXPECT_NEAR(b, (1 - std::cos(a)) / a2, 1e-12);
    EXPECT_NEAR(cc, (a - std::sin(a)) / (a2 * a), 1e-11);
  }
}

}  // namespace
}  // namespace tron::experiments
