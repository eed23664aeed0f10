// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// libFuzzer target of the `tron solve` path: read a linear problem, build it, solve it from zero
// controls with iLQR (the active-piece baseline) and TRON-iLQR for a few iterations, write the
// result file's text and read it back. Whatever the problem, a solve must return a usable
// result whose objective is the true objective of its controls, or +inf with status
// numerical_error, never NaN; and the result file must read back with the same status and
// controls. Problems larger than a few thousand unknowns are skipped to keep executions fast.
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "tron/io/linear_problem.hpp"
#include "tron/io/result_json.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/trajectory_result.hpp"
#include "tron/solvers/tron_ilqr.hpp"

namespace {

void check_result(const tron::ocp::Problem& problem, const tron::solvers::TrajectoryResult& r) {
  using tron::core::Status;
  TRON_FUZZ_CHECK(r.status != Status::kNotRun, "a solve sets its status");
  TRON_FUZZ_CHECK(r.usable(), "a solve returns a usable iterate");
  TRON_FUZZ_CHECK(!std::isnan(r.objective), "the objective is never NaN");
  TRON_FUZZ_CHECK(r.u.rows() == problem.control_dim() && r.u.cols() == problem.horizon(),
                  "u is m x T");
  TRON_FUZZ_CHECK(r.x.rows() == problem.state_dim() && r.x.cols() == problem.horizon() + 1,
                  "x is n x (T+1)");
  if (!std::isfinite(r.objective)) {
    TRON_FUZZ_CHECK(r.status == Status::kNumericalError,
                    "a non-finite objective is reported as numerical_error");
    return;
  }
  TRON_FUZZ_CHECK(r.u.allFinite() && r.x.allFinite(), "a finite objective has a finite trajectory");
  const double recomputed = problem.objective(r.u);
  TRON_FUZZ_CHECK(std::abs(recomputed - r.objective) <=
                      1e-9 * std::max(1.0, std::abs(recomputed)),
                  "the reported objective is that of the returned controls");

  const std::string text = tron::io::result_to_json(r);
  const tron::io::ResultFile back = tron::io::parse_result_json(text);
  TRON_FUZZ_CHECK(back.result.status == r.status, "the result file keeps the status");
  TRON_FUZZ_CHECK(back.result.u == r.u, "the result file keeps the controls exactly");
  TRON_FUZZ_CHECK(back.result.objective == r.objective, "the result file keeps the objective");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  tron::io::LinearProblemSpec spec;
  try {
    spec = tron::io::parse_linear_problem(text);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  const long long n = spec.state_dim();
  const long long m = spec.control_dim();
  if (spec.horizon > 200 || n > 12 || m > 12) return 0;

  const tron::ocp::Problem problem = tron::io::to_problem(spec);
  const Eigen::MatrixXd u0 = Eigen::MatrixXd::Zero(m, spec.horizon);

  tron::solvers::IlqrOptions ilqr_options;
  ilqr_options.max_iterations = 10;
  ilqr_options.time_limit_s = 2.0;
  tron::solvers::Ilqr ilqr(problem, ilqr_options);
  check_result(problem, ilqr.solve(u0));

#ifdef TRON_FUZZ_HAVE_TRON_ILQR
  tron::solvers::TronIlqrOptions tron_options;
  tron_options.max_iterations = 5;
  tron_options.max_inner_iterations = 5;
  tron_options.time_limit_s = 2.0;
  tron::solvers::TronIlqr tron_solver(problem, tron_options);
  check_result(problem, tron_solver.solve(u0));
#endif
  return 0;
}
