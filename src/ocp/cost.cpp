// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Cost: deep-copying container of a smooth part and max-terms.
#include "tron/ocp/cost.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "tron/core/assert.hpp"

namespace tron::ocp {

void MaxTerm::add_weighted_hessians(int,
                                    const Eigen::Ref<const Eigen::VectorXd>&,
                                    const Eigen::Ref<const Eigen::VectorXd>&,
                                    const Eigen::Ref<const Eigen::VectorXd>&,
                                    Eigen::Ref<Eigen::MatrixXd>,
                                    Eigen::Ref<Eigen::MatrixXd>,
                                    Eigen::Ref<Eigen::MatrixXd>) const {}

bool MaxTerm::is_control_l1(int*, double*) const { return false; }

std::string SmoothCost::validate(int, int, int) const { return {}; }

std::string MaxTerm::validate(int, int, int) const { return {}; }

Cost::Cost(const Cost& other) { *this = other; }

Cost& Cost::operator=(const Cost& other) {
  if (this == &other) return *this;
  smooth_ = other.smooth_ ? other.smooth_->clone() : nullptr;
  max_terms_ = other.max_terms_;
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

Cost& Cost::add_max_terms(std::vector<std::unique_ptr<MaxTerm>> terms) {
  for (auto& term : terms) add_max_term(std::move(term));
  return *this;
}

double Cost::value(int t,
                   const Eigen::Ref<const Eigen::VectorXd>& x,
                   const Eigen::Ref<const Eigen::VectorXd>& u,
                   Eigen::Ref<Eigen::VectorXd> pieces) const {
  double total = smooth_ ? smooth_->value(t, x, u) : 0.0;
  for (const auto& term : max_terms_) {
    const int k = term->num_pieces();
    TRON_ASSERT(pieces.size() >= k && "Cost::value: piece scratch smaller than max_pieces()");
    Eigen::Ref<Eigen::VectorXd> g = pieces.head(k);
    term->values(t, x, u, g);
    total += g.maxCoeff();
  }
  return total;
}

std::string Cost::validate(const std::string& name,
                           int state_dim,
                           int control_dim,
                           int last_step) const {
  std::string out;
  if (smooth_) {
    const std::string why = smooth_->validate(state_dim, control_dim, last_step);
    if (!why.empty()) out += name + ".smooth: " + why + "\n";
  }
  for (int i = 0; i < max_terms_.size(); ++i) {
    const std::string why = max_terms_[i].validate(state_dim, control_dim, last_step);
    if (!why.empty()) out += name + ".max_term[" + std::to_string(i) + "]: " + why + "\n";
  }
  if (!out.empty()) out.pop_back();
  return out;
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
