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
#include <cstdio>
#include <limits>
#include <vector>

#include "tron/core/iteration_log.hpp"
#include "tron/core/iteration_record.hpp"
#include "tron/core/status.hpp"
#include "tron/ocp/problem.hpp"
#include "tron/solvers/active_piece_objective.hpp"
#include "tron/solvers/ilqr.hpp"
#include "tron/solvers/stage_objective.hpp"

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
  char reason[200] = {0};
};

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
  double setup_time_s = 0.0;
  double last_objective = std::numeric_limits<double>::quiet_NaN();
  std::unique_ptr<ActivePieceObjective> true_objective;  // for history rows
};

/// Consecutive steps with a relative decrease below tolerance before iLQR stops (kConverged).
inline constexpr int kStallLimit = 3;

template <int Nx, int Nu>
class IlqrWorkspaceT final : public IlqrWorkspace {
 public:
  using VecX = Eigen::Matrix<double, Nx, 1>;
  using VecU = Eigen::Matrix<double, Nu, 1>;
  using MatXX = Eigen::Matrix<double, Nx, Nx>;
  using MatXU = Eigen::Matrix<double, Nx, Nu>;
  using MatUX = Eigen::Matrix<double, Nu, Nx>;
  using MatUU = Eigen::Matrix<double, Nu, Nu>;

