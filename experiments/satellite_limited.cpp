// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The thrust-limited satellite task.
#include "experiments/satellite_limited.hpp"

#include <algorithm>
#include <cmath>

namespace tron::experiments {

ocp::Problem SatelliteLimitedTask::problem() const {
  ocp::Problem p = SatelliteTask::problem();
  p.set_control_bounds(Eigen::Vector3d::Constant(-thrust_limit),
                       Eigen::Vector3d::Constant(thrust_limit));
  return p;
}

BangOffBangCounts classify_thrust(const ocp::ControlTrajectory& u, double limit, double tol) {
  BangOffBangCounts c;
  for (Eigen::Index t = 0; t < u.cols(); ++t) {
    for (Eigen::Index i = 0; i < u.rows(); ++i) {
      const double a = std::abs(u(i, t));
      if (std::abs(a - limit) <= tol) {
        ++c.saturated;
      } else if (a <= tol) {
        ++c.off;
      } else {
        ++c.intermediate;
        c.largest_intermediate = std::max(c.largest_intermediate, a);
      }
    }
  }
  return c;
}

}  // namespace tron::experiments
