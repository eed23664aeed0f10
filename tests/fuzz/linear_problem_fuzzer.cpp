// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// libFuzzer target of the linear problem reader (tron.linear.v1). For any bytes the reader
// either throws std::invalid_argument or returns a spec that validates, converts to a problem
// and writes back to JSON text that reads again into exactly the same spec. Anything else
// (another exception, a sanitizer report, a broken invariant) is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "tron/io/linear_problem.hpp"
#include "tron/ocp/problem.hpp"

namespace {

using tron::io::AffineMaxTermSpec;
using tron::io::LinearProblemSpec;

// Exact equality, sizes included (an empty field and a field of zeros differ).
template <typename A, typename B>
bool same(const A& a, const B& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && (a.size() == 0 || a == b);
}

bool same_terms(const std::vector<AffineMaxTermSpec>& a, const std::vector<AffineMaxTermSpec>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].size() != b[k].size()) return false;
    for (std::size_t j = 0; j < a[k].size(); ++j) {
      if (!same(a[k][j].ax, b[k][j].ax) || !same(a[k][j].au, b[k][j].au) || a[k][j].b != b[k][j].b) {
        return false;
      }
    }
  }
  return true;
}

bool same_spec(const LinearProblemSpec& a, const LinearProblemSpec& b) {
  return a.horizon == b.horizon && same(a.x0, b.x0) && same(a.A, b.A) && same(a.B, b.B) &&
         same(a.c, b.c) && same(a.stage.Q, b.stage.Q) && same(a.stage.R, b.stage.R) &&
         same(a.stage.x_ref, b.stage.x_ref) && same(a.stage.u_ref, b.stage.u_ref) &&
         same(a.stage.l1_x, b.stage.l1_x) && same(a.stage.l1_u, b.stage.l1_u) &&
         same_terms(a.stage.max_terms, b.stage.max_terms) && same(a.terminal.Q, b.terminal.Q) &&
         same(a.terminal.x_ref, b.terminal.x_ref) && same(a.terminal.l1_x, b.terminal.l1_x) &&
         same_terms(a.terminal.max_terms, b.terminal.max_terms);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  LinearProblemSpec spec;
  try {
    spec = tron::io::parse_linear_problem(text);
  } catch (const std::invalid_argument& e) {
    TRON_FUZZ_CHECK(e.what()[0] != '\0', "a rejection names its reason");
    return 0;
  }
  TRON_FUZZ_CHECK(spec.validate().empty(), "an accepted spec validates");

  const std::string written = tron::io::linear_problem_to_json(spec);
  LinearProblemSpec again;
  try {
    again = tron::io::parse_linear_problem(written);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s\n", e.what());
    TRON_FUZZ_CHECK(false, "the writer's output reads back");
  }
  TRON_FUZZ_CHECK(same_spec(spec, again), "write then read gives the spec back exactly");

  // The problem builds (validate() passed) and its objective at zero controls is a number
  // or +inf (a rollout that overflows), never NaN. Large horizons are skipped for speed.
  const tron::ocp::Problem problem = tron::io::to_problem(spec);
  if (static_cast<long long>(spec.horizon) * spec.state_dim() <= 100000) {
    const double j = problem.objective(
        Eigen::MatrixXd::Zero(problem.control_dim(), problem.horizon()));
    TRON_FUZZ_CHECK(!std::isnan(j), "the objective is never NaN");
  }
  return 0;
}
