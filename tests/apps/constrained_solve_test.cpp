// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// `tron solve` on linear problems with "constraints" (bounds on u and x, linear path
// constraints), end to end: the result must be feasible to 1e-8 (checked here from the file's
// trajectory, by the format's formulas) and its objective within 1e-6 of the optimum, bracketed
// by weak duality: the Lagrangian with the file's duals and multipliers, minimised over the
// control box by coordinate descent written here, is a lower bound on the optimum. Malformed
// constraints exit with 2 naming the field; impossible ones end with status infeasible, exit 3.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "linear_reference.hpp"
#include "tron/io/linear_problem.hpp"
#include "tron/io/result_json.hpp"

namespace tron {
namespace {

namespace ref = testing_reference;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string scratch() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  for (char& ch : name) {
    if (ch == '/') ch = '_';
  }
  const std::string dir = std::string(TRON_BINARY_DIR) + "/apps_test_scratch/" + name;
  EXPECT_EQ(std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str()), 0);
  return dir;
}

struct CliRun {
  int code = -1;
  std::string out, err;
};

CliRun run_cli(const std::string& args, const std::string& dir) {
  const std::string out = dir + "/stdout.txt", err = dir + "/stderr.txt";
  const std::string command =
      std::string("'") + TRON_CLI + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(command.c_str());
  CliRun run;
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = slurp(out);
  run.err = slurp(err);
  return run;
}

// One affine row a'U + b (<= 0 or = 0) in the condensed controls U.
struct Row {
  Eigen::VectorXd a;
  double b;
};

// The constraint rows of a spec in the order of io::to_constraints (and of the result file's
// multipliers): [control bounds], linear rows, state bounds on x_1..x_{T-1}, on x_T; within a
// bound, per component the upper then the lower row (finite ones only). Stage rows per step.
struct Rows {
  std::vector<std::vector<std::vector<Row>>> stage;  // [t][constraint][row]
  std::vector<std::vector<Row>> terminal;            // [constraint][row]
};

Rows constraint_rows(const io::LinearProblemSpec& s, const ref::CondensedProblem& c,
                     bool with_control_bounds = true) {
  const int n = c.n, m = c.m, T = c.T;
  const Eigen::Index nu = c.M.cols();
  const io::LinearConstraintsSpec& k = s.constraints;
  auto bounds = [](const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, int size,
                   const auto& value_row) {
    std::vector<Row> rows;
    for (int i = 0; i < size; ++i) {
      const Row r = value_row(i);  // the component as an affine function of U
      if (hi.size() != 0 && std::isfinite(hi[i])) rows.push_back({r.a, r.b - hi[i]});
      if (lo.size() != 0 && std::isfinite(lo[i])) rows.push_back({-r.a, lo[i] - r.b});
    }
    return rows;
  };
  auto x_row = [&](int t) {
    return [&, t](int i) {
      const Eigen::Index z = c.x_index(t) + i;
      return Row{c.M.row(z).transpose(), c.z0[z]};
    };
  };
  Rows out;
  for (int t = 0; t < T; ++t) {
    std::vector<std::vector<Row>> step;
    const bool has_u = with_control_bounds && k.u_min.size() + k.u_max.size() > 0;
    if (has_u) {
      step.push_back(bounds(k.u_min, k.u_max, m, [&](int i) {
        Eigen::VectorXd a = Eigen::VectorXd::Zero(nu);
        a[static_cast<Eigen::Index>(t) * m + i] = 1.0;
        return Row{a, 0.0};
      }));
    }
    if (!k.linear.empty()) {
      std::vector<Row> rows;
      for (const io::LinearConstraintRow& l : k.linear) {
        Row r{Eigen::VectorXd::Zero(nu), -l.d};
        for (int i = 0; i < n && l.cx.size() != 0; ++i) {
          const Eigen::Index z = c.x_index(t) + i;
          r.a += l.cx[i] * c.M.row(z).transpose();
          r.b += l.cx[i] * c.z0[z];
        }
        for (int i = 0; i < m && l.cu.size() != 0; ++i) r.a[static_cast<Eigen::Index>(t) * m + i] += l.cu[i];
        rows.push_back(r);
      }
      step.push_back(rows);
    }
    if (k.x_min.size() + k.x_max.size() > 0 && T > 1) {
      // Applies from t = 1 on: zero rows (multipliers 0) at t = 0.
      step.push_back(t == 0 ? std::vector<Row>() : bounds(k.x_min, k.x_max, n, x_row(t)));
    }
    out.stage.push_back(step);
  }
  if (k.x_min.size() + k.x_max.size() > 0) out.terminal.push_back(bounds(k.x_min, k.x_max, n, x_row(T)));
  return out;
}

