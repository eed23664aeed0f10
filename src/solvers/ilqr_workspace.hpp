// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The iLQR iteration (private): derivatives + adjoint gradient, Gauss-Newton backward pass with
// Levenberg-Marquardt regularisation, Armijo backtracking forward pass. Templated on the state
// and control sizes (Eigen::Dynamic or fixed), with every buffer sized in the constructor.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include "tron/core/iteration_log.hpp"
#include "tron/core/iteration_record.hpp"
#include "tron/core/status.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/solvers/active_piece_objective.hpp"
#include "tron/solvers/box_qp.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/stage_objective.hpp"
#include "small_products.hpp"

namespace tron::solvers {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// Per-iteration recording of solve() (minimize() passes none).
struct IlqrRecorder {
  ActivePieceObjective* true_objective = nullptr;  ///< null: the minimised one is the true one
  core::IterationLog* log = nullptr;
  const core::IterationCallback* callback = nullptr;
  std::vector<core::IterationRecord>* history = nullptr;
  Clock::time_point start;
};

/// What one run reports.
struct IlqrRun {
  int iterations = 0;
  double gradient_norm = std::numeric_limits<double>::quiet_NaN();
  double objective = std::numeric_limits<double>::quiet_NaN();
  double true_objective = std::numeric_limits<double>::quiet_NaN();  ///< when recorded
  core::Status status = core::Status::kNotRun;
  /// Why the run stopped; written only when the run records (a recorder is given): minimize()
  /// reports the status alone, and formatting the text cost more than a derivative step.
  char reason[200] = {0};
};

/// Writes `out.reason` (printf format) when `wanted`.
[[gnu::format(printf, 3, 4)]] inline void explain(IlqrRun& out, bool wanted, const char* format,
                                                  ...) {
  if (!wanted) return;
  std::va_list args;
  va_start(args, format);
  std::vsnprintf(out.reason, sizeof(out.reason), format, args);
  va_end(args);
}

/// Size-erased interface of the workspace.
class IlqrWorkspace {
 public:
  virtual ~IlqrWorkspace() = default;
  virtual IlqrRun run(StageObjective& objective,
                      ocp::ControlTrajectory& u,
                      ocp::StateTrajectory& x,
                      double gradient_tolerance,
                      int max_iterations,
                      double time_limit_s,
                      IlqrRecorder* recorder) = 0;

  /// Derivatives of `objective` at (x, u) (x the rollout of u) and the inf-norm of the exact
  /// gradient in u by the adjoint pass (NaN when anything is not finite).
  virtual double gradient(StageObjective& objective,
                          const ocp::ControlTrajectory& u,
                          const ocp::StateTrajectory& x) = 0;

  /// After gradient(): one unregularised Gauss-Newton step of unit length, which is the exact
  /// minimiser when the objective is quadratic and the dynamics linear. False when some Quu is
  /// not numerically positive definite ((min/max Cholesky pivot)^2 <= rcond). Otherwise
  /// u_star, x_star hold the step's trajectory and *value the objective there.
  virtual bool exact_step(StageObjective& objective,
                          const ocp::ControlTrajectory& u,
                          const ocp::StateTrajectory& x,
                          double rcond,
                          ocp::ControlTrajectory& u_star,
                          ocp::StateTrajectory& x_star,
                          double* value) = 0;

  IlqrCounters counters;
  double mu = 0.0;
  bool second_order = false;  // DDP: the backward pass adds the dynamics' curvature
  double setup_time_s = 0.0;
  double last_objective = std::numeric_limits<double>::quiet_NaN();
  std::unique_ptr<ActivePieceObjective> true_objective;  // for history rows
};

/// Consecutive steps with a relative decrease below tolerance before iLQR stops (kConverged).
inline constexpr int kStallLimit = 3;

/// The inverse of a small symmetric matrix H + shift I (N fixed; the lower triangle of H is
/// read), or its negative with Negate, through its factorisation L D L' (L unit lower
/// triangular, D diagonal), unrolled: inv = L^-T D^-1 L^-1. No square roots and one division
/// per pivot: the pivots d_j are the squares of the diagonal of the Cholesky factor. False
/// when a pivot is not positive (as Eigen::LLT; a NaN pivot passes and propagates); else
/// *d_min and *d_max are the smallest and largest pivots, so d_min / d_max estimates the
/// reciprocal condition number (NaN when a pivot is NaN: a test `d_min / d_max > rcond`
/// fails on it).
template <int N, bool Negate = false>
bool small_spd_inverse(const Eigen::Matrix<double, N, N>& H,
                       double shift,
                       Eigen::Matrix<double, N, N>& inv,
                       double* d_min,
                       double* d_max) {
  static_assert(N > 0, "fixed sizes only");
  double L[N][N];  // L(i, j), i > j
  double W[N][N];  // L(i, j) d_j: the column before its division by the pivot
  double r[N];     // 1 / d_j, negated with Negate
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (int j = 0; j < N; ++j) {
    double d = H(j, j) + shift;
    for (int k = 0; k < j; ++k) d -= W[j][k] * L[j][k];
    if (d <= 0.0) return false;  // as Eigen::LLT (a NaN pivot passes and propagates)
    lo = std::isnan(d) ? d : std::min(lo, d);  // a NaN sticks: the rcond test fails on it
    hi = std::max(hi, d);
    const double rj = 1.0 / d;
    r[j] = Negate ? -rj : rj;
    for (int i = j + 1; i < N; ++i) {
      double w = H(i, j);
      for (int k = 0; k < j; ++k) w -= W[i][k] * L[j][k];
      W[i][j] = w;
      L[i][j] = w * rj;
    }
  }
  // M = L^-1 (unit lower triangular; M(i, j) for i > j) by forward substitution, then
  // inv = M' D^-1 M from R = D^-1 M.
  double M[N][N];
  double R[N][N];
  for (int j = 0; j < N; ++j) {
    R[j][j] = r[j];
    for (int i = j + 1; i < N; ++i) {
      double v = -L[i][j];
      for (int k = j + 1; k < i; ++k) v -= L[i][k] * M[k][j];
      M[i][j] = v;
      R[i][j] = v * r[i];
    }
  }
  for (int j = 0; j < N; ++j) {
    for (int i = j; i < N; ++i) {
      // sum over k >= i of M(k, i) r_k M(k, j), with M(k, k) = 1.
      double v = R[i][j];
      for (int k = i + 1; k < N; ++k) v += R[k][i] * M[k][j];
      inv(i, j) = v;
      inv(j, i) = v;
    }
  }
  *d_min = lo;
  *d_max = hi;
  return true;
}

template <int Nx, int Nu>
class IlqrWorkspaceT final : public IlqrWorkspace {
 public:
  using VecX = Eigen::Matrix<double, Nx, 1>;
  using VecU = Eigen::Matrix<double, Nu, 1>;
  using MatXX = Eigen::Matrix<double, Nx, Nx>;
  using MatXU = Eigen::Matrix<double, Nx, Nu>;
  using MatUX = Eigen::Matrix<double, Nu, Nx>;
  using MatUU = Eigen::Matrix<double, Nu, Nu>;
  // Fixed sizes with n even and m <= 4: the passes use the packet kernels of
  // small_products.hpp (which vectorise columns of even length), the symmetry of Qxx, Quu and
  // Vxx (lower triangles) and the unrolled inverse of Quu. Other sizes run the general code.
  static constexpr bool kFast =
      Nx != Eigen::Dynamic && Nu != Eigen::Dynamic && Nx % 2 == 0 && Nu <= 4;

