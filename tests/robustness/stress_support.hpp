// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Shared pieces of the numerical stress tests: small problems with closed-form optima (a scalar
// LQ problem solved by its Riccati recursion, a one-step problem with an L1 term solved by soft
// thresholding, exactly tied pieces, every weight zero, dynamics that overflow) and the checks
// every returned result must pass, shared by the iLQR and TRON-iLQR stress tests.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include "tron/core/iteration_record.hpp"
#include "tron/core/status.hpp"
#include "tron/ocp/autodiff.hpp"
#include "tron/ocp/cost.hpp"
#include "tron/ocp/linear_dynamics.hpp"
#include "tron/ocp/max_terms.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/ocp/quadratic_cost.hpp"
#include "tron/solvers/trajectory_result.hpp"

namespace tron::robustness {

inline Eigen::MatrixXd scalar(double v) { return Eigen::MatrixXd::Constant(1, 1, v); }

/// Scalar problem x+ = a x + b u, stage q x^2 + r u^2 + w |u|, terminal qf x^2 (the format's
/// convention, no 1/2).
inline ocp::Problem scalar_problem(int horizon, double x0, double a, double b, double q, double r,
                                   double w, double qf) {
  ocp::Cost stage;
  stage.set_smooth(std::make_unique<ocp::QuadraticCost>(scalar(q), scalar(r)));
  if (w != 0.0) stage.add_max_term(ocp::abs_control(0, w));
  ocp::Cost terminal;
  terminal.set_smooth(std::make_unique<ocp::QuadraticCost>(scalar(qf)));
  return ocp::Problem(horizon, Eigen::VectorXd::Constant(1, x0),
                      std::make_unique<ocp::LinearDynamics>(scalar(a), scalar(b)),
                      std::move(stage), std::move(terminal));
}

/// Optimal value of the scalar LQ problem (w = 0) by the Riccati recursion on the value
/// function V_t(x) = p_t x^2: p_T = qf, p_t = q + a^2 p r / (r + b^2 p) (with p = p_{t+1}).
/// Independent of the solvers: it never forms a trajectory.
inline double scalar_lq_optimum(int horizon, double x0, double a, double b, double q, double r,
                                double qf) {
  double p = qf;
  for (int t = horizon - 1; t >= 0; --t) p = q + a * a * p * r / (r + b * b * p);
  return p * x0 * x0;
}

/// Closed-form optimum of the one-step problem min_u q x0^2 + r u^2 + w|u| + qf (a x0 + b u)^2:
/// the soft-thresholded least-squares step. Returns (u*, J*).
inline std::pair<double, double> one_step_l1_optimum(double x0, double a, double b, double q,
                                                     double r, double w, double qf) {
  const double slope = 2.0 * qf * b * a * x0;  // d/du of the smooth part at u = 0
  const double curvature = 2.0 * (r + qf * b * b);
  double u = 0.0;
  if (slope > w) u = -(slope - w) / curvature;
  if (slope < -w) u = -(slope + w) / curvature;
  const double x1 = a * x0 + b * u;
  return {u, q * x0 * x0 + r * u * u + w * std::abs(u) + qf * x1 * x1};
}

/// Relative difference |a - b| / max(1, |b|) (b the truth).
inline double relative_gap(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

/// What every returned result must satisfy whatever its status: usable, sized, a finite
/// trajectory that is the rollout of its controls, and a reported objective equal to the true
/// objective recomputed from the controls (relative 1e-9), never worse than the initial guess.
inline void expect_consistent(const ocp::Problem& problem, const solvers::TrajectoryResult& r) {
  SCOPED_TRACE(r.brief_report());
  ASSERT_NE(r.status, core::Status::kNotRun);
  ASSERT_TRUE(r.usable());
  ASSERT_EQ(r.u.rows(), problem.control_dim());
  ASSERT_EQ(r.u.cols(), problem.horizon());
  ASSERT_EQ(r.x.rows(), problem.state_dim());
  ASSERT_EQ(r.x.cols(), problem.horizon() + 1);
  ASSERT_TRUE(std::isfinite(r.objective)) << r.objective;
  ASSERT_TRUE(r.u.allFinite());
  ASSERT_TRUE(r.x.allFinite());
  ocp::StateTrajectory x;
  ASSERT_TRUE(problem.rollout(r.u, x));
  EXPECT_LE((x - r.x).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, x.cwiseAbs().maxCoeff()));
  const double recomputed = problem.objective(r.u);
  EXPECT_LE(std::abs(recomputed - r.objective), 1e-9 * std::max(1.0, std::abs(recomputed)))
      << "reported " << r.objective << ", recomputed " << recomputed;
  if (std::isfinite(r.initial_objective)) {
    EXPECT_LE(r.objective, r.initial_objective + 1e-12 * std::max(1.0, std::abs(r.initial_objective)));
  }
  EXPECT_FALSE(r.message.empty());
}

/// A status that says the solve ended on its own terms (not a failure).
inline bool ended_normally(core::Status s) {
  return s == core::Status::kConverged || s == core::Status::kMaxIterations ||
         s == core::Status::kLineSearchFailed;
}

/// One step from x0 = 2 with x+ = x + u, stage x^2 + u^2 plus the max-terms
/// max(w u, w u, -w u, -w u) = w|u| and max(1.5, 1.5, 1.5) = 1.5, whose pieces tie exactly
/// everywhere (all four at u = 0), and terminal x^2. Its optimum is tied_pieces_optimum(w).
inline ocp::Problem tied_pieces_problem(double w) {
  ocp::Cost stage;
  stage.set_smooth(std::make_unique<ocp::QuadraticCost>(scalar(1.0), scalar(1.0)));
  Eigen::MatrixXd au(1, 4);
  au << w, w, -w, -w;
  stage.add_max_term(
      std::make_unique<ocp::AffineMaxTerm>(Eigen::MatrixXd(0, 4), au, Eigen::VectorXd::Zero(4)));
  stage.add_max_term(std::make_unique<ocp::AffineMaxTerm>(
      Eigen::MatrixXd(0, 3), Eigen::MatrixXd(0, 3), Eigen::VectorXd::Constant(3, 1.5)));
  ocp::Cost terminal;
  terminal.set_smooth(std::make_unique<ocp::QuadraticCost>(scalar(1.0)));
  return ocp::Problem(1, Eigen::VectorXd::Constant(1, 2.0),
                      std::make_unique<ocp::LinearDynamics>(scalar(1.0), scalar(1.0)),
                      std::move(stage), std::move(terminal));
}

/// The optimum of tied_pieces_problem(w): the soft-thresholding one plus the constant 1.5.
inline double tied_pieces_optimum(double w) {
  return one_step_l1_optimum(2.0, 1.0, 1.0, 1.0, 1.0, w, 1.0).second + 1.5;
}

/// x+ = x^2 + u: doubly exponential growth once |x| > 1; every rollout from x0 = 2 overflows.
struct Squaring {
  template <class S>
  void operator()(const Eigen::Matrix<S, 1, 1>& x, const Eigen::Matrix<S, 1, 1>& u,
                  Eigen::Matrix<S, 1, 1>& next) const {
    next[0] = x[0] * x[0] + u[0];
  }
};

/// Squaring dynamics over T steps from x0, stage 1e-3 (u^2 + |u|), terminal (x_T - target)^2.
inline ocp::Problem squaring_problem(double x0, int T, double target) {
  ocp::Cost stage;
  stage.set_smooth(std::make_unique<ocp::QuadraticCost>(scalar(0.0), scalar(1e-3)));
  stage.add_max_term(ocp::abs_control(0, 1e-3));
  ocp::Cost terminal;
  auto final_cost = std::make_unique<ocp::QuadraticCost>(scalar(1.0));
  final_cost->set_state_reference(Eigen::VectorXd::Constant(1, target));
  terminal.set_smooth(std::move(final_cost));
  return ocp::Problem(T, Eigen::VectorXd::Constant(1, x0),
                      std::make_unique<ocp::AutoDiffDynamics<Squaring, 1, 1>>(),
                      std::move(stage), std::move(terminal));
}

/// What a solve whose initial rollout overflows must return: no finite iterate exists, so the
/// status says numerical_error, with a message, and the objective is +inf (never NaN, never a
/// finite number passed off).
inline void expect_overflow_reported(const solvers::TrajectoryResult& r) {
  EXPECT_EQ(r.status, core::Status::kNumericalError) << r.message;
  EXPECT_FALSE(std::isnan(r.objective));
  EXPECT_EQ(r.objective, std::numeric_limits<double>::infinity());
  EXPECT_FALSE(r.message.empty());
}

/// A limit (iterations, time, callback) stopped the solve: a consistent partial result with
/// that status.
inline void expect_partial_result(const ocp::Problem& problem, const solvers::TrajectoryResult& r,
                                  core::Status expected) {
  expect_consistent(problem, r);
  EXPECT_EQ(r.status, expected) << r.message;
}

/// An iteration callback (how SIGINT reaches a solver) that counts its calls in `*calls` and
/// stops the solve after the row of iteration `last`.
inline core::IterationCallback stop_after(int last, int* calls) {
  return [last, calls](const core::IterationRecord& record) {
    ++*calls;
    return record.iteration < last;
  };
}

}  // namespace tron::robustness
