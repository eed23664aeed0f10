// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// What the fuzz targets assert: a broken invariant prints its reason and aborts, which
// libFuzzer reports as a crash and saves the input.
#pragma once

#include <cstdio>
#include <cstdlib>

#define TRON_FUZZ_CHECK(cond, what)                                              \
  do {                                                                           \
    if (!(cond)) {                                                               \
      std::fprintf(stderr, "fuzz invariant broken: %s (%s)\n", what, #cond);     \
      std::abort();                                                              \
    }                                                                            \
  } while (0)
