// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The satellite task with thrust limits |u_i| <= 5e-3 on every component (issue 7): the
// limits the authors' code defines but never enforces, here as control bounds handled exactly
// by every solver (box QP in the iLQR backward pass). Still convex linear, and the box is
// finite, so TRON's certificate applies.
#pragma once

#include "experiments/satellite.hpp"

namespace tron::experiments {

/// SatelliteTask plus Problem::set_control_bounds(-limit, +limit) on all three components.
struct SatelliteLimitedTask : SatelliteTask {
  /// Thrust limit per component (N).
  double thrust_limit = 5e-3;

  /// The satellite problem with the box [-thrust_limit, thrust_limit]^3.
  ocp::Problem problem() const;
};

/// Per-component classification of a control trajectory against the limit: saturated
/// (| |u| - limit | <= tol), off (|u| <= tol) and in between. A bang-off-bang trajectory has
/// no component in between.
struct BangOffBangCounts {
  int saturated = 0;
  int off = 0;
  int intermediate = 0;
  double largest_intermediate = 0.0;  ///< the largest |u| of the intermediate entries
};
BangOffBangCounts classify_thrust(const ocp::ControlTrajectory& u, double limit, double tol);

}  // namespace tron::experiments