  // Dynamics and objective derivatives along a trajectory, t = 0..T (fx, fu, lu, lux, luu:
  // t < T).
  struct Derivatives {
    Derivatives(int T, int n, int m)
        : fx(T, MatXX::Zero(n, n)),
          fu(T, MatXU::Zero(n, m)),
          lx(T + 1, VecX::Zero(n)),
          lu(T, VecU::Zero(m)),
          lxx(T + 1, MatXX::Zero(n, n)),
          lux(T, MatUX::Zero(m, n)),
          luu(T, MatUU::Zero(m, m)) {}
    void swap(Derivatives& other) {
      fx.swap(other.fx);
      fu.swap(other.fu);
      lx.swap(other.lx);
      lu.swap(other.lu);
      lxx.swap(other.lxx);
      lux.swap(other.lux);
      luu.swap(other.luu);
    }
    std::vector<MatXX> fx;
    std::vector<MatXU> fu;
    std::vector<VecX> lx;
    std::vector<VecU> lu;
    std::vector<MatXX> lxx;
    std::vector<MatUX> lux;
    std::vector<MatUU> luu;
  };

  IlqrWorkspaceT(const ocp::Problem& problem, const IlqrOptions& options)
      : problem_(problem),
        options_(options),
        T_(problem.horizon()),
        n_(problem.state_dim()),
        m_(problem.control_dim()),
        d_(T_, n_, m_),
        d_trial_(T_, n_, m_),
        k_(T_, VecU::Zero(m_)),
        K_(T_, MatUX::Zero(m_, n_)),
        Kt_steps_(kFast ? T_ : 0, MatXU::Zero(n_, m_)),
        x_trial_(n_, T_ + 1),
        u_trial_(m_, T_),
        x_full_(n_, T_ + 1),
        u_full_(m_, T_),
        x_next_(n_),
        no_u_(0),
        no_lu_(0),
        no_lux_(0, n_),
        no_luu_(0, 0),
        Vx_(n_),
        Vxx_(n_, n_),
        Qx_(n_),
        Qu_(m_),
        Qxx_(n_, n_),
        Qux_(m_, n_),
        Quu_(m_, m_),
        Quu_reg_(m_, m_),
        Quu_inv_(m_, m_),
        VxxFx_(n_, n_),
        VxxFu_(n_, m_),
        QuuK_(m_, n_),
        Quu_k_(m_),
        tmp_xx_(n_, n_),
        p_(n_),
        p_next_(n_),
        grad_u_(m_),
        dx_(n_),
        u_step_(m_),
        x_next_fixed_(n_),
        llt_(m_),
        A_(n_, n_),
        B_(n_, m_),
        c_(n_),
        At_(n_, n_),
        Bt_(m_, n_),
        Qxu_(n_, m_),
        Kt_(n_, m_),
        W_(n_, m_),
        rollout_probe_(VecX::Zero(n_)),
        linear_(problem.dynamics().is_linear()),
        box_qp_(m_),
        box_lo_(m_),
        box_hi_(m_),
        box_k_(m_),
        box_rhs_(m_, n_) {
    if (linear_) {
      // x+ = A x + B u + c with A, B, c the same for every t (Dynamics::is_linear()).
      const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n_), u0 = Eigen::VectorXd::Zero(m_);
      Eigen::VectorXd c(n_);
      Eigen::MatrixXd A(n_, n_), B(n_, m_);
      problem.dynamics().linearize(0, x0, u0, c, A, B);
      A_ = A;
      B_ = B;
      c_ = c;
      At_ = A_.transpose();
      Bt_ = B_.transpose();
      if constexpr (kFast) {
        A_packets_.set(A_);
        B_packets_.set(B_);
      }
      for (int t = 0; t < T_; ++t) {
        d_.fx[t] = d_trial_.fx[t] = A_;
        d_.fu[t] = d_trial_.fu[t] = B_;
      }
    }
    Vx_.setZero();
    Vxx_.setZero();
  }

