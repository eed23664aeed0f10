// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The smooth objective sum_t s_t(x_t, u_t) + s_T(x_T) that one iLQR run minimises over a
// problem's dynamics: TRON's smoothed cost, the active-piece baseline, ADMM's augmented cost.
#pragma once

#include <Eigen/Core>

namespace tron::solvers {

/// Stage-wise smooth objective; t = T is the terminal stage (u of size 0, lu/lux/luu empty).
/// Implementations keep their own scratch space and must not allocate in these calls.
class StageObjective {
 public:
  virtual ~StageObjective() = default;

  /// s_t(x, u).
  virtual double value(int t,
                       const Eigen::Ref<const Eigen::VectorXd>& x,
                       const Eigen::Ref<const Eigen::VectorXd>& u) = 0;

  /// Overwrites lx, lu, lxx, lux, luu with the derivatives of s_t at (x, u); returns s_t.
  virtual double derivatives(int t,
                             const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>& u,
                             Eigen::Ref<Eigen::VectorXd> lx,
                             Eigen::Ref<Eigen::VectorXd> lu,
                             Eigen::Ref<Eigen::MatrixXd> lxx,
                             Eigen::Ref<Eigen::MatrixXd> lux,
                             Eigen::Ref<Eigen::MatrixXd> luu) = 0;

  /// As derivatives() for a caller that needs only s_t, lx and lu (iLQR's gradient at its
  /// last iterate): lxx, lux, luu are scratch whose contents are unspecified afterwards, which
  /// lets an implementation skip its second derivatives. Default: derivatives().
  virtual double gradient(int t,
                          const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>& u,
                          Eigen::Ref<Eigen::VectorXd> lx,
                          Eigen::Ref<Eigen::VectorXd> lu,
                          Eigen::Ref<Eigen::MatrixXd> lxx,
                          Eigen::Ref<Eigen::MatrixXd> lux,
                          Eigen::Ref<Eigen::MatrixXd> luu) {
    return derivatives(t, x, u, lx, lu, lxx, lux, luu);
  }
};

/// A StageObjective whose derivatives() and gradient() are one function, evaluate(), with
/// `hessians` true for derivatives() and false for gradient() (which may then leave lxx, lux,
/// luu as they are after zeroing, or add only what is free).
class StageObjectiveWithGradient : public StageObjective {
 public:
  double derivatives(int t,
                     const Eigen::Ref<const Eigen::VectorXd>& x,
                     const Eigen::Ref<const Eigen::VectorXd>& u,
                     Eigen::Ref<Eigen::VectorXd> lx,
                     Eigen::Ref<Eigen::VectorXd> lu,
                     Eigen::Ref<Eigen::MatrixXd> lxx,
                     Eigen::Ref<Eigen::MatrixXd> lux,
                     Eigen::Ref<Eigen::MatrixXd> luu) final {
    return evaluate(t, x, u, lx, lu, lxx, lux, luu, true);
  }

  double gradient(int t,
                  const Eigen::Ref<const Eigen::VectorXd>& x,
                  const Eigen::Ref<const Eigen::VectorXd>& u,
                  Eigen::Ref<Eigen::VectorXd> lx,
                  Eigen::Ref<Eigen::VectorXd> lu,
                  Eigen::Ref<Eigen::MatrixXd> lxx,
                  Eigen::Ref<Eigen::MatrixXd> lux,
                  Eigen::Ref<Eigen::MatrixXd> luu) final {
    return evaluate(t, x, u, lx, lu, lxx, lux, luu, false);
  }

 protected:
  /// derivatives() (hessians = true) or gradient() (false). The blocks come by reference:
  /// the two forwarders above pass their own Refs on without copying them.
  virtual double evaluate(int t,
                          const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>& u,
                          Eigen::Ref<Eigen::VectorXd>& lx,
                          Eigen::Ref<Eigen::VectorXd>& lu,
                          Eigen::Ref<Eigen::MatrixXd>& lxx,
                          Eigen::Ref<Eigen::MatrixXd>& lux,
                          Eigen::Ref<Eigen::MatrixXd>& luu,
                          bool hessians) = 0;
};

}  // namespace tron::solvers
