// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Box-constrained quadratic programme
//     min_x 0.5 x'Hx + g'x   s.t.   lo <= x <= hi
// by projected Newton (Bertsekas 1982, as used for control-limited DDP by Tassa, Mansard &
// Todorov 2014): at each iterate the components at a bound whose gradient points out of the
// box are clamped, a Newton step is taken on the free ones (H restricted to them, Cholesky) and
// a projected backtracking line search keeps the iterate in the box. On a strictly convex QP it
// ends, after finitely many active-set changes, at the exact minimiser (up to rounding).
//
// Templated on the size (Eigen::Dynamic or fixed); every buffer is sized in the constructor, so
// solve() allocates nothing. The factor of H on the free set at the solution is kept: control-
// limited DDP takes its feedback gains from it (K = -H_ff^-1 Q_ux on the free rows, 0 on the
// clamped ones).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace tron::solvers {

/// How BoxQp::solve() ended.
enum class BoxQpStatus {
  kConverged,         ///< KKT of the box hold: free gradient below tolerance, clamped signs right
  kAllClamped,        ///< every component is at a bound with its gradient pointing out (KKT hold)
  kNotPositiveDefinite,  ///< H restricted to the free set is not positive definite
  kMaxIterations,     ///< iteration budget used up; x is the last (feasible) iterate
  kNoDescent,         ///< the line search found no decrease (rounding level); x is feasible
};

/// Readable name of a status.
const char* box_qp_status_name(BoxQpStatus status);

/// Options of BoxQp. The defaults solve to rounding level.
struct BoxQpOptions {
  /// Newton iterations (each one Cholesky at most). >= 1.
  int max_iterations = 100;
  /// Stop when the inf-norm of the gradient on the free set is at most
  /// gradient_tolerance * (1 + |g|_inf). >= 0.
  double gradient_tolerance = 1e-13;
  /// Armijo constant of the projected line search, in (0, 1).
  double armijo = 0.1;
  /// Step shrink factor, in (0, 1).
  double backtrack = 0.5;
  /// Trial steps per line search. >= 1.
  int max_line_search_steps = 40;

  /// Empty when valid, else one line per broken rule naming field, value and rule.
  [[nodiscard]] std::string validate() const;
};

/// Projected-Newton solver for one size; construct once, solve many times.
template <int N>
class BoxQp {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  using Mask = Eigen::Matrix<bool, N, 1>;

  /// A solver for n unknowns (n == N when N is fixed). The options are assumed valid.
  explicit BoxQp(int n, const BoxQpOptions& options = {})
      : options_(options),
        n_(n),
        grad_(n),
        dx_(n),
        trial_(n),
        hx_(n),
        free_(n),
        previous_free_(n),
        masked_(n, n),
        llt_(n) {
    free_.setConstant(true);
    previous_free_.setConstant(true);
  }