  IlqrRun run(StageObjective& objective,
              ocp::ControlTrajectory& u,
              ocp::StateTrajectory& x,
              double gradient_tolerance,
              int max_iterations,
              double time_limit_s,
              IlqrRecorder* recorder) override {
    const Clock::time_point start = Clock::now();
    IlqrRun out;
    if (x.rows() != n_ || x.cols() != T_ + 1) x.resize(n_, T_ + 1);
    if (problem_.has_control_bounds()) problem_.project_controls(u);  // start inside the box
    u_linearized_ = &u;  // the iterate (updated in place) the adjoint and box QPs refer to
    x_linearized_ = &x;

    // One pass: rollout, objective and derivatives (the objective is the sum of the values
    // the derivative calls return).
    double gnorm = 0.0;
    double J = rollout_derivatives(objective, u, x, &gnorm);
    last_objective = J;
    out.objective = J;
    if (!std::isfinite(J) || !rollout_finite(x)) {
      out.status = core::Status::kNumericalError;
      explain(out, recorder != nullptr,
                    "the rollout of the initial controls is not finite");
      return out;
    }
    out.gradient_norm = gnorm;
    if (!std::isfinite(gnorm)) {
      out.status = core::Status::kNumericalError;
      explain(out, recorder != nullptr,
                    "the derivatives at the initial controls are not finite");
      return out;
    }
    if (recorder != nullptr) {
      if (!record(recorder, 0, J, gnorm, 0, std::numeric_limits<double>::quiet_NaN(), x, u, &out)) {
        return out;
      }
    }

    int it = 0;
    int ls_this_iteration = 0;
    int small_steps = 0;  // consecutive accepted steps with a relative decrease below tolerance
    while (true) {
      if (gnorm <= gradient_tolerance) {
        out.status = core::Status::kConverged;
        explain(out, recorder != nullptr, "gradient inf-norm %.3e <= %.3e", gnorm,
                      gradient_tolerance);
        break;
      }
      if (it >= max_iterations) {
        out.status = core::Status::kMaxIterations;
        explain(out, recorder != nullptr,
                      "%d iterations done; gradient inf-norm %.3e > %.3e", it, gnorm,
                      gradient_tolerance);
        break;
      }
      if (seconds_since(start) >= time_limit_s) {
        out.status = core::Status::kTimeLimit;
        explain(out, recorder != nullptr,
                      "time limit %.3g s reached after %d iterations", time_limit_s, it);
        break;
      }
      // Backward pass, raising mu until Quu + mu I is positive definite.
      const Clock::time_point backward_start = Clock::now();
      bool ok = backward(mu);
      while (!ok) {
        mu = std::max(options_.regularization_min, mu * options_.regularization_increase);
        if (mu > options_.regularization_max) break;
        ok = backward(mu);
      }
      counters.times.backward_pass_s += seconds_since(backward_start);
      ++it;
      ++counters.iterations;
      if (!ok) {
        out.status = core::Status::kLineSearchFailed;
        explain(out, recorder != nullptr,
                      "Quu + mu I is not positive definite for mu up to %.3g",
                      options_.regularization_max);
        mu = options_.regularization_max;
        break;
      }
      const double predicted = -(dV1_ + dV2_);
      bool polish = false;
      if (predicted <= options_.relative_decrease_tolerance * std::abs(J)) {
        // The model predicts a decrease at rounding level while the gradient is still above
        // tolerance (stiff objectives, e.g. smoothed ones at small eta): take the full
        // Gauss-Newton step if it does not increase the objective beyond rounding noise.
        if (small_steps >= kStallLimit) {
          out.status = core::Status::kConverged;
          explain(out, recorder != nullptr,
                        "predicted decrease %.3e <= %.1e * |objective|", predicted,
                        options_.relative_decrease_tolerance);
          break;
        }
        polish = true;
      }
      // Forward pass with Armijo backtracking.
      const Clock::time_point ls_start = Clock::now();
      double alpha = 1.0;
      bool accepted = false;
      bool any_finite = false;
      double J_trial = J;
      ls_this_iteration = 0;
      // While full steps are being accepted, the full step's trial also evaluates the
      // derivatives there (into d_trial_), taken over if it is accepted; other trials evaluate
      // the objective only. The second derivatives are needed only if another iteration may
      // follow.
      const bool hessians_next = it < max_iterations;
      bool trial_has_derivatives = false;
      const double noise = 1e3 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(J));
      // Linear dynamics without control bounds: the closed-loop trial is affine in alpha,
      // x(alpha) = x + alpha (x(1) - x) and u(alpha) = u + alpha (u(1) - u) (dx_{t+1} =
      // (A + B K_t) dx_t + alpha B k_t from dx_0 = 0). Once the full step's trial is rejected,
      // later trials interpolate between (x, u) and that trial (kept in x_full_, u_full_)
      // instead of rolling out; an accepted interpolated step is rolled out again below, so
      // that x stays a rollout of u.
      const bool affine = linear_ && !problem_.has_control_bounds();
      bool interpolated = false;
      for (int ls = 0; ls < options_.max_line_search_steps; ++ls) {
        if (ls > 0) alpha = next_step(alpha, J, J_trial);
        ++ls_this_iteration;
        ++counters.line_search_steps;
        trial_has_derivatives = ls == 0 && speculate_;
        if (interpolated) {
          J_trial = interpolated_value(objective, u, x, alpha);
        } else {
          J_trial = trial_rollout(objective, u, x, alpha,
                                  !trial_has_derivatives ? Pass::kValue
                                  : hessians_next        ? Pass::kDerivatives
                                                         : Pass::kGradient);
        }
        if (!std::isfinite(J_trial) || !rollout_finite(x_trial_)) continue;
        any_finite = true;
        if (polish) {
          accepted = J_trial <= J + noise;
          break;
        }
        const double expected = -(alpha * dV1_ + alpha * alpha * dV2_);
        if (J_trial < J && J - J_trial >= options_.armijo * std::max(expected, 0.0)) {
          accepted = true;
          break;
        }
        if (ls == 0 && affine) {
          x_full_.swap(x_trial_);  // pointer swaps: no copy, no allocation
          u_full_.swap(u_trial_);
          interpolated = true;
        }
      }
      if (polish && !accepted && any_finite) {
        counters.times.line_search_s += seconds_since(ls_start);
        out.status = core::Status::kConverged;
        explain(out, recorder != nullptr,
                      "predicted decrease %.3e <= %.1e * |objective| and the full step does not "
                      "decrease it further",
                      predicted, options_.relative_decrease_tolerance);
        break;
      }
      counters.times.line_search_s += seconds_since(ls_start);
      if (!accepted) {
        speculate_ = false;
        ++counters.rejected_steps;
        mu = std::max(options_.regularization_min, mu * options_.regularization_increase);
        if (!any_finite) {
          out.status = core::Status::kNumericalError;
          explain(out, recorder != nullptr,
                        "every trial rollout down to step %.3e is not finite; returning the "
                        "last finite iterate",
                        alpha);
          break;
        }
        if (mu > options_.regularization_max) {
          out.status = core::Status::kLineSearchFailed;
          explain(out, recorder != nullptr,
                        "no step decreased the objective (mu = %.3g > regularization_max)", mu);
          mu = options_.regularization_max;
          break;
        }
        continue;
      }
      // Accept. Speculate on the next full step when this one was taken and decreased the
      // objective by at least half of what the model predicted (the model is then good).
      speculate_ = ls_this_iteration == 1 && J - J_trial >= 0.5 * predicted;
      // The step's inf-norm goes only into the iteration record.
      const double step =
          recorder != nullptr ? (u_trial_ - u).cwiseAbs().maxCoeff() : 0.0;
      const double decrease = J - J_trial;
      const double J_old = J;
      u = u_trial_;
      // An interpolated trial's x is not kept: rollout_derivatives() below rolls u out into x
      // (from x0, writing each column before reading it; nothing reads x before that).
      if (!interpolated) x = x_trial_;
      J = J_trial;
      last_objective = J;
      out.objective = J;
      mu *= options_.regularization_decrease;
      if (mu < options_.regularization_min) mu = 0.0;
      if (trial_has_derivatives) {
        const Clock::time_point adjoint_start = Clock::now();
        d_.swap(d_trial_);
        gnorm = adjoint(d_, hessians_next);
        counters.times.derivatives_s += seconds_since(adjoint_start);
      } else if (interpolated) {
        // The step was interpolated: roll u out into x (within the derivatives pass), and
        // take the objective there (it differs from J_trial by rounding).
        J = rollout_derivatives(objective, u, x, &gnorm, hessians_next);
        if (!std::isfinite(J) || !rollout_finite(x)) gnorm = std::numeric_limits<double>::quiet_NaN();
        last_objective = J;
        out.objective = J;
      } else {
        gnorm = derivatives(objective, u, x, hessians_next);
      }
      out.gradient_norm = gnorm;
      if (!std::isfinite(gnorm)) {
        out.status = core::Status::kNumericalError;
        explain(out, recorder != nullptr,
                      "the derivatives at iteration %d are not finite", it);
        break;
      }
      if (recorder != nullptr && !record(recorder, it, J, gnorm, ls_this_iteration, step, x, u, &out)) {
        break;
      }
      if (decrease <= options_.relative_decrease_tolerance * std::abs(J_old)) {
        ++small_steps;
        if (small_steps >= kStallLimit && !polish) {
          out.status = core::Status::kConverged;
          explain(out, recorder != nullptr,
                        "relative decrease %.3e <= %.1e in %d consecutive steps",
                        decrease / std::max(std::abs(J_old), 1e-300),
                        options_.relative_decrease_tolerance, kStallLimit);
          break;
        }
      } else {
        small_steps = 0;
      }
    }
    out.iterations = it;
    return out;
  }

  double gradient(StageObjective& objective,
                  const ocp::ControlTrajectory& u,
                  const ocp::StateTrajectory& x) override {
    return derivatives(objective, u, x);
  }

  bool exact_step(StageObjective& objective,
                  const ocp::ControlTrajectory& u,
                  const ocp::StateTrajectory& x,
                  double rcond,
                  ocp::ControlTrajectory& u_star,
                  ocp::StateTrajectory& x_star,
                  double* value) override {
    if (!backward(0.0, rcond)) return false;
    *value = trial_rollout(objective, u, x, 1.0);
    u_star = u_trial_;
    x_star = x_trial_;
    return true;
  }

 private:
  // Column t of a trajectory as a fixed-size vector.
  Eigen::Map<VecX> xcol(Eigen::MatrixXd& x, int t) const { return {x.col(t).data(), n_}; }
  Eigen::Map<const VecX> xcol(const Eigen::MatrixXd& x, int t) const {
    return {x.col(t).data(), n_};
  }
  Eigen::Map<VecU> ucol(Eigen::MatrixXd& u, int t) const { return {u.col(t).data(), m_}; }
  Eigen::Map<const VecU> ucol(const Eigen::MatrixXd& u, int t) const {
    return {u.col(t).data(), m_};
  }

  // Column t as a plain vector map: the objective's Ref arguments bind to it without the
  // run-time stride checks of a Block.
  static Eigen::Map<const Eigen::VectorXd> col(const Eigen::MatrixXd& m, int t) {
    return {m.data() + static_cast<Eigen::Index>(t) * m.rows(), m.rows()};
  }

  // Whether every entry of the trajectory is finite (one vectorised sum: x * 0 is 0 for finite
  // x and NaN otherwise; Eigen's allFinite() tests entry by entry).
  static bool all_finite(const Eigen::MatrixXd& M) { return (M.array() * 0.0).sum() == 0.0; }

  // Whether the trajectory x of the last rollout (x0 is finite) is finite: from the probe the
  // fixed-size linear step accumulates, else by all_finite().
  bool rollout_finite(const Eigen::MatrixXd& x) const {
    if constexpr (kFast) {
      if (linear_) return rollout_probe_.sum() == 0.0;
    }
    return all_finite(x);
  }

  // x_out(:, t+1) = F_t(x(:, t), u(:, t)); fixed-size products for linear dynamics.
  void step(const ocp::Dynamics& dynamics, int t, const Eigen::MatrixXd& x, const Eigen::MatrixXd& u,
            Eigen::MatrixXd& x_out) {
    if constexpr (kFast) {
      if (linear_) {
        // Straight into the column (aligned: n is even and the trajectory is Eigen-allocated).
        Eigen::Map<VecX> next = xcol(x_out, t + 1);
        detail::product_plus(c_, A_, xcol(x, t), next);
        detail::product(B_, ucol(u, t), next);
        rollout_probe_ += next * 0.0;
        return;
      }
    }
    if (linear_) {
      x_next_fixed_.noalias() = A_ * xcol(x, t);
      x_next_fixed_.noalias() += B_ * ucol(u, t);
      x_next_fixed_ += c_;
      xcol(x_out, t + 1) = x_next_fixed_;
    } else {
      dynamics.step(t, x.col(t), u.col(t), x_out.col(t + 1));
    }
  }

  // What a pass along a trajectory evaluates at each step.
  enum class Pass { kValue, kGradient, kDerivatives };

  // Evaluates the objective at step t of (x, u) (t = T: the terminal step) as `pass` says,
  // writing derivatives into `d` (and the dynamics Jacobians unless they are constant);
  // returns s_t. Flattened, and x_t, u_t go to the objective through the two Refs kept in the
  // workspace (at_x_, at_u_), re-pointed here: a Ref built per call went through Eigen's
  // out-of-line constructor and, after the virtual call, destroyed its empty fallback copy
  // with two free(nullptr) calls (together about 6 % of an iteration's instructions).
  [[gnu::flatten]] double evaluate_step(StageObjective& objective,
                                        Pass pass,
                                        Derivatives& d,
                                        int t,
                                        const ocp::StateTrajectory& x,
                                        const ocp::ControlTrajectory& u) {
    point(at_x_, col(x, t));
    if (t == T_) {
      point(at_u_, Eigen::Map<const Eigen::VectorXd>(no_u_.data(), 0));
      switch (pass) {
        case Pass::kValue: return objective.value(T_, at_x_, at_u_);
        case Pass::kGradient:
          return objective.gradient(T_, at_x_, at_u_, d.lx[T_], no_lu_, d.lxx[T_], no_lux_,
                                    no_luu_);
        case Pass::kDerivatives:
          return objective.derivatives(T_, at_x_, at_u_, d.lx[T_], no_lu_, d.lxx[T_], no_lux_,
                                       no_luu_);
      }
    }
    point(at_u_, col(u, t));
    if (pass == Pass::kValue) return objective.value(t, at_x_, at_u_);
    if (!linear_) {
      problem_.dynamics().linearize(t, at_x_, at_u_, x_next_, d.fx[t], d.fu[t]);
    }
    if (pass == Pass::kGradient) {
      return objective.gradient(t, at_x_, at_u_, d.lx[t], d.lu[t], d.lxx[t], d.lux[t],
                                d.luu[t]);
    }
    return objective.derivatives(t, at_x_, at_u_, d.lx[t], d.lu[t], d.lxx[t], d.lux[t],
                                 d.luu[t]);
  }

  // Points `ref` at the contiguous vector `v` by constructing it anew in place. Its previous
  // state need not be destroyed: bound to contiguous data, a Ref<const VectorXd> never fills
  // its fallback copy, so its destructor (run once, with the workspace) has nothing to free.
  static void point(Eigen::Ref<const Eigen::VectorXd>& ref,
                    const Eigen::Map<const Eigen::VectorXd>& v) {
    ::new (static_cast<void*>(&ref)) Eigen::Ref<const Eigen::VectorXd>(v);
  }

  // Derivatives at (x, u) and the exact gradient dJ/du by the adjoint pass; returns its
  // inf-norm (NaN when anything is not finite). With `hessians` false only the first
  // derivatives are asked for (StageObjective::gradient) and lxx, lux, luu are left
  // unspecified: for the last iterate of a run, where only the gradient norm is needed.
  double derivatives(StageObjective& objective,
                     const ocp::ControlTrajectory& u,
                     const ocp::StateTrajectory& x,
                     bool hessians = true) {
    const Clock::time_point start = Clock::now();
    u_linearized_ = &u;
    x_linearized_ = &x;
    const Pass pass = hessians ? Pass::kDerivatives : Pass::kGradient;
    for (int t = 0; t <= T_; ++t) evaluate_step(objective, pass, d_, t, x, u);
    const double gnorm = adjoint(d_, hessians);
    counters.times.derivatives_s += seconds_since(start);
    return gnorm;
  }

  // Rolls u out into x with the derivatives along the way (into d_); returns the objective
  // and sets *gnorm as derivatives() does. For run() only, which has pointed u_linearized_
  // and x_linearized_ at its (u, x) already.
  double rollout_derivatives(StageObjective& objective,
                             const ocp::ControlTrajectory& u,
                             ocp::StateTrajectory& x,
                             double* gnorm,
                             bool hessians = true) {
    const Clock::time_point start = Clock::now();
    const ocp::Dynamics& dynamics = problem_.dynamics();
    const Pass pass = hessians ? Pass::kDerivatives : Pass::kGradient;
    x.col(0) = problem_.x0();
    rollout_probe_.setZero();
    double J = 0.0;
    for (int t = 0; t < T_; ++t) {
      J += evaluate_step(objective, pass, d_, t, x, u);
      step(dynamics, t, x, u, x);
    }
    J += evaluate_step(objective, pass, d_, T_, x, u);
    *gnorm = adjoint(d_, hessians);
    counters.times.derivatives_s += seconds_since(start);
    return J;
  }

  // The adjoint pass over `d`: p_T = lx_T, grad_t = lu_t + fu_t' p_{t+1},
  // p_t = lx_t + fx_t' p_{t+1}; returns max_t |grad_t|_inf, NaN when a gradient (or, with
  // `hessians`, a second derivative) is not finite.
  double adjoint(const Derivatives& d, bool hessians) {
    if constexpr (kFast) {
      return adjoint_fixed(d, hessians);
    } else {
      return adjoint_general(d, hessians);
    }
  }

  // adjoint() for fixed sizes: the products through the kernels, and the finiteness of
  // everything read in one test at the end (detail::FiniteProbe: x * 0 is 0 for every finite x
  // and NaN otherwise, so the sum of those products is 0 exactly when every entry is finite).
  double adjoint_fixed(const Derivatives& d, bool hessians) {
    double gnorm = 0.0;
    VecX* p = &p_;  // p_{t+1} and p_t alternate between the two buffers
    VecX* p_next = &p_next_;
    *p = d.lx[T_];
    detail::FiniteProbe probe;
    if (hessians) probe.add(d.lxx[T_]);
    const bool bounds = problem_.has_control_bounds();
    for (int t = T_ - 1; t >= 0; --t) {
      detail::transposed_product_plus(d.lu[t], d.fu[t], *p, grad_u_);
      // grad_u_ was just stored entry by entry: read it so (packet loads would wait).
      probe.add_entries(grad_u_);
      if (hessians) {
        probe.add(d.lxx[t]);
        probe.add(d.lux[t]);
        probe.add(d.luu[t]);
      }
      gnorm = std::max(gnorm, bounds ? projected_norm(u_linearized_->col(t))
                                     : detail::abs_max_entry(grad_u_));
      if (linear_) {
        detail::product_plus(d.lx[t], At_, *p, *p_next);  // A' stored: packets, no dot products
      } else {
        detail::transposed_product_plus(d.lx[t], d.fx[t], *p, *p_next);
      }
      std::swap(p, p_next);
    }
    return probe.finite() ? gnorm : std::numeric_limits<double>::quiet_NaN();
  }

  double adjoint_general(const Derivatives& d, bool hessians) {
    double gnorm = 0.0;
    p_ = d.lx[T_];
    bool finite = !hessians || d.lxx[T_].allFinite();
    for (int t = T_ - 1; t >= 0; --t) {
      if (!linear_) {
        At_ = d.fx[t].transpose();
        Bt_ = d.fu[t].transpose();
      }
      grad_u_ = d.lu[t];
      grad_u_.noalias() += Bt_ * p_;
      finite = finite && grad_u_.allFinite();
      if (hessians) {
        finite = finite && d.lxx[t].allFinite() && d.lux[t].allFinite() && d.luu[t].allFinite();
      }
      if (finite) {
        gnorm = std::max(gnorm, problem_.has_control_bounds()
                                    ? projected_norm(u_linearized_->col(t))
                                    : grad_u_.cwiseAbs().maxCoeff());
      }
      p_next_ = d.lx[t];
      p_next_.noalias() += At_ * p_;
      p_.swap(p_next_);
    }
    return finite ? gnorm : std::numeric_limits<double>::quiet_NaN();
  }

  // Riccati-like backward pass with Quu + mu I; false when that is not positive definite.
  bool backward(double mu_value, double rcond = 0.0) {
    if constexpr (kFast) {
      return backward_fixed(mu_value, rcond);
    } else {
      return backward_general(mu_value, rcond);
    }
  }

  // The backward pass for fixed sizes. Per step: Vxx A and Vxx B once each, then
  // Qxx = lxx + A'(Vxx A) on its lower triangle, Qxu = Qux' = lux' + A'(Vxx B) (column-major,
  // so that it vectorises), Quu = luu + B'(Vxx B) on its lower triangle; the gains from the
  // inverse of Quu + mu I, and the value update on the lower triangle of Vxx, mirrored. Sums
  // start from their first term where it is stored (lx, lxx, Qx, Qxx, ...) instead of a copy.
  bool backward_fixed(double mu_value, double rcond) {
    using detail::Combine;
    using detail::Part;
    using detail::Side;
    Vx_ = d_.lx[T_];
    Vxx_ = d_.lxx[T_];
    detail::mirror_lower(Vxx_);
    dV1_ = 0.0;
    dV2_ = 0.0;
    for (int t = T_ - 1; t >= 0; --t) {
      const MatXX& A = d_.fx[t];
      const MatXU& B = d_.fu[t];
      // Vxx_ (full, symmetric) and Vx_ are the value function's derivatives at t + 1.
      if (linear_) {
        detail::product<Part::kFull, Combine::kAssign, Side::kBroadcast>(Vxx_, A_packets_,
                                                                         VxxFx_);
        detail::product<Part::kFull, Combine::kAssign, Side::kBroadcast>(Vxx_, B_packets_,
                                                                         VxxFu_);
      } else {
        At_ = A.transpose();
        detail::product<Part::kFull, Combine::kAssign>(Vxx_, A, VxxFx_);
        detail::product<Part::kFull, Combine::kAssign>(Vxx_, B, VxxFu_);
      }
      detail::product_plus(d_.lx[t], At_, Vx_, Qx_);  // A' stored: packets, no dot products
      detail::transposed_product_plus(d_.lu[t], B, Vx_, Qu_);
      detail::product_plus<Part::kLower>(d_.lxx[t], At_, VxxFx_, Qxx_);
      detail::transposed_start_product_plus(d_.lux[t], At_, VxxFu_, Qxu_);  // lux' + A'(Vxx B)
      detail::transposed_product_plus<Part::kLower>(d_.luu[t], B, VxxFu_, Quu_);
      // Here Qxx_ (lower triangle), Qxu_ = Qux' and Quu_ (lower triangle) are complete: terms
      // of the Q-function that do not come from lx, lxx, ..., A and B are added at this point.
      if (second_order) add_dynamics_curvature_transposed(t);
      detail::mirror_lower(Quu_);
      if (!gains_fixed(t, mu_value, rcond)) return false;
      const VecU& k = k_[t];
      const MatXU& Kt = Kt_steps_[t];  // K'
      detail::scalar_product(Quu_, k, Quu_k_);
      dV1_ += detail::scalar_dot(k, Qu_);
      dV2_ += 0.5 * detail::scalar_dot(k, Quu_k_);
      if (gains_minimise_) {
        // K = -Quu^-1 Qux, k = -Quu^-1 Qu: Vx = Qx + Qux'k, Vxx = Qxx + Qux'K.
        detail::product_plus(Qx_, Qxu_, k, Vx_);
        detail::product_plus<Part::kLower, Side::kTransposed>(Qxx_, Qxu_, Kt, Vxx_);
      } else {
        // Vx += K'(Quu k + Qu) + Qux'k, Vxx += (K'Quu + Qux')K + K'Qux.
        Quu_k_ += Qu_;
        detail::product_plus(Qx_, Kt, Quu_k_, Vx_);
        detail::product(Qxu_, k, Vx_);
        detail::product_plus(Qxu_, Kt, Quu_, W_);
        detail::product_plus<Part::kLower, Side::kTransposed>(Qxx_, W_, Kt, Vxx_);
        detail::product<Part::kLower, Combine::kAdd, Side::kTransposed>(Kt, Qxu_, Vxx_);
      }
      detail::mirror_lower(Vxx_);
      if (!std::isfinite(dV1_)) return false;
    }
    return true;
  }

  // gains() for the fixed sizes from Qxu_ instead of Qux_: k_[t] and Kt_steps_[t] = K_t' (the
  // layout of the backward pass's products and the forward pass's dot products; K_[t] is set
  // only by box_gains).
  bool gains_fixed(int t, double mu_value, double rcond) {
    if (problem_.has_control_bounds()) box_k_.setZero();  // as in gains()
    VecU& k = k_[t];
    MatXU& Kt = Kt_steps_[t];
    double d_min = 0.0, d_max = 0.0;
    // Quu_inv_ = -(Quu + mu I)^-1.
    if (!small_spd_inverse<Nu, true>(Quu_, mu_value, Quu_inv_, &d_min, &d_max)) return false;
    if (rcond > 0.0 && !(d_min / d_max > rcond)) return false;  // squared Cholesky pivots
    detail::scalar_product(Quu_inv_, Qu_, k);
    // K' = -Qux'(Quu + mu I)^-1 (the inverse is symmetric).
    detail::product<detail::Part::kFull, detail::Combine::kAssign>(Qxu_, Quu_inv_, Kt);
    if (problem_.has_control_bounds() && !inside_box(t)) {
      gains_minimise_ = false;
      Quu_reg_ = Quu_;
      Quu_reg_.diagonal().array() += mu_value;
      Qux_ = Qxu_.transpose();
      if (!box_gains(t)) return false;
      Kt = K_[t].transpose();
      return true;
    }
    gains_minimise_ = mu_value == 0.0;
    return true;
  }

  // The backward pass for dynamic sizes. Every product has a column-major left factor
  // (transposes are copied first).
  bool backward_general(double mu_value, double rcond) {
    Vx_ = d_.lx[T_];
    Vxx_ = d_.lxx[T_];
    dV1_ = 0.0;
    dV2_ = 0.0;
    for (int t = T_ - 1; t >= 0; --t) {
      const MatXX& A = d_.fx[t];
      const MatXU& B = d_.fu[t];
      if (!linear_) {
        At_ = A.transpose();
        Bt_ = B.transpose();
      }
      Qx_ = d_.lx[t];
      Qx_.noalias() += At_ * Vx_;
      Qu_ = d_.lu[t];
      Qu_.noalias() += Bt_ * Vx_;
      VxxFx_.noalias() = Vxx_ * A;
      VxxFu_.noalias() = Vxx_ * B;
      Qxx_ = d_.lxx[t];
      Qxx_.noalias() += At_ * VxxFx_;
      Qux_ = d_.lux[t];
      Qux_.noalias() += Bt_ * VxxFx_;
      Quu_ = d_.luu[t];
      Quu_.noalias() += Bt_ * VxxFu_;
      if (second_order) add_dynamics_curvature(t);
      if (!gains(t, mu_value, rcond)) return false;
      const VecU& k = k_[t];
      const MatUX& K = K_[t];
      Quu_k_.noalias() = Quu_ * k;
      dV1_ += k.dot(Qu_);
      dV2_ += 0.5 * k.dot(Quu_k_);
      Qxu_ = Qux_.transpose();
      Vx_ = Qx_;
      Vxx_ = Qxx_;
      if (gains_minimise_) {
        // K = -Quu^-1 Qux, k = -Quu^-1 Qu: the general update below reduces to this.
        Vx_.noalias() += Qxu_ * k;
        Vxx_.noalias() += Qxu_ * K;
      } else {
        // Vx += K'Quu k + K'Qu + Qux'k, Vxx += K'Quu K + K'Qux + Qux'K.
        Kt_ = K.transpose();
        Vx_.noalias() += Kt_ * Quu_k_;
        Vx_.noalias() += Kt_ * Qu_;
        Vx_.noalias() += Qxu_ * k;
        QuuK_.noalias() = Quu_ * K;
        Vxx_.noalias() += Kt_ * QuuK_;
        tmp_xx_.noalias() = Qxu_ * K;
        Vxx_ += tmp_xx_;
        Vxx_ += tmp_xx_.transpose();
      }
      // Vxx is symmetric up to rounding: keep its lower triangle (the one Cholesky reads).
      symmetrize_from_lower(Vxx_);
      if (!std::isfinite(dV1_)) return false;
    }
    return true;
  }

  // Copies the strict lower triangle of the square V into its upper one.
  void symmetrize_from_lower(MatXX& V) const {
    const int n = static_cast<int>(V.rows());
    for (int j = 1; j < n; ++j) {
      for (int i = 0; i < j; ++i) V(i, j) = V(j, i);
    }
  }

  // The gains of step t from Qu_, Qux_, Quu_: k_[t] = -(Quu + mu I)^-1 Qu,
  // K_[t] = -(Quu + mu I)^-1 Qux. False when Quu + mu I is not positive definite (or, with
  // rcond > 0, when its squared Cholesky pivot ratio is at most rcond). Sets gains_minimise_
  // when the gains minimise the unregularised model exactly (mu = 0), which lets backward()
  // use the short value update.
  bool gains(int t, double mu_value, double rcond) {
    Quu_reg_ = Quu_;
    Quu_reg_.diagonal().array() += mu_value;
    // The box QP starts from k = 0 (u_t itself, feasible). Warm starts from the previous
    // iteration's k_t were tried: on the thrust-limited satellite's LQ part they ended a cold
    // solve with the regularisation at its maximum, far from the optimum.
    if (problem_.has_control_bounds()) box_k_.setZero();
    VecU& k = k_[t];
    MatUX& K = K_[t];
    if constexpr (Nu != Eigen::Dynamic && Nu <= 4) {
      // Explicit inverse of the small Quu from its unrolled Cholesky factor: much cheaper than
      // Eigen's LLT and blocked triangular solves for a matrix right-hand side.
      double d_min = 0.0, d_max = 0.0;
      if (!small_spd_inverse<Nu>(Quu_reg_, 0.0, Quu_inv_, &d_min, &d_max)) return false;
      if (rcond > 0.0 && !(d_min / d_max > rcond)) return false;  // squared Cholesky pivots
      k.noalias() = -Quu_inv_ * Qu_;
      K.noalias() = -Quu_inv_ * Qux_;
    } else {
      llt_.compute(Quu_reg_);
      if (llt_.info() != Eigen::Success) return false;
      if (rcond > 0.0) {
        const double ratio =
            llt_.matrixLLT().diagonal().minCoeff() / llt_.matrixLLT().diagonal().maxCoeff();
        if (!(ratio * ratio > rcond)) return false;
      }
      k = llt_.solve(Qu_);
      k *= -1.0;
      K = llt_.solve(Qux_);
      K *= -1.0;
    }
    if (problem_.has_control_bounds() && !inside_box(t)) {
      gains_minimise_ = false;
      return box_gains(t);
    }
    gains_minimise_ = mu_value == 0.0;
    return true;
  }

  // u_trial = u + alpha k + K (x_trial - x), rolled out into x_trial; returns the objective.
  // With a pass other than kValue, the derivatives at the trial point go into d_trial_.
  double trial_rollout(StageObjective& objective,
                       const ocp::ControlTrajectory& u,
                       const ocp::StateTrajectory& x,
                       double alpha,
                       Pass pass = Pass::kValue) {
    const ocp::Dynamics& dynamics = problem_.dynamics();
    x_trial_.col(0) = problem_.x0();
    rollout_probe_.setZero();
    double J = 0.0;
    for (int t = 0; t < T_; ++t) {
      dx_ = xcol(x_trial_, t) - xcol(x, t);
      Eigen::Map<VecU> u_t = ucol(u_trial_, t);
      if constexpr (kFast) {
        // K dx as dot products of the columns of K' with dx (packets of dx), added entry by
        // entry where the control goes: a copy from u_step_ would load as packets what the
        // products have just stored entry by entry, and wait for those stores to retire.
        if (problem_.has_control_bounds()) {
          u_step_ = ucol(u, t) + alpha * k_[t];
          detail::transposed_product(Kt_steps_[t], dx_, u_step_);
          u_t = u_step_.cwiseMax(problem_.control_min()).cwiseMin(problem_.control_max());
        } else {
          u_t = ucol(u, t) + alpha * k_[t];
          detail::transposed_product(Kt_steps_[t], dx_, u_t);
        }
      } else {
        u_t = ucol(u, t) + alpha * k_[t];
        u_t.noalias() += K_[t] * dx_;
        if (problem_.has_control_bounds()) {
          u_t = u_t.cwiseMax(problem_.control_min()).cwiseMin(problem_.control_max());
        }
      }
      J += evaluate_step(objective, pass, d_trial_, t, x_trial_, u_trial_);
      step(dynamics, t, x_trial_, u_trial_, x_trial_);
    }
    return J + evaluate_step(objective, pass, d_trial_, T_, x_trial_, u_trial_);
  }

  // The trial of step alpha when it is affine in alpha (see run()): x_trial =
  // x + alpha (x_full - x), u_trial = u + alpha (u_full - u) with (x_full, u_full) the full
  // step's trial; returns the objective there. The probe of rollout_finite() is set as a
  // rollout sets it.
  double interpolated_value(StageObjective& objective,
                            const ocp::ControlTrajectory& u,
                            const ocp::StateTrajectory& x,
                            double alpha) {
    rollout_probe_.setZero();
    double J = 0.0;
    for (int t = 0; t <= T_; ++t) {
      Eigen::Map<VecX> x_t = xcol(x_trial_, t);
      x_t = xcol(x, t) + alpha * (xcol(x_full_, t) - xcol(x, t));
      if constexpr (kFast) rollout_probe_ += x_t * 0.0;
      if (t < T_) ucol(u_trial_, t) = ucol(u, t) + alpha * (ucol(u_full_, t) - ucol(u, t));
      J += evaluate_step(objective, Pass::kValue, d_trial_, t, x_trial_, u_trial_);
    }
    return J;
  }

  // The step after the rejected trial of step alpha with objective J_alpha (J at alpha = 0):
  // backtrack * alpha, or with IlqrOptions::interpolate_backtracking the minimiser of the
  // quadratic through J, the predicted slope dV1_ at 0 and J_alpha, kept within
  // [min(0.1, backtrack), backtrack] * alpha (and backtrack * alpha when the quadratic is not
  // convex or J_alpha is not finite).
  double next_step(double alpha, double J, double J_alpha) const {
    const double upper = options_.backtrack * alpha;
    if (!options_.interpolate_backtracking || !std::isfinite(J_alpha)) return upper;
    const double slope = dV1_;  // d/dalpha of the model at 0 (< 0 for a descent step)
    const double curvature = J_alpha - J - slope * alpha;  // c alpha^2 of the quadratic
    if (!(slope < 0.0) || !(curvature > 0.0)) return upper;
    const double lower = std::min(0.1, options_.backtrack) * alpha;
    const double minimiser = -slope * alpha * alpha / (2.0 * curvature);
    return std::min(upper, std::max(lower, minimiser));
  }

  // Control bounds (Tassa, Mansard & Todorov 2014): k_t solves the box QP
  //   min 0.5 k'(Quu + mu I)k + Qu'k  s.t.  u_min - u_t <= k <= u_max - u_t
  // by projected Newton from k = 0 (set in box_k_ by gains()); K_t = -H_ff^-1 Qux on the free
  // rows and 0 on the clamped ones. Called only when the unconstrained step leaves the box.
  // False when H_ff is not positive definite.
  bool box_gains(int t) {
    const auto u_t = u_linearized_->col(t);
    box_lo_ = problem_.control_min() - u_t;
    box_hi_ = problem_.control_max() - u_t;
    const BoxQpStatus status = box_qp_.solve(Quu_reg_, Qu_, box_lo_, box_hi_, box_k_);
    if (status == BoxQpStatus::kNotPositiveDefinite) return false;
    k_[t] = box_k_;
    MatUX& K = K_[t];
    if (!box_qp_.has_factor()) {
      K.setZero();  // every component clamped
      return box_k_.allFinite();
    }
    box_rhs_ = Qux_;
    for (int i = 0; i < m_; ++i) {
      if (!box_qp_.free_set()[i]) box_rhs_.row(i).setZero();
    }
    K = box_qp_.free_factor().solve(box_rhs_);
    K *= -1.0;
    return box_k_.allFinite();
  }

  // True when u_t + k_t (k_t the unconstrained minimiser of the step's model) lies in the box:
  // then it solves the box QP too and the unconstrained gains stand.
  bool inside_box(int t) const {
    const auto u_t = u_linearized_->col(t);
    const VecU& k = k_[t];
    for (int i = 0; i < m_; ++i) {
      const double v = u_t[i] + k[i];
      if (!(v >= problem_.control_min()[i] && v <= problem_.control_max()[i])) return false;
    }
    return true;
  }

  // Inf-norm of the KKT residual of the box at u_t for the gradient grad_u_: a component at a
  // bound whose gradient points out of the box counts 0.
  double projected_norm(const Eigen::Ref<const Eigen::VectorXd>& u_t) const {
    const Eigen::VectorXd& lo = problem_.control_min();
    const Eigen::VectorXd& hi = problem_.control_max();
    double norm = 0.0;
    for (int i = 0; i < m_; ++i) {
      const double g = grad_u_[i];
      const bool held = (g > 0.0 && u_t[i] <= lo[i]) || (g < 0.0 && u_t[i] >= hi[i]);
      if (!held) norm = std::max(norm, std::abs(g));
    }
    return norm;
  }

  // Records row `iteration`; false (with status set) when the callback asks to stop.
  bool record(IlqrRecorder* recorder,
              int iteration,
              double J,
              double gnorm,
              int line_search_steps,
              double step,
              const ocp::StateTrajectory& x,
              const ocp::ControlTrajectory& u,
              IlqrRun* out) {
    core::IterationRecord r;
    r.iteration = iteration;
    r.objective = recorder->true_objective != nullptr ? recorder->true_objective->total(x, u) : J;
    out->true_objective = r.objective;
    r.stationarity = gnorm;
    r.inner_iterations = line_search_steps;
    r.step_norm = step;
    r.time_s = seconds_since(recorder->start);
    if (recorder->history != nullptr && recorder->history->size() < recorder->history->capacity()) {
      recorder->history->push_back(r);
    }
    if (recorder->log != nullptr) recorder->log->row(r);
    if (recorder->callback != nullptr && *recorder->callback && !(*recorder->callback)(r)) {
      out->status = core::Status::kUserStop;
      std::snprintf(out->reason, sizeof(out->reason), "the callback stopped the solve at iteration %d",
                    iteration);
      return false;
    }
    return true;
  }

  const ocp::Problem& problem_;
  IlqrOptions options_;  // a copy: the owning Ilqr may move
  int T_, n_, m_;
  Derivatives d_;        // at the current iterate
  Derivatives d_trial_;  // at the full-step trial point (taken over when it is accepted)
  std::vector<VecU> k_;
  std::vector<MatUX> K_;       // the general code's gains (fixed sizes: box_gains only)
  std::vector<MatXU> Kt_steps_;  // K_t' (fixed sizes, kFast)
  Eigen::MatrixXd x_trial_, u_trial_;
  Eigen::MatrixXd x_full_, u_full_;  // the rejected full step's trial (linear dynamics)
  Eigen::VectorXd x_next_;
  Eigen::VectorXd no_u_, no_lu_;
  // The objective's x and u arguments in evaluate_step() (point()).
  Eigen::Ref<const Eigen::VectorXd> at_x_{Eigen::Map<const Eigen::VectorXd>(nullptr, 0)};
  Eigen::Ref<const Eigen::VectorXd> at_u_{Eigen::Map<const Eigen::VectorXd>(nullptr, 0)};
  Eigen::MatrixXd no_lux_, no_luu_;
  VecX Vx_;
  MatXX Vxx_;
  VecX Qx_;
  VecU Qu_;
  MatXX Qxx_;
  MatUX Qux_;
  MatUU Quu_, Quu_reg_, Quu_inv_;
  MatXX VxxFx_;
  MatXU VxxFu_;
  MatUX QuuK_;
  VecU Quu_k_;
  MatXX tmp_xx_;
  VecX p_, p_next_;
  VecU grad_u_;
  VecX dx_;
  VecU u_step_;  // the trial control of a step before clamping to the bounds (fixed sizes)
  VecX x_next_fixed_;
  Eigen::LLT<MatUU> llt_;
  MatXX A_;
  MatXU B_;
  VecX c_;
  // A and B of linear dynamics as packets of duplicated entries (fixed sizes, kFast).
  struct NoPackets {};
  std::conditional_t<kFast, detail::Broadcast<Nx, Nx>, NoPackets> A_packets_;
  std::conditional_t<kFast, detail::Broadcast<Nx, Nu>, NoPackets> B_packets_;
  MatXX At_;        // A' (constant for linear dynamics, else of the step in the backward pass)
  MatUX Bt_;        // B'
  MatXU Qxu_, Kt_;  // Qux', K'
  MatXU W_;         // K'Quu + Qux' (the backward pass's general value update)
  VecX rollout_probe_;  // sum of x_t * 0 over the last rollout (fixed-size linear steps)
  double dV1_ = 0.0, dV2_ = 0.0;
  bool gains_minimise_ = false;
  bool speculate_ = true;  // the last line search took the full step
  bool linear_;
  // Control bounds.
  BoxQp<Nu> box_qp_;
  VecU box_lo_, box_hi_, box_k_;
  MatUX box_rhs_;
  const ocp::ControlTrajectory* u_linearized_ = nullptr;  // the iterate of run() / derivatives()
  const ocp::StateTrajectory* x_linearized_ = nullptr;    // its rollout

  // DDP (IlqrOptions::second_order_dynamics): Qxx, Qux, Quu of step t get the dynamics'
  // curvature sum_i V_x,i d2F_t,i, with Vx_ still the value gradient at t + 1.
  void add_dynamics_curvature(int t) {
    problem_.dynamics().add_second_order(t, xcol(*x_linearized_, t), ucol(*u_linearized_, t),
                                         Vx_, Qxx_, Qux_, Quu_);
  }
  // The same for backward_fixed, which forms Qxu_ = Qux' (Qux_ is scratch there).
  void add_dynamics_curvature_transposed(int t) {
    Qux_.setZero();
    add_dynamics_curvature(t);
    Qxu_ += Qux_.transpose();
  }
};

/// The workspace for the problem's sizes: fixed-size code for common (n, m), else dynamic.
std::unique_ptr<IlqrWorkspace> make_ilqr_workspace(const ocp::Problem& problem,
                                                   const IlqrOptions& options);

}  // namespace tron::solvers