double max_violation(const Rows& rows, const Eigen::VectorXd& U) {
  double worst = 0.0;
  for (const auto& step : rows.stage) {
    for (const auto& con : step) {
      for (const Row& r : con) worst = std::max(worst, r.a.dot(U) + r.b);
    }
  }
  for (const auto& con : rows.terminal) {
    for (const Row& r : con) worst = std::max(worst, r.a.dot(U) + r.b);
  }
  return worst;
}

// min over lo <= U <= hi of the Lagrangian (Z-zr)'W(Z-zr) + sum theta'(GZ + h) + sum lambda
// (a'U + b): a lower bound on the constrained optimum for theta on the simplices and lambda
// >= 0 (weak duality). Strictly convex box QP, solved by cyclic coordinate descent to 1e-15.
double lagrangian_bound(const ref::CondensedProblem& c,
                        const io::ResultFile& file,
                        const nlohmann::json& multipliers,
                        const Rows& rows,
                        const Eigen::VectorXd& lo,
                        const Eigen::VectorXd& hi) {
  const Eigen::MatrixXd H = c.M.transpose() * c.W * c.M;  // L = U'HU + g'U + const
  Eigen::VectorXd gz = Eigen::VectorXd::Zero(c.dim());
  double constant = (c.z0 - c.zr).dot(c.W * (c.z0 - c.zr));
  auto add_term = [&](const ref::CondensedProblem::Term& term, const Eigen::VectorXd& theta) {
    EXPECT_NEAR(theta.sum(), 1.0, 1e-12);
    EXPECT_GE(theta.minCoeff(), 0.0);
    gz += term.G.transpose() * theta;
    constant += term.h.dot(theta) + theta.dot(term.G * c.z0);
  };
  for (std::size_t t = 0; t < c.stage_terms.size(); ++t) {
    for (std::size_t k = 0; k < c.stage_terms[t].size(); ++k) add_term(c.stage_terms[t][k], file.stage_duals[t][k]);
  }
  for (std::size_t k = 0; k < c.terminal_terms.size(); ++k) add_term(c.terminal_terms[k], file.terminal_duals[k]);
  Eigen::VectorXd g = 2.0 * c.M.transpose() * (c.W * (c.z0 - c.zr)) + c.M.transpose() * gz;
  auto add_rows = [&](const std::vector<Row>& con, const nlohmann::json& lambda) {
    EXPECT_EQ(lambda.size(), con.size());
    for (std::size_t r = 0; r < con.size(); ++r) {
      const double l = lambda[r].get<double>();
      EXPECT_GE(l, 0.0);
      g += l * con[r].a;
      constant += l * con[r].b;
    }
  };
  for (std::size_t t = 0; t < rows.stage.size(); ++t) {
    for (std::size_t i = 0; i < rows.stage[t].size(); ++i) {
      if (rows.stage[t][i].empty()) continue;
      add_rows(rows.stage[t][i], multipliers["stage"][t][i]);
    }
  }
  for (std::size_t i = 0; i < rows.terminal.size(); ++i) add_rows(rows.terminal[i], multipliers["terminal"][i]);
  Eigen::VectorXd U = Eigen::VectorXd::Zero(H.rows()).cwiseMax(lo).cwiseMin(hi);
  for (int sweep = 0; sweep < 200000; ++sweep) {
    double change = 0.0;
    for (Eigen::Index i = 0; i < U.size(); ++i) {
      const double gradient = 2.0 * H.row(i).dot(U) + g[i];
      const double next = std::clamp(U[i] - gradient / (2.0 * H(i, i)), lo[i], hi[i]);
      change = std::max(change, std::abs(next - U[i]));
      U[i] = next;
    }
    if (change < 1e-15) break;
  }
  return U.dot(H * U) + g.dot(U) + constant;
}