  /// Minimises 0.5 x'Hx + g'x over lo <= x <= hi (lo <= hi; entries may be infinite), starting
  /// from x (warm start; projected onto the box first) and leaving the result in x. H must be
  /// symmetric; it need only be positive definite on the free set met along the way.
  template <class DerivedH, class DerivedG, class DerivedL, class DerivedU>
  BoxQpStatus solve(const Eigen::MatrixBase<DerivedH>& H,
                    const Eigen::MatrixBase<DerivedG>& g,
                    const Eigen::MatrixBase<DerivedL>& lo,
                    const Eigen::MatrixBase<DerivedU>& hi,
                    Vec& x) {
    iterations_ = 0;
    factorized_ = false;
    x = x.cwiseMax(lo).cwiseMin(hi);
    const double tolerance = options_.gradient_tolerance * (1.0 + g.cwiseAbs().maxCoeff());
    double value = objective(H, g, x);
    bool full_step = false;  // the last step was a whole, unprojected Newton step
    for (int it = 0; it < options_.max_iterations; ++it) {
      grad_ = g;
      grad_.noalias() += H * x;
      int num_free = 0;
      double free_gradient = 0.0;
      for (int i = 0; i < n_; ++i) {
        const bool clamped = (x[i] <= lo[i] && grad_[i] > 0.0) || (x[i] >= hi[i] && grad_[i] < 0.0);
        free_[i] = !clamped;
        if (!clamped) {
          ++num_free;
          free_gradient = std::max(free_gradient, std::abs(grad_[i]));
        }
      }
      if (num_free == 0) return BoxQpStatus::kAllClamped;
      const bool same_set = factorized_ && free_ == previous_free_;
      if (free_gradient <= tolerance || (same_set && full_step)) {
        // A whole Newton step on an unchanged free set lands on the minimiser of that face;
        // the signs on the clamped set were just checked.
        if (!same_set && !factorize(H)) return BoxQpStatus::kNotPositiveDefinite;
        return BoxQpStatus::kConverged;
      }
      ++iterations_;
      if (!same_set && !factorize(H)) return BoxQpStatus::kNotPositiveDefinite;
      // Newton step on the free set, 0 on the clamped one.
      for (int i = 0; i < n_; ++i) trial_[i] = free_[i] ? grad_[i] : 0.0;
      dx_ = llt_.solve(trial_);
      dx_ = -dx_;
      // Projected backtracking: x(a) = P(x + a dx), sufficient decrease along the projected arc.
      double step = 1.0;
      bool accepted = false;
      for (int ls = 0; ls < options_.max_line_search_steps; ++ls, step *= options_.backtrack) {
        trial_ = x + step * dx_;
        trial_ = trial_.cwiseMax(lo).cwiseMin(hi);
        const double trial_value = objective(H, g, trial_);
        hx_ = trial_ - x;
        if (trial_value - value <= options_.armijo * grad_.dot(hx_)) {
          full_step = step == 1.0 && (trial_ - (x + dx_)).cwiseAbs().maxCoeff() == 0.0;
          x = trial_;
          value = trial_value;
          accepted = true;
          break;
        }
      }
      if (!accepted) return BoxQpStatus::kNoDescent;
    }
    return BoxQpStatus::kMaxIterations;
  }

  /// Free set at the returned x (components not clamped at a bound).
  const Mask& free_set() const { return free_; }
  /// Number of free components at the returned x.
  int num_free() const { return static_cast<int>(free_.count()); }
  /// True when free_factor() factors the free set at the returned x (false after kAllClamped
  /// or kNotPositiveDefinite).
  bool has_factor() const { return factorized_ && free_ == previous_free_; }
  /// Cholesky factor of H with the clamped rows and columns replaced by those of the identity:
  /// solving with it gives H_ff^-1 on the free rows and the right-hand side on the clamped ones.
  const Eigen::LLT<Mat>& free_factor() const { return llt_; }
  /// Newton iterations of the last solve.
  int iterations() const { return iterations_; }

 private:
  template <class DerivedH, class DerivedG>
  double objective(const Eigen::MatrixBase<DerivedH>& H,
                   const Eigen::MatrixBase<DerivedG>& g,
                   const Vec& x) {
    hx_.noalias() = H * x;
    return 0.5 * x.dot(hx_) + g.dot(x);
  }

  template <class DerivedH>
  bool factorize(const Eigen::MatrixBase<DerivedH>& H) {
    masked_ = H;
    for (int i = 0; i < n_; ++i) {
      if (free_[i]) continue;
      masked_.row(i).setZero();
      masked_.col(i).setZero();
      masked_(i, i) = 1.0;
    }
    llt_.compute(masked_);
    previous_free_ = free_;
    factorized_ = llt_.info() == Eigen::Success;
    return factorized_;
  }

  BoxQpOptions options_;
  int n_;
  Vec grad_, dx_, trial_, hx_;
  Mask free_, previous_free_;
  Mat masked_;
  Eigen::LLT<Mat> llt_;
  int iterations_ = 0;
  bool factorized_ = false;
};

/// What solve_box_qp() found.
struct BoxQpResult {
  Eigen::VectorXd x;
  BoxQpStatus status = BoxQpStatus::kMaxIterations;
  int iterations = 0;
  Eigen::Matrix<bool, Eigen::Dynamic, 1> free;  ///< free set at x
};

/// Convenience (allocates): min 0.5 x'Hx + g'x s.t. lo <= x <= hi from x0 (may be empty: start
/// at the projection of 0). Throws std::invalid_argument naming the argument on inconsistent
/// sizes, NaN entries, lo > hi or invalid options.
BoxQpResult solve_box_qp(const Eigen::MatrixXd& H,
                         const Eigen::VectorXd& g,
                         const Eigen::VectorXd& lo,
                         const Eigen::VectorXd& hi,
                         const Eigen::VectorXd& x0 = Eigen::VectorXd(),
                         const BoxQpOptions& options = {});

}  // namespace tron::solvers
