// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Shared pieces of the numerical stress tests: small problems with closed-form optima (a scalar
// LQ problem solved by its Riccati recursion, a one-step problem with an L1 term solved by soft
// thresholding) and the consistency check every returned result must pass.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "tron/core/status.hpp"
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

}  // namespace tron::robustness
