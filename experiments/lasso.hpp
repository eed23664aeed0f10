// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The paper's lasso experiment (Sec. 6.1, Fig. 2; EXPERIMENTS.md section 1):
// F(w) = (1/N)|Xw - y|^2 + 0.05|w|_1 on the in-repo data (N = 1000, 2 features), written as
// f + sum_i max(0.05 w_i, -0.05 w_i), solved from w = (0.01, 0.01) by TRON (duals 0.5,
// eta_0 = 1, eta_{k+1} = 0.9 eta_k), Newton on F (Armijo 0.2, halving) and the subgradient
// method (step 5e-4 / sqrt(k + 1)), 100 iterations each.
#pragma once

#include <Eigen/Core>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/registry.hpp"
#include "tron/core/solve_result.hpp"
#include "tron/core/structured_objective.hpp"

namespace tron::experiments {

/// The data of a lasso: X (N x n) and y (N).
struct LassoData {
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
};

/// Every setting of the experiment (defaults = EXPERIMENTS.md section 1).
struct LassoSettings {
  double rho = 0.05;                ///< L1 weight
  double w_initial = 0.01;          ///< every coordinate of the start
  int iterations = 100;             ///< for every method
  double eta_initial = 1.0;         ///< TRON
  double eta_decrease = 0.9;        ///< TRON
  double theta_initial = 0.5;       ///< TRON duals (both pieces)
  double newton_armijo = 0.2;       ///< Newton baseline
  double newton_backtrack = 0.5;    ///< Newton baseline
  double subgradient_step = 5e-4;   ///< subgradient s_0
};

/// The in-repo data file, TRON_SOURCE_DIR/experiments/data/lasso_X_y.csv.
std::string default_lasso_data_path();

/// Reads a CSV with a header line; the last column is y, the others X. Throws
/// std::invalid_argument naming the file and line for a missing file, ragged or non-numeric
/// rows, or fewer than 2 columns or 1 row.
LassoData read_lasso_csv(const std::string& path);

/// F as a StructuredObjective with f = w'(X'X/N)w - 2(X'y/N)'w + y'y/N (X'X and X'y
/// precomputed, so f costs O(n^2) per evaluation) and rho |w|_1 as n two-piece max-terms.
core::StructuredObjective make_lasso_objective(const LassoData& data, double rho);

/// Runs `solver` ("tron", "newton" or "subgradient") with the settings; `log` gets the
/// iteration log (null = silent), `callback` every iteration's record (false stops the
/// method with kUserStop; empty = none). Throws std::invalid_argument for another name.
core::SolveResult solve_lasso(const core::StructuredObjective& objective,
                              const std::string& solver,
                              const LassoSettings& settings,
                              std::ostream* log = nullptr,
                              core::IterationCallback callback = {});

/// The result file: {"task", "solver", "status", "message", "objective", "initial_objective",
/// "iterations", "inner_iterations", "time_s", "w", "history"}; for TRON also "theta" (final
/// duals per coordinate: [theta(rho w_i), theta(-rho w_i)]), "eta" per history entry and
/// "theta" per history entry.
nlohmann::json lasso_result_json(const core::SolveResult& result,
                                 const core::StructuredObjective& objective);

/// `tron run lasso`: writes out_dir/lasso/{tron,newton,subgradient}.json, objective.png and
/// duals.png (scripts/plot_lasso.py), and returns the summary rows. quick changes nothing
/// (the whole experiment takes milliseconds). Stops as options.stop_requested says.
std::vector<SummaryRow> run_lasso(const RunOptions& options);

}  // namespace tron::experiments
