// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// TRON's dual weights theta_{t,i} on the simplex, one vector per time step t = 0..T and
// max-term i, stored as log-weights in one flat vector (see core/smoothing.hpp).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace tron::ocp {

class Problem;

/// Log-weights for every (time step, max-term) of a problem: stage terms at t = 0..T-1, then
/// the terminal terms at t = T.
class DualWeights {
 public:
  DualWeights() = default;
  /// Sizes for `problem`, every term's weights uniform (1/K each).
  explicit DualWeights(const Problem& problem);

  /// Sets every term at every step to the weights `theta` (size K of that term, entries > 0,
  /// normalised here). Throws std::invalid_argument if a term's K differs from theta's size.
  void set_all(const Eigen::Ref<const Eigen::VectorXd>& theta);

  int horizon() const { return horizon_; }
  int num_stage_terms() const { return static_cast<int>(stage_offsets_.size()); }
  int num_terminal_terms() const { return static_cast<int>(terminal_offsets_.size()); }
  /// Number of terms at step t (stage terms for t < T, terminal terms for t = T).
  int num_terms(int t) const { return t < horizon_ ? num_stage_terms() : num_terminal_terms(); }

  /// Number of pieces K of term i at step t.
  int num_pieces(int t, int i) const;

  /// Log-weights of term i at step t (K entries), writable.
  Eigen::Ref<Eigen::VectorXd> log_theta(int t, int i);
  Eigen::Ref<const Eigen::VectorXd> log_theta(int t, int i) const;

  /// Weights theta (normalised) of term i at step t.
  Eigen::VectorXd theta(int t, int i) const;

  /// All log-weights, flat (stage t-major, then terminal).
  const Eigen::VectorXd& flat() const { return log_theta_; }
  Eigen::VectorXd& flat() { return log_theta_; }

 private:
  Eigen::Index offset(int t, int i) const;

  int horizon_ = 0;
  int stage_block_ = 0;                    // pieces per stage step
  std::vector<int> stage_offsets_;         // offset of term i within a stage block
  std::vector<int> stage_sizes_;
  std::vector<int> terminal_offsets_;      // offset of term i within the terminal block
  std::vector<int> terminal_sizes_;
  Eigen::VectorXd log_theta_;
};

}  // namespace tron::ocp