// A random convex problem with L1 and max terms, and constraints that a random trajectory
// meets with a margin (so the problem is feasible) but the unconstrained optimum breaks.
io::LinearProblemSpec random_constrained(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  io::LinearProblemSpec s;
  const int n = 3, m = 2;
  s.horizon = 10;
  s.x0 = Eigen::Vector3d(1.0, -0.5, 0.3);
  s.A = Eigen::MatrixXd::Identity(n, n);
  s.B = Eigen::MatrixXd(n, m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) s.A(i, j) += 0.1 * N(rng);
    for (int j = 0; j < m; ++j) s.B(i, j) = 0.3 * N(rng);
  }
  s.stage.Q = 0.5 * Eigen::MatrixXd::Identity(n, n);
  s.stage.R = 0.2 * Eigen::MatrixXd::Identity(m, m);
  s.stage.l1_u = Eigen::Vector2d(0.3, 0.1);
  s.stage.x_ref = Eigen::Vector3d(0.5, 0.5, 0.0);
  s.stage.max_terms.push_back({io::AffinePiece{}, io::AffinePiece{Eigen::Vector3d(0.5, 0.0, -0.2),
                                                                  Eigen::Vector2d(0.1, 0.0), -0.1}});
  s.terminal.Q = 10.0 * Eigen::MatrixXd::Identity(n, n);
  s.terminal.x_ref = Eigen::Vector3d(2.0, 1.0, -1.0);
  // A feasible reference trajectory: small random controls.
  Eigen::MatrixXd u(m, s.horizon), x(n, s.horizon + 1);
  x.col(0) = s.x0;
  for (int t = 0; t < s.horizon; ++t) {
    u.col(t) = 0.3 * Eigen::Vector2d(N(rng), N(rng));
    x.col(t + 1) = s.A * x.col(t) + s.B * u.col(t);
  }
  io::LinearConstraintsSpec& k = s.constraints;
  k.u_min = u.rowwise().minCoeff().array() - 0.2;
  k.u_max = u.rowwise().maxCoeff().array() + 0.2;
  const Eigen::VectorXd x_hi = x.rightCols(s.horizon).rowwise().maxCoeff().array() + 0.1;
  k.x_max = Eigen::Vector3d(x_hi[0], INFINITY, x_hi[2]);
  k.x_min = Eigen::Vector3d(-INFINITY, x.rightCols(s.horizon).row(1).minCoeff() - 0.1, -INFINITY);
  io::LinearConstraintRow row;
  row.cx = Eigen::Vector3d(1.0, 1.0, 0.0);
  row.cu = Eigen::Vector2d(0.0, 0.5);
  double top = -INFINITY;
  for (int t = 0; t < s.horizon; ++t) top = std::max(top, row.cx.dot(x.col(t)) + row.cu.dot(u.col(t)));
  row.d = top + 0.05;
  k.linear.push_back(row);
  EXPECT_EQ(s.validate(), "");
  return s;
}

struct Solved {
  CliRun run;
  io::ResultFile file;
  nlohmann::json doc;
};

Solved solve(const io::LinearProblemSpec& spec, const std::string& dir, const std::string& options = "") {
  const std::string problem = dir + "/problem.json", result = dir + "/result.json";
  std::ofstream(problem) << io::linear_problem_to_json(spec);
  Solved s;
  s.run = run_cli("solve '" + problem + "' --out '" + result + "' --quiet " + options, dir);
  if (s.run.code == 0 || s.run.code == 3) {
    s.file = io::read_result_json(result);
    s.doc = nlohmann::json::parse(slurp(result));
  }
  return s;
}

class ConstrainedSolve : public ::testing::TestWithParam<unsigned> {};

