// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The linear problem format `tron.linear.v1` (docs/problem-format.md): a time-invariant linear
// model x_{t+1} = A x_t + B u_t + c with quadratic, L1 and max-of-affine costs, read from JSON
// into plain data, checked field by field, and turned into an ocp::Problem. Objective (no 1/2):
// J = sum_{t<T} [(x_t-x_ref)'Q(x_t-x_ref) + (u_t-u_ref)'R(u_t-u_ref) + sum_i l1_x_i |x_t,i|
//     + sum_i l1_u_i |u_t,i| + sum_k max_j (ax_kj'x_t + au_kj'u_t + b_kj)]
//     + (x_T-x_ref_T)'Q_T(x_T-x_ref_T) + sum_i l1_x_T,i |x_T,i| + sum_k max_j (ax_kj'x_T + b_kj).
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "tron/ocp/constraints.hpp"
#include "tron/ocp/problem.hpp"

namespace tron::io {

/// The format word a file may carry in `"format"`.
inline constexpr std::string_view kLinearFormat = "tron.linear.v1";

/// One affine piece ax'x + au'u + b of a max-term. An empty vector means zeros (the field was
/// absent); otherwise ax has n entries and au m entries. Terminal pieces have no au.
struct AffinePiece {
  Eigen::VectorXd ax;
  Eigen::VectorXd au;
  double b = 0.0;
};

/// A max-term max_j piece_j: at least 2 pieces.
using AffineMaxTermSpec = std::vector<AffinePiece>;

/// The stage cost, the same at every t = 0..T-1. Empty fields mean zeros (absent in the file).
struct LinearStageSpec {
  Eigen::MatrixXd Q;       ///< n x n, symmetric positive semidefinite
  Eigen::MatrixXd R;       ///< m x m, symmetric positive semidefinite
  Eigen::VectorXd x_ref;   ///< n
  Eigen::VectorXd u_ref;   ///< m
  Eigen::VectorXd l1_x;    ///< n weights >= 0
  Eigen::VectorXd l1_u;    ///< m weights >= 0
  std::vector<AffineMaxTermSpec> max_terms;
};

/// The terminal cost at t = T (depends on x_T only). Empty fields mean zeros.
struct LinearTerminalSpec {
  Eigen::MatrixXd Q;      ///< n x n, symmetric positive semidefinite
  Eigen::VectorXd x_ref;  ///< n
  Eigen::VectorXd l1_x;   ///< n weights >= 0
  std::vector<AffineMaxTermSpec> max_terms;  ///< pieces without au
};

/// One linear path constraint cx'x_t + cu'u_t <= d, t = 0..T-1. Empty vectors mean zeros.
struct LinearConstraintRow {
  Eigen::VectorXd cx;  ///< n
  Eigen::VectorXd cu;  ///< m
  double d = 0.0;
};

/// The optional `"constraints"` object: bounds on every control u_0..u_{T-1} and every state
/// x_1..x_T (entries may be -inf / +inf: `null` in the file, no bound), and linear path
/// constraints. Empty vectors mean the field is absent (no bound on that side).
struct LinearConstraintsSpec {
  Eigen::VectorXd u_min, u_max;  ///< m each
  Eigen::VectorXd x_min, x_max;  ///< n each
  std::vector<LinearConstraintRow> linear;

  /// True when the file had no constraints at all.
  bool empty() const {
    return u_min.size() == 0 && u_max.size() == 0 && x_min.size() == 0 && x_max.size() == 0 &&
           linear.empty();
  }
  /// True when only u_min / u_max are given (the backward pass handles them: no augmented
  /// Lagrangian needed).
  bool only_control_bounds() const {
    return x_min.size() == 0 && x_max.size() == 0 && linear.empty();
  }
};

/// A problem of the linear format as plain data, mirroring the JSON object field by field.
/// n = x0.size(), m = B.cols().
struct LinearProblemSpec {
  int horizon = 0;      ///< T >= 1
  Eigen::VectorXd x0;   ///< n >= 1
  Eigen::MatrixXd A;    ///< n x n
  Eigen::MatrixXd B;    ///< n x m, m >= 1
  Eigen::VectorXd c;    ///< n, empty = zeros
  LinearStageSpec stage;
  LinearTerminalSpec terminal;
  LinearConstraintsSpec constraints;

  int state_dim() const { return static_cast<int>(x0.size()); }
  int control_dim() const { return static_cast<int>(B.cols()); }

  /// Empty when the spec is valid, else one line naming the first broken rule by its field
  /// path, e.g. `stage.max_terms[1][0].ax: expected 4 numbers, got 3`. The rules: horizon >= 1;
  /// every size as documented; every number finite; L1 weights >= 0; every max-term with >= 2
  /// pieces; Q, R and terminal Q symmetric (to 1e-9 relative) and positive semidefinite (the
  /// format describes convex problems: every solution found is checkable against the optimum);
  /// constraint bounds not NaN and lower <= upper entry by entry (`constraints.u_min[1]: 2 >
  /// constraints.u_max[1] = 1`), linear rows of finite numbers, and no row 0 <= d with d < 0.
  [[nodiscard]] std::string validate() const;
};

/// Parses a problem from JSON text. Throws std::invalid_argument with a one-line message naming
/// the field path on invalid JSON (with line and column), unknown or duplicate fields, missing
/// required fields (horizon, x0, A, B), wrong types, sizes or values (see validate()), numbers
/// that overflow a double, or a `"format"` other than "tron.linear.v1".
LinearProblemSpec parse_linear_problem(std::string_view json_text);

/// Reads and parses a problem file; messages are prefixed by the path. Throws
/// std::invalid_argument when the file cannot be read or is invalid.
LinearProblemSpec read_linear_problem(const std::string& path);

/// The JSON text of a spec (present fields only, with `"format"`); parse_linear_problem of it
/// gives the spec back exactly (numbers are written with 17 significant digits).
std::string linear_problem_to_json(const LinearProblemSpec& spec);

/// The side constraints of a spec for the augmented Lagrangian solver: x_min <= x_t <= x_max
/// for t = 1..T (stage constraints from t = 1 and a terminal one) and the linear rows for
/// t = 0..T-1. The control bounds are not included: to_problem() sets them on the problem
/// (Problem::set_control_bounds) unless `include_control_bounds`, which adds them here as
/// ordinary constraints instead. Throws std::invalid_argument when spec.validate() is not empty.
ocp::Constraints to_constraints(const LinearProblemSpec& spec, bool include_control_bounds = false);

/// Builds the trajectory problem of a spec (with the control bounds of `constraints`, if any,
/// set by Problem::set_control_bounds; the other constraints are to_constraints()'s): LinearDynamics, a QuadraticCost smooth part and
/// max-terms (one 2-piece term per nonzero L1 weight, one term per max_terms entry). The
/// objective is exactly the formula at the top of this file; the t = 0 stage terms on x are
/// constants (x_0 is fixed) but count in the objective. Throws std::invalid_argument when
/// spec.validate() is not empty.
ocp::Problem to_problem(const LinearProblemSpec& spec);

}  // namespace tron::io
