// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// DualWeights: flat storage of TRON's log-weights, stage blocks t-major, then the terminal block.
#include "tron/ocp/dual_weights.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "tron/core/assert.hpp"
#include "tron/core/smoothing.hpp"
#include "tron/ocp/problem.hpp"

namespace tron::ocp {

DualWeights::DualWeights(const Problem& problem) : horizon_(problem.horizon()) {
  const Cost& stage = problem.stage_cost();
  for (int i = 0; i < stage.num_max_terms(); ++i) {
    stage_offsets_.push_back(stage_block_);
    stage_sizes_.push_back(stage.max_term(i).num_pieces());
    stage_block_ += stage_sizes_.back();
  }
  const Cost& terminal = problem.terminal_cost();
  int terminal_block = 0;
  for (int i = 0; i < terminal.num_max_terms(); ++i) {
    terminal_offsets_.push_back(terminal_block);
    terminal_sizes_.push_back(terminal.max_term(i).num_pieces());
    terminal_block += terminal_sizes_.back();
  }
  log_theta_.resize(static_cast<Eigen::Index>(horizon_) * stage_block_ + terminal_block);
  for (int t = 0; t <= horizon_; ++t) {
    for (int i = 0; i < num_terms(t); ++i) {
      Eigen::Ref<Eigen::VectorXd> block = log_theta(t, i);
      block.setConstant(-std::log(static_cast<double>(block.size())));
    }
  }
}

void DualWeights::set_all(const Eigen::Ref<const Eigen::VectorXd>& theta) {
  const Eigen::VectorXd log_w = core::log_weights(theta);  // validates theta > 0, finite
  for (std::size_t i = 0; i < stage_sizes_.size(); ++i) {
    if (stage_sizes_[i] != theta.size()) {
      throw std::invalid_argument("DualWeights::set_all: theta has " +
                                  std::to_string(theta.size()) + " entries, stage term " +
                                  std::to_string(i) + " has " + std::to_string(stage_sizes_[i]) +
                                  " pieces");
    }
  }
  for (std::size_t i = 0; i < terminal_sizes_.size(); ++i) {
    if (terminal_sizes_[i] != theta.size()) {
      throw std::invalid_argument("DualWeights::set_all: theta has " +
                                  std::to_string(theta.size()) + " entries, terminal term " +
                                  std::to_string(i) + " has " +
                                  std::to_string(terminal_sizes_[i]) + " pieces");
    }
  }
  for (int t = 0; t <= horizon_; ++t) {
    for (int i = 0; i < num_terms(t); ++i) log_theta(t, i) = log_w;
  }
}

Eigen::Index DualWeights::offset(int t, int i) const {
  TRON_ASSERT(t >= 0 && t <= horizon_ && "DualWeights: time step out of range");
  TRON_ASSERT(i >= 0 && i < num_terms(t) && "DualWeights: term index out of range");
  if (t < horizon_) return static_cast<Eigen::Index>(t) * stage_block_ + stage_offsets_[i];
  return static_cast<Eigen::Index>(horizon_) * stage_block_ + terminal_offsets_[i];
}

Eigen::Ref<Eigen::VectorXd> DualWeights::log_theta(int t, int i) {
  const Eigen::Index at = offset(t, i);
  return log_theta_.segment(at, num_pieces(t, i));
}

Eigen::Ref<const Eigen::VectorXd> DualWeights::log_theta(int t, int i) const {
  const Eigen::Index at = offset(t, i);
  return log_theta_.segment(at, num_pieces(t, i));
}

int DualWeights::num_pieces(int t, int i) const {
  TRON_ASSERT(t >= 0 && t <= horizon_ && i >= 0 && i < num_terms(t));
  return t < horizon_ ? stage_sizes_[i] : terminal_sizes_[i];
}

Eigen::VectorXd DualWeights::theta(int t, int i) const { return core::weights(log_theta(t, i)); }

}  // namespace tron::ocp
