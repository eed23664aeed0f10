// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// TronIlqrOptions::skip_certificates: the dual checks are computed only where they can stop
// the solve. The iterates and the stop must be those of checks at every iteration, every stop
// must be certified (the gap recomputed here from an independent certificate of the returned
// iterate and against a dense optimum), and the returned iterate always has its own checks,
// however the solve ends.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "solvers/dense_convex_solver.hpp"
#include "solvers/satellite_problem.hpp"
#include "solvers/test_models.hpp"
#include "tron/solvers/lq_certificate.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace tron::solvers {
namespace {

TrajectoryResult solve_with(const ocp::Problem& problem, TronIlqrOptions o, bool skip,
                            const Eigen::MatrixXd& u0) {
  o.skip_certificates = skip;
  TronIlqr tron(problem, o);
  return tron.solve(u0);
}

// The certificate of the returned iterate, computed by a fresh LqCertificate: its bound is a
// lower bound on the optimum, so the reported bound must be at least it (the best of the
// bounds computed) and the reported stationarity must be its own.
void expect_own_checks(const ocp::Problem& problem, const TrajectoryResult& r) {
  LqCertificate independent(problem);
  const DualCheck c = independent.evaluate(r.duals, r.x, r.u, true);
  const double scale = std::max(1.0, std::abs(r.objective));
  ASSERT_TRUE(std::isfinite(c.lower_bound));
  EXPECT_GE(r.lower_bound, c.lower_bound - 1e-12 * scale) << r.full_report();
  EXPECT_NEAR(r.stationarity, std::max(c.gradient_norm, c.complementarity),
              1e-9 * std::max(1.0, r.stationarity));
  EXPECT_NEAR(r.complementarity, c.complementarity, 1e-9 * std::max(1.0, r.complementarity));
  // The reported gap is the returned objective's against the reported bound.
  const double gap = (r.objective - r.lower_bound) / std::max(std::abs(r.objective), r.cost_scale);
  EXPECT_NEAR(r.gap, std::max(gap, 0.0), 1e-12);
}

TEST(TronCertificateSkip, RandomConvexProblemsStopCertifiedAtTheSameIterate) {
  int skipped = 0;
  for (double strength : {0.1, 1.0, 10.0}) {
    for (int seed = 0; seed < 3; ++seed) {
      std::mt19937 rng(1000 + 100 * seed + static_cast<int>(strength * 10));
      const int T = 6 + seed, n = 2 + seed % 2, m = 1 + seed % 2;
      const test::ConvexData d = test::random_convex(rng, T, n, m, strength, seed % 2 == 1);
      const test::DenseOptimum truth = test::solve_dense(test::condense(d));
      const double scale = std::max(1.0, std::abs(truth.upper));
      ASSERT_LE(truth.upper - truth.lower, 1e-9 * scale) << "reference not converged";
      const ocp::Problem problem = test::make_problem(d);
      const Eigen::MatrixXd u0 = Eigen::MatrixXd::Zero(m, T);
      const TrajectoryResult every = solve_with(problem, {}, false, u0);
      const TrajectoryResult lazy = solve_with(problem, {}, true, u0);
      // Same iterates (the checks do not feed back into them) and the same stop.
      EXPECT_EQ(lazy.status, every.status) << lazy.message;
      EXPECT_EQ(lazy.iterations, every.iterations);
      EXPECT_EQ(lazy.inner_iterations, every.inner_iterations);
      EXPECT_EQ(lazy.best_iteration, every.best_iteration);
      EXPECT_EQ(lazy.objective, every.objective);
      EXPECT_EQ(every.certificates, every.iterations + 1);
      EXPECT_LE(lazy.certificates, every.certificates);
      EXPECT_GE(lazy.certificates, 1);
      skipped += every.certificates - lazy.certificates;
      // Certified: the bound is below the dense optimum and the gap is within tolerance.
      EXPECT_EQ(lazy.status, core::Status::kConverged) << lazy.message;
      EXPECT_LE(lazy.lower_bound, truth.upper + 1e-12 * scale);
      EXPECT_LE(lazy.gap, TronIlqrOptions{}.gap_tolerance);
      EXPECT_LE((lazy.objective - truth.lower) / scale, 1e-6) << lazy.full_report();
      for (const auto& row : lazy.history) EXPECT_LE(row.lower_bound, truth.upper + 1e-12 * scale);
      expect_own_checks(problem, lazy);
    }
  }
  EXPECT_GT(skipped, 0) << "no certificate was skipped on any problem";
}

TEST(TronCertificateSkip, SatelliteComputesFewCertificates) {
  const ocp::Problem problem = test::satellite_problem();
  const test::Condensed c = test::condense(test::satellite_data());
  const Eigen::MatrixXd u0 = Eigen::MatrixXd::Ones(3, 100);
  const TrajectoryResult every = solve_with(problem, {}, false, u0);
  const TrajectoryResult lazy = solve_with(problem, {}, true, u0);
  ASSERT_EQ(lazy.status, core::Status::kConverged) << lazy.message;
  EXPECT_EQ(lazy.iterations, every.iterations);
  EXPECT_EQ(lazy.objective, every.objective);
  EXPECT_EQ(lazy.lower_bound, every.lower_bound);  // the stopping iteration's bound decides
  EXPECT_LT(2 * lazy.certificates, every.certificates) << lazy.full_report();
  expect_own_checks(problem, lazy);
  // Independently of the certificate: the condensed objective (which rounds at about 1e-7
  // relative on this ill-conditioned task) agrees, and the bound is not above it.
  const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(lazy.u.data(), 300);
  EXPECT_NEAR(c.value(u), lazy.objective, 1e-6 * lazy.objective);
  EXPECT_LE(lazy.lower_bound, c.value(u) * (1.0 + 1e-6));
}

// Stopped early (iteration cap, callback): no certificate could stop the solve, so the loop
// computed none after row 0's; the returned iterate's checks are computed at the end.
TEST(TronCertificateSkip, EarlyStopsStillCertifyTheReturnedIterate) {
  const ocp::Problem problem = test::satellite_problem();
  const Eigen::MatrixXd u0 = Eigen::MatrixXd::Ones(3, 100);
  TronIlqrOptions o;
  o.max_iterations = 4;
  const TrajectoryResult capped = solve_with(problem, o, true, u0);
  EXPECT_EQ(capped.status, core::Status::kMaxIterations);
  EXPECT_GE(capped.certificates, 1);
  EXPECT_TRUE(std::isfinite(capped.lower_bound));
  EXPECT_TRUE(std::isfinite(capped.stationarity));
  expect_own_checks(problem, capped);
  const TrajectoryResult capped_every = solve_with(problem, o, false, u0);
  EXPECT_EQ(capped.objective, capped_every.objective);
  // Every bound is valid, so the capped bound is below the optimum's objective.
  const TrajectoryResult full = solve_with(problem, {}, true, u0);
  EXPECT_LE(capped.lower_bound, full.objective);

  int calls = 0;
  o = TronIlqrOptions{};
  o.callback = [&](const core::IterationRecord&) { return ++calls < 3; };
  const TrajectoryResult stopped = solve_with(problem, o, true, u0);
  EXPECT_EQ(stopped.status, core::Status::kUserStop);
  expect_own_checks(problem, stopped);
}

// A gap tolerance of 0 disables the gap stop: no check can stop a certified solve then, and
// only the returned iterate's is computed.
TEST(TronCertificateSkip, DisabledGapStopComputesOnlyTheReturnedIteratesCertificate) {
  std::mt19937 rng(7);
  const test::ConvexData d = test::random_convex(rng, 8, 3, 2, 1.0);
  const ocp::Problem problem = test::make_problem(d);
  TronIlqrOptions o;
  o.gap_tolerance = 0.0;
  o.max_iterations = 12;
  const TrajectoryResult r = solve_with(problem, o, true, Eigen::MatrixXd::Zero(2, 8));
  EXPECT_EQ(r.status, core::Status::kMaxIterations);
  EXPECT_EQ(r.certificates, 1);
  expect_own_checks(problem, r);
  const test::DenseOptimum truth = test::solve_dense(test::condense(d));
  EXPECT_LE(r.lower_bound, truth.upper + 1e-12 * std::max(1.0, std::abs(truth.upper)));
}

// A nonlinear problem (no certificate): the stationarity checks are skipped while the
// complementarity alone exceeds the tolerance; the stop is the same.
TEST(TronCertificateSkip, UncertifiedStationarityStopIsUnchanged) {
  const int T = 30, n = 3, m = 2;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n + m, n + m);
  H.bottomRightCorner(m, m) = 0.1 * Eigen::MatrixXd::Identity(m, m);
  const Eigen::Vector3d goal(1.0, 0.6, 0.0);
  const Eigen::MatrixXd HT = 100.0 * Eigen::MatrixXd::Identity(n, n);
  ocp::Cost stage, terminal;
  stage.set_smooth(std::make_unique<test::TestQuadratic>(H, Eigen::VectorXd::Zero(n + m)));
  stage.add_max_term(test::abs_control(n, m, 0, 0.3));
  stage.add_max_term(test::abs_control(n, m, 1, 0.3));
  terminal.set_smooth(
      std::make_unique<test::TestQuadratic>(HT, -HT * goal, 0.5 * goal.dot(HT * goal)));
  const ocp::Problem problem(T, Eigen::Vector3d::Zero(), std::make_unique<test::TestUnicycle>(0.1),
                             std::move(stage), std::move(terminal));
  const Eigen::MatrixXd u0 = Eigen::MatrixXd::Constant(m, T, 0.2);
  const TrajectoryResult every = solve_with(problem, {}, false, u0);
  const TrajectoryResult lazy = solve_with(problem, {}, true, u0);
  ASSERT_EQ(every.status, core::Status::kConverged) << every.message;
  EXPECT_EQ(lazy.status, every.status) << lazy.message;
  EXPECT_EQ(lazy.iterations, every.iterations);
  EXPECT_EQ(lazy.objective, every.objective);
  EXPECT_EQ(lazy.stationarity, every.stationarity);
  EXPECT_LE(lazy.stationarity, TronIlqrOptions{}.stationarity_tolerance);
  EXPECT_EQ(lazy.certificates, 0);  // nothing to certify
  EXPECT_TRUE(std::isnan(lazy.lower_bound));
}

}  // namespace
}  // namespace tron::solvers
