// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// TRON's smoothed objective (paper eq. 16) as a StageObjective:
//   s_t(x, u) = f_t(x, u) + sum_i eta log sum_j theta_tij exp(g_tij(x, u) / eta),
// with gradient grad f + sum_i sum_j lambda_ij grad g_ij and the exact Hessian
// hess f + sum_ij lambda_ij hess g_ij + (1/eta) sum_ij lambda_ij (grad g_ij - gbar_i)(...)^T,
// lambda_i = softmax(log theta_i + g_i / eta) (core/smoothing.hpp).
// Terms |a u_i| and hinges max(0, h) (ocp::disc_hinge, affine hinges such as ocp::hinge) are
// evaluated in place from data cached at construction (detail::TermTable); in a two-piece
// term a piece whose relative weight is below exp(-708) is treated as weight 0 (no exp, no
// derivatives), which is exact to rounding (see kNegligibleGap in the source).
#pragma once

#include <Eigen/Core>

#include <vector>

#include "tron/ocp/dual_weights.hpp"
#include "tron/solvers/detail/term_table.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/ocp/quadratic_cost.hpp"
#include "tron/solvers/stage_objective.hpp"

namespace tron::solvers {

/// The smoothed objective L_eta(., theta) of a problem for given duals. The problem and the
/// duals are referenced (not owned) and must outlive this object; the duals may change between
/// calls (TRON updates them in place). Allocates only in its constructor.
class SmoothedObjective final : public StageObjectiveWithGradient {
 public:
  /// `duals` must be sized for `problem`; eta > 0.
  SmoothedObjective(const ocp::Problem& problem, const ocp::DualWeights& duals, double eta);

  void set_eta(double eta);
  double eta() const { return eta_; }
  void set_duals(const ocp::DualWeights& duals);
  /// What each max-term of the problem is (kinds, |a u_i| coefficients), built once.
  const detail::TermTable& term_table() const { return table_; }

  double value(int t,
               const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& u) override;

 private:
  // No second derivatives of the max-terms when `hessians` is false.
  double evaluate(int t,
                  const Eigen::Ref<const Eigen::VectorXd>& x,
                  const Eigen::Ref<const Eigen::VectorXd>& u,
                  Eigen::Ref<Eigen::VectorXd>& lx,
                  Eigen::Ref<Eigen::VectorXd>& lu,
                  Eigen::Ref<Eigen::MatrixXd>& lxx,
                  Eigen::Ref<Eigen::MatrixXd>& lux,
                  Eigen::Ref<Eigen::MatrixXd>& luu,
                  bool hessians) override;

  const ocp::Problem* problem_;
  detail::TermTable table_;
  const ocp::QuadraticCost* stage_quadratic_;  // the smooth part when it is a QuadraticCost
  const ocp::QuadraticCost* terminal_quadratic_;
  std::vector<Eigen::Index> log_theta_offset_;  // T+1: step t's first log theta in duals.flat()
  std::vector<char> all_abs_;                   // T+1: step t has only |a u_i| terms
  const ocp::DualWeights* duals_;
  double eta_;
  int n_, m_;
  detail::TermScratch pieces_;  // piece values and Jacobians
  Eigen::VectorXd lambda_;      // K_max
  Eigen::VectorXd d_;           // n+m: difference of two pieces' gradients
  Eigen::MatrixXd G_;           // (n+m) x K_max, stacked piece gradients
  Eigen::MatrixXd scratch_;     // (n+m) x K_max
  Eigen::MatrixXd H_;           // (n+m) x (n+m), smoothing curvature
};

}  // namespace tron::solvers
