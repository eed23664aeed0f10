// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Counts heap allocations (malloc, calloc, realloc, and so operator new and Eigen's allocator)
// made in this test binary between start() and stop(). The counting malloc is defined in
// no_alloc_test.cpp; under AddressSanitizer it is not installed and available() is false.
#pragma once

namespace tron::testing_support {

/// True when allocations are being counted in this build.
bool allocation_counting_available();
/// Starts counting from zero.
void start_counting_allocations();
/// Stops counting and returns the number of allocations since start.
long stop_counting_allocations();

}  // namespace tron::testing_support
