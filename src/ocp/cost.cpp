// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Cost: deep-copying container of a smooth part and max-terms.
#include "tron/ocp/cost.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace tron::ocp {

void MaxTerm::add_weighted_hessians(int,
                                    const Eigen::Ref<const Eigen::VectorXd>&,
                                    const Eigen::Ref<const Eigen::VectorXd>&,
                                    const Eigen::Ref<const Eigen::VectorXd>&,
                                    Eigen::Ref<Eigen::MatrixXd>,
                                    Eigen::Ref<Eigen::MatrixXd>,
                                    Eigen::Ref<Eigen::MatrixXd>) const {}

bool MaxTerm::is_control_l1(int*, double*) const { return false; }

Cost::Cost(const Cost& other) { *this = other; }

Cost& Cost::operator=(const Cost& other) {
  if (this == &other) return *this;
  smooth_ = other.smooth_ ? other.smooth_->clone() : nullptr;
  max_terms_.clear();
  max_terms_.reserve(other.max_terms_.size());
  for (const auto& term : other.max_terms_) max_terms_.push_back(term->clone());
  return *this;
}

Cost& Cost::set_smooth(std::unique_ptr<SmoothCost> smooth) {
  smooth_ = std::move(smooth);
  return *this;
}

Cost& Cost::add_max_term(std::unique_ptr<MaxTerm> term) {
  if (!term) throw std::invalid_argument("Cost::add_max_term: null max-term");
  if (term->num_pieces() < 2) {
    throw std::invalid_argument("Cost::add_max_term: a max-term needs at least 2 pieces, got " +
                                std::to_string(term->num_pieces()));
  }
  max_terms_.push_back(std::move(term));
  return *this;
}

int Cost::num_pieces() const {
  int total = 0;
  for (const auto& term : max_terms_) total += term->num_pieces();
  return total;
}

int Cost::max_pieces() const {
  int most = 0;
  for (const auto& term : max_terms_) most = std::max(most, term->num_pieces());
  return most;
}

}  // namespace tron::ocp
