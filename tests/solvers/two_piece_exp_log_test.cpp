// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The inline exp on [-708, 0] and log1p on [0, 1] against long-double libm (64-bit mantissa).
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "src/solvers/two_piece_exp_log.hpp"

namespace {

using tron::solvers::detail::exp_nonpositive;
using tron::solvers::detail::log1p_unit;

// |computed - truth| in units of the double ulp at truth (2^(e - 52) for truth in [2^e,
// 2^(e + 1)), all results here are normal). The long-double truth is within a few long-double
// ulps, i.e. about 2^-10 double ulp: far below the bounds checked.
double ulp_error(double computed, long double truth) {
  int e = 0;
  std::frexp(static_cast<double>(truth), &e);  // truth in [2^(e-1), 2^e)
  const long double ulp = std::ldexp(1.0L, e - 53);
  if (truth == 0.0L) return computed == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  return static_cast<double>(std::fabs(static_cast<long double>(computed) - truth) / ulp);
}

struct Sweep {
  double max_ulp = 0.0;
  double worst_x = 0.0;
  void add(double x, double err) {
    if (!(err <= max_ulp)) {  // a NaN error is kept as the worst
      max_ulp = err;
      worst_x = x;
    }
  }
};

// Error analysis (see the header): exp's result is scale (1 + p) with |p| < 2^-8: the final
// addition rounds (1/2 ulp), the table's hi_j (1 + tail_j) is within 2^-106 of 2^(j/128), the
// Taylor remainder below 2^-60, the rounding of scale * p and of p at most 2^-61 relative: so
// at most about 0.52 ulp. log1p: the final addition (1/2 ulp) and t's division rounding (1/4
// ulp of the result where it is worst, j = 1) plus the polynomial's roundings (t^2 terms, below
// 2^-8 of the result): under 0.8 ulp. The bounds leave a little room: a kernel off by one bit
// in a constant or a term fails them.
constexpr double kExpMaxUlp = 0.55;
constexpr double kLog1pMaxUlp = 0.85;

Sweep sweep_exp(const std::vector<double>& xs) {
  Sweep s;
  for (double x : xs) s.add(x, ulp_error(exp_nonpositive(x), std::exp(static_cast<long double>(x))));
  return s;
}

Sweep sweep_log1p(const std::vector<double>& xs) {
  Sweep s;
  for (double x : xs) {
    s.add(x, ulp_error(log1p_unit(x), std::log1p(static_cast<long double>(x))));
  }
  return s;
}

TEST(TwoPieceExpLog, ExpDenseSweepAndEnds) {
  std::vector<double> xs;
  const int n = 2000000;
  for (int i = 0; i <= n; ++i) xs.push_back(-708.0 * i / n);
  // The ends, tiny |x| (exp(x) = 1 + x rounds to 1 or just below), and the neighbours of
  // multiples of ln2 / 128 (the reduction's boundaries).
  for (double x : {0.0, -0.0, -708.0, -707.9999999999999, -DBL_MIN, -DBL_TRUE_MIN, -1e-300,
                   -1e-17, -1.1102230246251565e-16, -2.220446049250313e-16, -1e-10, -1e-5}) {
    xs.push_back(x);
  }
  for (int k = 0; k <= 130000; k += 7) {
    const double x = -k * 0.693147180559945309417232 / 128.0;
    if (x < -708.0) break;
    xs.push_back(x);
    xs.push_back(std::nextafter(x, 0.0));
    xs.push_back(std::nextafter(x, -1.0));
    xs.push_back(x + 0.693147180559945309417232 / 256.0);  // halfway: the rounding flips
  }
  const Sweep s = sweep_exp(xs);
  EXPECT_LE(s.max_ulp, kExpMaxUlp) << "at x = " << s.worst_x;
  EXPECT_EQ(exp_nonpositive(0.0), 1.0);
  EXPECT_EQ(exp_nonpositive(-0.0), 1.0);
  EXPECT_GE(exp_nonpositive(-708.0), DBL_MIN);  // normal at the end of the range
}

TEST(TwoPieceExpLog, ExpRandomPoints) {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> uniform(-708.0, 0.0);
  std::uniform_real_distribution<double> exponent(-1074.0, 9.47);  // |x| log-uniform up to 708
  std::vector<double> xs;
  for (int i = 0; i < 500000; ++i) xs.push_back(uniform(rng));
  for (int i = 0; i < 500000; ++i) xs.push_back(-std::fmin(708.0, std::exp2(exponent(rng))));
  const Sweep s = sweep_exp(xs);
  EXPECT_LE(s.max_ulp, kExpMaxUlp) << "at x = " << s.worst_x;
}

TEST(TwoPieceExpLog, Log1pDenseSweepAndEnds) {
  std::vector<double> xs;
  const int n = 2000000;
  for (int i = 0; i <= n; ++i) xs.push_back(static_cast<double>(i) / n);
  // The ends (r near 1, r tiny down to exp(-708)), and the neighbours of the table's bucket
  // boundaries (j + 1/2) / 128 and centres j / 128.
  for (double x : {1.0, 0.9999999999999999, 0.99999999, 1e-300, 3.307553003638408e-308,
                   DBL_MIN, 1e-200, 1e-100, 1e-20, 1.1102230246251565e-16, 1e-8}) {
    xs.push_back(x);
  }
  for (int k = 0; k <= 256; ++k) {
    const double x = k / 256.0;
    if (x > 1.0) break;
    for (double y : {x, std::nextafter(x, 0.0), std::nextafter(x, 2.0)}) {
      if (y > 0.0 && y <= 1.0) xs.push_back(y);
    }
  }
  const Sweep s = sweep_log1p(xs);
  EXPECT_LE(s.max_ulp, kLog1pMaxUlp) << "at r = " << s.worst_x;
  EXPECT_EQ(log1p_unit(0.0), 0.0);
  EXPECT_EQ(log1p_unit(DBL_MIN), DBL_MIN);  // log1p(r) = r to the last bit for tiny r
  EXPECT_EQ(log1p_unit(1e-300), 1e-300);
  // Below 2^-60 the polynomial is masked out (its t^2 would underflow): the result is r, which
  // is log1p(r) = r (1 - r/2 + ...) correctly rounded there.
  for (double r = DBL_MIN; r < 0x1p-60; r *= 1.0001) ASSERT_EQ(log1p_unit(r), r) << r;
}

TEST(TwoPieceExpLog, Log1pRandomPoints) {
  std::mt19937_64 rng(1214);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::uniform_real_distribution<double> exponent(-1022.0, 0.0);  // r log-uniform in [2^-1022, 1]
  std::vector<double> xs;
  for (int i = 0; i < 500000; ++i) xs.push_back(uniform(rng));
  for (int i = 0; i < 500000; ++i) xs.push_back(std::exp2(exponent(rng)));
  const Sweep s = sweep_log1p(xs);
  EXPECT_LE(s.max_ulp, kLog1pMaxUlp) << "at r = " << s.worst_x;
}

// As smooth_max2 uses them: r = exp(d) then log1p(r), composed, against long double.
TEST(TwoPieceExpLog, ComposedSoftplus) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(-40.0, 0.0);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double d = uniform(rng);
    const long double truth = std::log1p(std::exp(static_cast<long double>(d)));
    // exp's error (<= kExpMaxUlp relative) passes into log1p with a factor r / ((1 + r)
    // log1p(r)) <= 1, plus log1p's own.
    worst = std::fmax(worst, ulp_error(log1p_unit(exp_nonpositive(d)), truth));
  }
  EXPECT_LE(worst, kExpMaxUlp + kLog1pMaxUlp + 0.1);
}

TEST(TwoPieceExpLog, NanPropagates) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(exp_nonpositive(nan)));
  EXPECT_TRUE(std::isnan(log1p_unit(nan)));
  EXPECT_TRUE(std::isnan(log1p_unit(exp_nonpositive(nan))));
}

}  // namespace
