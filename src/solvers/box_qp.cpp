// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Box QP: status names, option rules and the dynamic-size convenience entry point.
#include "tron/solvers/box_qp.hpp"

#include <stdexcept>

#include "option_rules.hpp"

namespace tron::solvers {

const char* box_qp_status_name(BoxQpStatus status) {
  switch (status) {
    case BoxQpStatus::kConverged: return "converged";
    case BoxQpStatus::kAllClamped: return "all_clamped";
    case BoxQpStatus::kNotPositiveDefinite: return "not_positive_definite";
    case BoxQpStatus::kMaxIterations: return "max_iterations";
    case BoxQpStatus::kNoDescent: return "no_descent";
  }
  return "unknown";
}

std::string BoxQpOptions::validate() const {
  detail::OptionRules rules("BoxQpOptions::");
  rules.require(max_iterations >= 1, "max_iterations", max_iterations, "must be >= 1");
  rules.require(detail::finite_nonnegative(gradient_tolerance), "gradient_tolerance",
                gradient_tolerance, "must be finite and >= 0");
  rules.require(detail::in_open_unit(armijo), "armijo", armijo, "must lie in (0, 1)");
  rules.require(detail::in_open_unit(backtrack), "backtrack", backtrack, "must lie in (0, 1)");
  rules.require(max_line_search_steps >= 1, "max_line_search_steps", max_line_search_steps,
                "must be >= 1");
  return rules.lines();
}

BoxQpResult solve_box_qp(const Eigen::MatrixXd& H,
                         const Eigen::VectorXd& g,
                         const Eigen::VectorXd& lo,
                         const Eigen::VectorXd& hi,
                         const Eigen::VectorXd& x0,
                         const BoxQpOptions& options) {
  const Eigen::Index n = g.size();
  const auto size_error = [n](const char* name, Eigen::Index size) {
    return std::invalid_argument(std::string("solve_box_qp: ") + name + " has size " +
                                 std::to_string(size) + ", g has size " + std::to_string(n));
  };
  if (H.rows() != n || H.cols() != n) {
    throw std::invalid_argument("solve_box_qp: H is " + std::to_string(H.rows()) + " x " +
                                std::to_string(H.cols()) + ", must be " + std::to_string(n) +
                                " x " + std::to_string(n));
  }
  if (lo.size() != n) throw size_error("lo", lo.size());
  if (hi.size() != n) throw size_error("hi", hi.size());
  if (x0.size() != 0 && x0.size() != n) throw size_error("x0", x0.size());
  if (!H.allFinite()) throw std::invalid_argument("solve_box_qp: H must be finite");
  if (!g.allFinite()) throw std::invalid_argument("solve_box_qp: g must be finite");
  for (Eigen::Index i = 0; i < n; ++i) {
    if (std::isnan(lo[i]) || std::isnan(hi[i])) {
      throw std::invalid_argument("solve_box_qp: lo or hi (" + std::to_string(i) + ") is NaN");
    }
    if (lo[i] > hi[i]) {
      throw std::invalid_argument("solve_box_qp: lo(" + std::to_string(i) + ") > hi(" +
                                  std::to_string(i) + "): the box is empty");
    }
  }
  if (x0.size() == n && !x0.allFinite()) {
    throw std::invalid_argument("solve_box_qp: x0 must be finite");
  }
  const std::string errors = options.validate();
  if (!errors.empty()) throw std::invalid_argument(errors);

  BoxQp<Eigen::Dynamic> qp(static_cast<int>(n), options);
  BoxQpResult result;
  result.x = x0.size() == n ? x0 : Eigen::VectorXd::Zero(n);
  result.status = qp.solve(H, g, lo, hi, result.x);
  result.iterations = qp.iterations();
  result.free = qp.free_set();
  return result;
}

}  // namespace tron::solvers