  IlqrWorkspaceT(const ocp::Problem& problem, const IlqrOptions& options)
      : problem_(problem),
        options_(options),
        T_(problem.horizon()),
        n_(problem.state_dim()),
        m_(problem.control_dim()),
        fx_(T_, MatXX::Zero(n_, n_)),
        fu_(T_, MatXU::Zero(n_, m_)),
        lx_(T_ + 1, VecX::Zero(n_)),
        lu_(T_, VecU::Zero(m_)),
        lxx_(T_ + 1, MatXX::Zero(n_, n_)),
        lux_(T_, MatUX::Zero(m_, n_)),
        luu_(T_, MatUU::Zero(m_, m_)),
        k_(T_, VecU::Zero(m_)),
        K_(T_, MatUX::Zero(m_, n_)),
        x_trial_(n_, T_ + 1),
        u_trial_(m_, T_),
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
        x_next_fixed_(n_),
        llt_(m_),
        A_(n_, n_),
        B_(n_, m_),
        c_(n_),
        At_(n_, n_),
        Bt_(m_, n_),
        Qxu_(n_, m_),
        Kt_(n_, m_),
        linear_(problem.dynamics().is_linear()) {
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

    double J = rollout_value(objective, u, x);
    last_objective = J;
    out.objective = J;
    if (!std::isfinite(J) || !x.allFinite()) {
      out.status = core::Status::kNumericalError;
      std::snprintf(out.reason, sizeof(out.reason),
                    "the rollout of the initial controls is not finite");
      return out;
    }
    double gnorm = derivatives(objective, u, x);
    out.gradient_norm = gnorm;
    if (!std::isfinite(gnorm)) {
      out.status = core::Status::kNumericalError;
      std::snprintf(out.reason, sizeof(out.reason),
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
        std::snprintf(out.reason, sizeof(out.reason), "gradient inf-norm %.3e <= %.3e", gnorm,
                      gradient_tolerance);
        break;
      }
      if (it >= max_iterations) {
        out.status = core::Status::kMaxIterations;
        std::snprintf(out.reason, sizeof(out.reason),
                      "%d iterations done; gradient inf-norm %.3e > %.3e", it, gnorm,
                      gradient_tolerance);
        break;
      }
      if (seconds_since(start) >= time_limit_s) {
        out.status = core::Status::kTimeLimit;
        std::snprintf(out.reason, sizeof(out.reason),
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
        std::snprintf(out.reason, sizeof(out.reason),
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
          std::snprintf(out.reason, sizeof(out.reason),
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
      const double noise = 1e3 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(J));
      for (int ls = 0; ls < options_.max_line_search_steps; ++ls, alpha *= options_.backtrack) {
        ++ls_this_iteration;
        ++counters.line_search_steps;
        J_trial = trial_rollout(objective, u, x, alpha);
        if (!std::isfinite(J_trial) || !x_trial_.allFinite()) continue;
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
      }
      if (polish && !accepted && any_finite) {
        counters.times.line_search_s += seconds_since(ls_start);
        out.status = core::Status::kConverged;
        std::snprintf(out.reason, sizeof(out.reason),
                      "predicted decrease %.3e <= %.1e * |objective| and the full step does not "
                      "decrease it further",
                      predicted, options_.relative_decrease_tolerance);
        break;
      }
      counters.times.line_search_s += seconds_since(ls_start);
      if (!accepted) {
        ++counters.rejected_steps;
        mu = std::max(options_.regularization_min, mu * options_.regularization_increase);
        if (!any_finite) {
          out.status = core::Status::kNumericalError;
          std::snprintf(out.reason, sizeof(out.reason),
                        "every trial rollout down to step %.3e is not finite; returning the "
                        "last finite iterate",
                        alpha / options_.backtrack);
          break;
        }
        if (mu > options_.regularization_max) {
          out.status = core::Status::kLineSearchFailed;
          std::snprintf(out.reason, sizeof(out.reason),
                        "no step decreased the objective (mu = %.3g > regularization_max)", mu);
          mu = options_.regularization_max;
          break;
        }
        continue;
      }
      // Accept.
      const double step = (u_trial_ - u).cwiseAbs().maxCoeff();
      const double decrease = J - J_trial;
      const double J_old = J;
      u = u_trial_;
      x = x_trial_;
      J = J_trial;
      last_objective = J;
      out.objective = J;
      mu *= options_.regularization_decrease;
      if (mu < options_.regularization_min) mu = 0.0;
      // The second derivatives are needed only if another iteration may follow.
      gnorm = derivatives(objective, u, x, /*hessians=*/it < max_iterations);
      out.gradient_norm = gnorm;
      if (!std::isfinite(gnorm)) {
        out.status = core::Status::kNumericalError;
        std::snprintf(out.reason, sizeof(out.reason),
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
          std::snprintf(out.reason, sizeof(out.reason),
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

  // x_out(:, t+1) = F_t(x(:, t), u(:, t)); fixed-size products for linear dynamics.
  void step(const ocp::Dynamics& dynamics, int t, const Eigen::MatrixXd& x, const Eigen::MatrixXd& u,
            Eigen::MatrixXd& x_out) {
    if (linear_) {
      x_next_fixed_.noalias() = A_ * xcol(x, t);
      x_next_fixed_.noalias() += B_ * ucol(u, t);
      x_next_fixed_ += c_;
      xcol(x_out, t + 1) = x_next_fixed_;
    } else {
      dynamics.step(t, x.col(t), u.col(t), x_out.col(t + 1));
    }
  }

  // Rolls u out into x; returns the objective.
  double rollout_value(StageObjective& objective,
                       const ocp::ControlTrajectory& u,
                       ocp::StateTrajectory& x) {
    const ocp::Dynamics& dynamics = problem_.dynamics();
    x.col(0) = problem_.x0();
    double J = 0.0;
    for (int t = 0; t < T_; ++t) {
      J += objective.value(t, x.col(t), u.col(t));
      step(dynamics, t, x, u, x);
    }
    return J + objective.value(T_, x.col(T_), no_u_);
  }

  // Derivatives at (x, u) and the exact gradient dJ/du by the adjoint pass; returns its
  // inf-norm (NaN when anything is not finite). With `hessians` false only the first
  // derivatives are asked for (StageObjective::gradient) and lxx_, lux_, luu_ are left
  // unspecified: for the last iterate of a run, where only the gradient norm is needed.
  double derivatives(StageObjective& objective,
                     const ocp::ControlTrajectory& u,
                     const ocp::StateTrajectory& x,
                     bool hessians = true) {
    const Clock::time_point start = Clock::now();
    const ocp::Dynamics& dynamics = problem_.dynamics();
    for (int t = 0; t < T_; ++t) {
      if (!linear_ || !linear_cached_) {
        dynamics.linearize(t, x.col(t), u.col(t), x_next_, fx_[t], fu_[t]);
      }
      if (hessians) {
        objective.derivatives(t, x.col(t), u.col(t), lx_[t], lu_[t], lxx_[t], lux_[t], luu_[t]);
      } else {
        objective.gradient(t, x.col(t), u.col(t), lx_[t], lu_[t], lxx_[t], lux_[t], luu_[t]);
      }
    }
    if (hessians) {
      objective.derivatives(T_, x.col(T_), no_u_, lx_[T_], no_lu_, lxx_[T_], no_lux_, no_luu_);
    } else {
      objective.gradient(T_, x.col(T_), no_u_, lx_[T_], no_lu_, lxx_[T_], no_lux_, no_luu_);
    }
    if (linear_) linear_cached_ = true;
    // Adjoint: p_T = lx_T, grad_t = lu_t + fu_t' p_{t+1}, p_t = lx_t + fx_t' p_{t+1}.
    double gnorm = 0.0;
    p_ = lx_[T_];
    bool finite = !hessians || lxx_[T_].allFinite();
    for (int t = T_ - 1; t >= 0; --t) {
      if (!linear_) {
        At_ = fx_[t].transpose();
        Bt_ = fu_[t].transpose();
      }
      grad_u_ = lu_[t];
      grad_u_.noalias() += Bt_ * p_;
      finite = finite && grad_u_.allFinite();
      if (hessians) {
        finite = finite && lxx_[t].allFinite() && lux_[t].allFinite() && luu_[t].allFinite();
      }
      if (finite) gnorm = std::max(gnorm, grad_u_.cwiseAbs().maxCoeff());
      p_next_ = lx_[t];
      p_next_.noalias() += At_ * p_;
      p_.swap(p_next_);
    }
    counters.times.derivatives_s += seconds_since(start);
    return finite ? gnorm : std::numeric_limits<double>::quiet_NaN();
  }

  // Riccati-like backward pass with Quu + mu I; false when that is not positive definite.
  // Every product has a column-major left factor (transposes are copied first), so that the
  // fixed-size products vectorise.
  bool backward(double mu_value, double rcond = 0.0) {
    Vx_ = lx_[T_];
    Vxx_ = lxx_[T_];
    dV1_ = 0.0;
    dV2_ = 0.0;
    for (int t = T_ - 1; t >= 0; --t) {
      const MatXX& A = fx_[t];
      const MatXU& B = fu_[t];
      if (!linear_) {
        At_ = A.transpose();
        Bt_ = B.transpose();
      }
      Qx_ = lx_[t];
      Qx_.noalias() += At_ * Vx_;
      Qu_ = lu_[t];
      Qu_.noalias() += Bt_ * Vx_;
      VxxFx_.noalias() = Vxx_ * A;
      VxxFu_.noalias() = Vxx_ * B;
      Qxx_ = lxx_[t];
      Qxx_.noalias() += At_ * VxxFx_;
      Qux_ = lux_[t];
      Qux_.noalias() += Bt_ * VxxFx_;
      Quu_ = luu_[t];
      Quu_.noalias() += Bt_ * VxxFu_;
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
      tmp_xx_ = Vxx_.transpose();
      Vxx_ += tmp_xx_;
      Vxx_ *= 0.5;
      if (!std::isfinite(dV1_)) return false;
    }
    return true;
  }

  // The gains of step t from Qu_, Qux_, Quu_: k_[t] = -(Quu + mu I)^-1 Qu,
  // K_[t] = -(Quu + mu I)^-1 Qux. False when Quu + mu I is not positive definite (or, with
  // rcond > 0, when its squared Cholesky pivot ratio is at most rcond). Sets gains_minimise_
  // when the gains minimise the unregularised model exactly (mu = 0), which lets backward()
  // use the short value update.
  bool gains(int t, double mu_value, double rcond) {
    Quu_reg_ = Quu_;
    Quu_reg_.diagonal().array() += mu_value;
    llt_.compute(Quu_reg_);
    if (llt_.info() != Eigen::Success) return false;
    if (rcond > 0.0) {
      const double ratio =
          llt_.matrixLLT().diagonal().minCoeff() / llt_.matrixLLT().diagonal().maxCoeff();
      if (!(ratio * ratio > rcond)) return false;
    }
    VecU& k = k_[t];
    MatUX& K = K_[t];
    if constexpr (Nu != Eigen::Dynamic && Nu <= 4) {
      // Closed-form inverse of the (positive definite, just checked) small Quu: much cheaper
      // than Eigen's blocked triangular solves for a matrix right-hand side.
      Quu_inv_.noalias() = Quu_reg_.inverse();
      k.noalias() = -Quu_inv_ * Qu_;
      K.noalias() = -Quu_inv_ * Qux_;
    } else {
      k = llt_.solve(Qu_);
      k *= -1.0;
      K = llt_.solve(Qux_);
      K *= -1.0;
    }
    gains_minimise_ = mu_value == 0.0;
    return true;
  }

  // u_trial = u + alpha k + K (x_trial - x), rolled out into x_trial; returns the objective.
  double trial_rollout(StageObjective& objective,
                       const ocp::ControlTrajectory& u,
                       const ocp::StateTrajectory& x,
                       double alpha) {
    const ocp::Dynamics& dynamics = problem_.dynamics();
    x_trial_.col(0) = problem_.x0();
    double J = 0.0;
    for (int t = 0; t < T_; ++t) {
      dx_ = xcol(x_trial_, t) - xcol(x, t);
      Eigen::Map<VecU> u_t = ucol(u_trial_, t);
      u_t = ucol(u, t) + alpha * k_[t];
      u_t.noalias() += K_[t] * dx_;
      J += objective.value(t, x_trial_.col(t), u_trial_.col(t));
      step(dynamics, t, x_trial_, u_trial_, x_trial_);
    }
    return J + objective.value(T_, x_trial_.col(T_), no_u_);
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
  std::vector<MatXX> fx_;
  std::vector<MatXU> fu_;
  std::vector<VecX> lx_;
  std::vector<VecU> lu_;
  std::vector<MatXX> lxx_;
  std::vector<MatUX> lux_;
  std::vector<MatUU> luu_;
  std::vector<VecU> k_;
  std::vector<MatUX> K_;
  Eigen::MatrixXd x_trial_, u_trial_;
  Eigen::VectorXd x_next_;
  Eigen::VectorXd no_u_, no_lu_;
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
  VecX x_next_fixed_;
  Eigen::LLT<MatUU> llt_;
  MatXX A_;
  MatXU B_;
  VecX c_;
  MatXX At_;        // A' (constant for linear dynamics, else of the step in the backward pass)
  MatUX Bt_;        // B'
  MatXU Qxu_, Kt_;  // Qux', K'
  double dV1_ = 0.0, dV2_ = 0.0;
  bool gains_minimise_ = false;
  bool linear_;
  bool linear_cached_ = false;
};

/// The workspace for the problem's sizes: fixed-size code for common (n, m), else dynamic.
std::unique_ptr<IlqrWorkspace> make_ilqr_workspace(const ocp::Problem& problem,
                                                   const IlqrOptions& options);

}  // namespace tron::solvers
