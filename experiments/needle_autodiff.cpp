// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The needle's autodiff dynamics in a translation unit of their own: compiled beside the
// closed-form Jacobians and their dual-number instance (needle.cpp), GCC's unit-wide inlining
// limits left the Dual<9> step 70% slower.
#include "experiments/needle.hpp"
#include "tron/ocp/autodiff.hpp"

namespace tron::experiments {

std::unique_ptr<ocp::Dynamics> make_needle_autodiff_dynamics(const NeedleModel& model) {
  return ocp::make_autodiff_dynamics<6, 3>(model);
}

}  // namespace tron::experiments
