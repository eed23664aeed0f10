// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Not API. An owning vector of polymorphic parts that copies them by clone(): what makes
// ocp::Cost (its max-terms) and ocp::Constraints (stage and terminal lists) value types.
#pragma once

#include <memory>
#include <utility>
#include <vector>

namespace tron::ocp::detail {

/// Owns its elements (never null: callers check before push_back); a copy holds clones.
/// T has `std::unique_ptr<T> clone() const`.
template <class T>
class CloneVector {
 public:
  CloneVector() = default;
  CloneVector(const CloneVector& other) { *this = other; }
  CloneVector& operator=(const CloneVector& other) {
    if (this == &other) return *this;
    items_.clear();
    items_.reserve(other.items_.size());
    for (const auto& item : other.items_) items_.push_back(item->clone());
    return *this;
  }
  CloneVector(CloneVector&&) noexcept = default;
  CloneVector& operator=(CloneVector&&) noexcept = default;

  void push_back(std::unique_ptr<T> item) { items_.push_back(std::move(item)); }
  int size() const { return static_cast<int>(items_.size()); }
  bool empty() const { return items_.empty(); }
  const T& operator[](int i) const { return *items_[i]; }
  /// Iteration yields the owning pointers (const std::unique_ptr<T>&).
  auto begin() const { return items_.begin(); }
  auto end() const { return items_.end(); }

 private:
  std::vector<std::unique_ptr<T>> items_;
};

}  // namespace tron::ocp::detail