TEST_P(ConstrainedSolve, DefaultTronIsFeasibleAndOptimalByWeakDuality) {
  const std::string dir = scratch();
  const io::LinearProblemSpec spec = random_constrained(GetParam());
  const Solved s = solve(spec, dir);
  ASSERT_EQ(s.run.code, 0) << s.run.err;
  EXPECT_EQ(s.doc["status"], "converged") << s.doc["message"];
  const ref::CondensedProblem c = ref::condense(spec);
  const Eigen::VectorXd U = ref::stack(s.file.result.u);
  // The file's states are the rollout of its controls.
  EXPECT_LE((ref::states(c, U) - s.file.result.x).cwiseAbs().maxCoeff(), 1e-9);
  const Rows rows = constraint_rows(spec, c);
  const double violation = max_violation(rows, U);
  // The control bounds have multipliers when the solver's outer loop holds them, none when
  // its backward pass keeps them: the bound below minimises over the box in both cases.
  const bool bound_rows = s.doc["multipliers"]["stage"][0].size() == rows.stage[0].size();
  const Rows dual_rows = bound_rows ? rows : constraint_rows(spec, c, false);
  EXPECT_LE(violation, 1e-8);
  EXPECT_LE(s.doc["max_violation"].get<double>(), 1e-8);
  EXPECT_NEAR(s.doc["max_violation"].get<double>(), violation, 1e-12);
  const double J = ref::objective(c, U);
  const double scale = std::max(1.0, std::abs(J));
  EXPECT_NEAR(s.file.result.objective, J, 1e-10 * scale);
  const Eigen::VectorXd lo = spec.constraints.u_min.replicate(spec.horizon, 1);
  const Eigen::VectorXd hi = spec.constraints.u_max.replicate(spec.horizon, 1);
  const double lower = lagrangian_bound(c, s.file, s.doc["multipliers"], dual_rows, lo, hi);
  EXPECT_LE(J - lower, 1e-6 * scale) << "J " << J << " lower bound " << lower;
  EXPECT_GE(J - lower, -1e-7 * scale);
  // The constraints matter: the unconstrained optimum breaks them.
  io::LinearProblemSpec free = spec;
  free.constraints = {};
  const Solved f = solve(free, dir);
  ASSERT_EQ(f.run.code, 0) << f.run.err;
  EXPECT_GT(max_violation(rows, ref::stack(f.file.result.u)), 1e-2);
  EXPECT_LT(f.file.result.objective, J - 1e-3 * scale);
}

