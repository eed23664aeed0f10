// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// TRON for structured non-smooth problems without a time axis (paper Algorithm 1):
//   for k = 1..K: y^k = argmin_y L_{eta^k}(y, theta^{k-1}) by warm-started Newton to
//   |grad L|_inf <= eps^k (eq. 6); theta^k = softmax(log theta^{k-1} + g(y^k) / eta^k) (eq. 5),
// with eta^k non-increasing (fixed, or geometric with a floor) and eps^k -> 0.
#pragma once

#include <Eigen/Core>
#include <iosfwd>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "tron/core/iteration_record.hpp"
#include "tron/core/newton.hpp"
#include "tron/core/schedule.hpp"
#include "tron/core/solve_result.hpp"
#include "tron/core/structured_objective.hpp"

namespace tron::core {

/// Options of TRON (Algorithm 1). The defaults solve convex problems of moderate scaling to a
/// relative objective gap of about 1e-11 (the paper's lasso to 1e-15 in under 100 iterations).
struct TronOptions {
  /// Outer iterations K (dual updates). >= 1.
  int max_iterations = 200;
  /// The eta and inner-tolerance schedule (core/schedule.hpp): eta^1 = 1, times 0.9 per outer
  /// iteration down to 1e-9 (a floor well above 1e-12 / max|g| keeps the smoothed Hessian's
  /// 1/eta curvature within what a Cholesky factorisation resolves); the inner tolerance on
  /// |grad_y L_{eta^k}|_inf from 1e-4, halved per outer iteration down to 1e-12.
  ScheduleOptions schedule{1.0, 0.9, 1e-9, 1e-4, 0.5, 1e-12, 0.0};
  /// Initial duals: empty = uniform (1/K_i for every term); otherwise one weight vector used for
  /// every term (its size must equal every term's number of pieces; entries finite and > 0,
  /// normalised here). Per-term duals: use Tron::solve(y0, theta0).
  Eigen::VectorXd initial_theta;
  /// Stop (kConverged) when the non-smooth stationarity measure at y^k for the duals theta^k
  /// (SmoothedObjective::stationarity) is <= stationarity_tolerance * max(1, |F(y^k)|). On
  /// convex problems the measure tracks the objective gap closely, so the default leaves a
  /// relative gap of about 1e-11. 0 runs all max_iterations. >= 0.
  double stationarity_tolerance = 1e-11;
  /// Wall-time budget of solve() in seconds (> 0; infinity = none).
  double time_limit_s = std::numeric_limits<double>::infinity();
  /// Keep theta after every outer iteration in SolveResult::theta_history.
  bool record_duals = true;
  /// Options of the inner Newton solves (their gradient_tolerance is replaced by eps^k).
  NewtonOptions inner;
  /// Iteration log (null = silent); not owned, must outlive solve(). verbosity >= 2 adds one
  /// line per inner solve.
  std::ostream* log = nullptr;
  int verbosity = 1;
  /// Called after every outer iteration (record 0 included); false stops with kUserStop.
  IterationCallback callback;

  /// Empty when valid, else one line per broken rule (field, value, rule).
  [[nodiscard]] std::string validate() const;
};

class TronWorkspace;

/// TRON on a StructuredObjective, which must outlive the solver.
///
/// Example:
/// \code
///   tron::core::StructuredObjective F(n);
///   F.set_smooth(std::make_unique<tron::core::QuadraticFunction>(H, q, c));
///   F.add_l1(Eigen::VectorXd::Constant(n, 0.1));
///   tron::core::Tron solver(F);
///   tron::core::SolveResult r = solver.solve(Eigen::VectorXd::Zero(n));
///   std::cout << r.brief_report() << "\n";
/// \endcode
class Tron {
 public:
  using Options = TronOptions;

  /// Validates the options and sizes every buffer. Throws std::invalid_argument for invalid
  /// options or an initial_theta whose size differs from a term's number of pieces.
  explicit Tron(const StructuredObjective& objective, Options options = {});
  ~Tron();
  Tron(Tron&&) noexcept;
  Tron& operator=(Tron&&) noexcept;

  /// Runs Algorithm 1 from y0 with the duals of options().initial_theta. Throws
  /// std::invalid_argument when y0 has the wrong size or is not finite; numerical trouble sets
  /// the status and returns the best finite iterate.
  SolveResult solve(const Eigen::Ref<const Eigen::VectorXd>& y0);
  /// Same, from duals theta0 (one vector per term, sizes K_i, entries finite and > 0): a warm
  /// start, e.g. from a previous result's theta.
  SolveResult solve(const Eigen::Ref<const Eigen::VectorXd>& y0,
                    const std::vector<Eigen::VectorXd>& theta0);

  const Options& options() const { return options_; }
  const StructuredObjective& objective() const { return *objective_; }

 private:
  SolveResult run(const Eigen::Ref<const Eigen::VectorXd>& y0);

  const StructuredObjective* objective_;
  Options options_;
  double setup_time_s_ = 0.0;
  std::unique_ptr<TronWorkspace> workspace_;
};

}  // namespace tron::core
