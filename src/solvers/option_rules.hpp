// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The solvers' names for the option-rule formatter of core (tron/core/detail/option_rules.hpp).
#pragma once

#include "tron/core/detail/option_rules.hpp"

namespace tron::solvers::detail {

using core::detail::finite_nonnegative;
using core::detail::finite_positive;
using core::detail::in_open_unit;
using core::detail::OptionRules;
using core::detail::require_initial_theta;

}  // namespace tron::solvers::detail
