// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
#include "tron/core/smoothing.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tron::core {
namespace {

TEST(Smoothing, ValueTendsToMaxAsEtaShrinks) {
  Eigen::VectorXd g(2), log_theta = Eigen::VectorXd::Constant(2, std::log(0.5)), lambda(2);
  g << 1.0, -2.0;
  EXPECT_NEAR(smooth_max(g, log_theta, 1e-8, lambda), 1.0, 1e-7);
  EXPECT_NEAR(lambda[0], 1.0, 1e-15);
}

}  // namespace
}  // namespace tron::core