TEST_P(ConstrainedSolve, IlqrAndAdmmReportTheirViolationToo) {
  const std::string dir = scratch();
  io::LinearProblemSpec spec = random_constrained(GetParam());
  spec.stage.max_terms.clear();  // ADMM takes L1 control costs only
  for (const char* solver : {"ilqr", "admm"}) {
    // The iLQR baseline stalls at the kinks of the L1 terms: a short run is enough here.
    const Solved s = solve(spec, dir, std::string("--max-iterations 40 --solver ") + solver);
    ASSERT_EQ(s.run.code, 0) << solver << ": " << s.run.err;
    const ref::CondensedProblem c = ref::condense(spec);
    const Eigen::VectorXd U = ref::stack(s.file.result.u);
    const double violation = max_violation(constraint_rows(spec, c), U);
    EXPECT_NEAR(s.doc["max_violation"].get<double>(), violation, 1e-12) << solver;
    EXPECT_EQ(s.doc["solver"], std::string(solver) + "-al");
    if (s.doc["status"] == "converged") {
      EXPECT_LE(violation, 1e-8) << solver;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, ConstrainedSolve, ::testing::Values(1u, 2u, 3u));

TEST(ConstrainedSolve, ImpossibleBoundsEndWithStatusInfeasibleAndExitCode3) {
  const std::string dir = scratch();
  io::LinearProblemSpec spec = random_constrained(1);
  spec.constraints.u_min = Eigen::Vector2d::Constant(-1e-3);
  spec.constraints.u_max = Eigen::Vector2d::Constant(1e-3);
  spec.constraints.x_min = Eigen::Vector3d(50.0, -INFINITY, -INFINITY);  // unreachable
  spec.constraints.x_max = Eigen::Vector3d::Constant(INFINITY);
  spec.constraints.linear.clear();
  const Solved s = solve(spec, dir);
  ASSERT_EQ(s.run.code, 3) << s.run.err;
  EXPECT_NE(s.run.err.find("cannot be met"), std::string::npos) << s.run.err;
  EXPECT_EQ(s.doc["status"], "infeasible");
  EXPECT_GT(s.doc["max_violation"].get<double>(), 1.0);
}

struct Malformed {
  const char* constraints;  // the "constraints" member's text
  const char* message;      // expected on stderr
};

class MalformedConstraints : public ::testing::TestWithParam<Malformed> {};

TEST_P(MalformedConstraints, ExitWithTwoNamingTheFieldAndWriteNothing) {
  const std::string dir = scratch();
  const std::string problem = dir + "/problem.json", result = dir + "/result.json";
  std::ofstream(problem) << R"({ "horizon": 3, "x0": [1, 0], "A": [[1, 0.1], [0, 1]],
    "B": [[0], [0.1]], "stage": { "R": [[1]] }, "constraints": )"
                         << GetParam().constraints << " }";
  const CliRun run = run_cli("solve '" + problem + "' --out '" + result + "'", dir);
  EXPECT_EQ(run.code, 2) << run.err;
  EXPECT_NE(run.err.find(GetParam().message), std::string::npos) << run.err;
  EXPECT_TRUE(run.out.empty()) << run.out;
  EXPECT_NE(::access(result.c_str(), F_OK), 0) << "a result was written";
}

INSTANTIATE_TEST_SUITE_P(
    EveryRule, MalformedConstraints,
    ::testing::Values(
        Malformed{R"({"u_min": [2], "u_max": [1]})",
                  "constraints.u_min[0]: 2 > constraints.u_max[0] = 1"},
        Malformed{R"({"x_min": [0, 1], "x_max": [1, 0.5]})",
                  "constraints.x_min[1]: 1 > constraints.x_max[1] = 0.5"},
        Malformed{R"({"u_min": [1, 2]})", "constraints.u_min: expected 1 number, got 2"},
        Malformed{R"({"x_max": [1]})", "constraints.x_max: expected 2 numbers, got 1"},
        Malformed{R"({"u_max": ["a"]})", "constraints.u_max[0]: expected a number"},
        Malformed{R"({"u_max": [NaN]})", "invalid JSON"},
        Malformed{R"({"u_max": [1e999]})", "overflows a double"},
        Malformed{R"({"linear": [{"cx": [1], "d": 0}]})",
                  "constraints.linear[0].cx: expected 2 numbers, got 1"},
        Malformed{R"({"linear": [{"cu": [1]}]})", "constraints.linear[0].d: missing required field"},
        Malformed{R"({"linear": [{"d": -1}]})",
                  "constraints.linear[0]: cx and cu are zero and d = -1 < 0"},
        Malformed{R"({"linear": [{"cx": [1, 0], "du": 1, "d": 0}]})",
                  "constraints.linear[0].du: unknown field"},
        Malformed{R"({"x_bounds": [1, 2]})", "constraints.x_bounds: unknown field"},
        Malformed{R"([1, 2])", "constraints: expected an object"}));

TEST(ConstrainedSolve, BoundsWithNullEntriesRoundTripThroughTheWriter) {
  io::LinearProblemSpec spec = random_constrained(2);
  const io::LinearProblemSpec back = io::parse_linear_problem(io::linear_problem_to_json(spec));
  EXPECT_EQ(back.constraints.x_max, spec.constraints.x_max);  // +inf entries as null
  EXPECT_EQ(back.constraints.x_min, spec.constraints.x_min);
  EXPECT_EQ(back.constraints.u_min, spec.constraints.u_min);
  ASSERT_EQ(back.constraints.linear.size(), 1u);
  EXPECT_EQ(back.constraints.linear[0].cx, spec.constraints.linear[0].cx);
  EXPECT_EQ(back.constraints.linear[0].d, spec.constraints.linear[0].d);
}

}  // namespace
}  // namespace tron
