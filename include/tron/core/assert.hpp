// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// TRON_ASSERT: a programming-error check, on in Debug builds and tests, free in Release.
#pragma once

#include <cassert>

#if defined(TRON_ENABLE_ASSERTS) || !defined(NDEBUG)
#include <cstdio>
#include <cstdlib>
#define TRON_ASSERT(cond)                                                                \
  do {                                                                                   \
    if (!(cond)) {                                                                       \
      std::fprintf(stderr, "%s:%d: TRON_ASSERT(%s) failed\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                      \
    }                                                                                    \
  } while (false)
#else
#define TRON_ASSERT(cond) ((void)0)
#endif
