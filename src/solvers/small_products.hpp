// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Products of small fixed-size column-major matrices for the iLQR passes (private): C += L R
// and C += L'R, optionally only on and below the diagonal of a square C (the Riccati recursion's
// Qxx and Vxx are symmetric, so half of A'Vxx A and Qux'K suffices). With SSE2 and an even row
// count the columns are processed as packets of two doubles, each entry of R broadcast once per
// column (Eigen's coefficient-based products broadcast it once per packet and handle
// half-triangles poorly); every other case runs the same arithmetic through Eigen.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "tron/core/assert.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#define TRON_SMALL_PRODUCTS_SSE2 1
#else
#define TRON_SMALL_PRODUCTS_SSE2 0
#endif

namespace tron::solvers::detail {

/// Which entries of the square C a product updates: all, or those with row >= column rounded
/// down to even (so the entries on and below the diagonal, plus for an odd column j the one at
/// (j - 1, j), which then receives its exact value too).
enum class Part { kFull, kLower };

/// How a product combines with C: C = product, C = C0 + product, or C = C0' + product with C0
/// stored transposed (M x N for an N x M C; product() and product_plus() only). The last reads
/// C0 entry by entry from where it lies instead of a transposed copy written just before:
/// packet loads from such scalar stores cannot be forwarded and wait for the stores to retire.
enum class Combine { kAssign, kAdd, kAddTransposed };

/// How the right factor is read: as stored, transposed (R'(k, j) = R(j, k)), or as a
/// Broadcast (each entry stored as a packet of two copies, for a constant right factor).
enum class Side { kPlain, kTransposed, kBroadcast };

/// A constant K x M right factor kept twice: as a matrix (for the Eigen path) and with each
/// entry duplicated into a packet, column-major, so that the packet kernels load R(k, j) as
/// one aligned packet instead of broadcasting it on every use.
template <int K, int M>
struct Broadcast {
  static_assert(K > 0 && M > 0, "fixed sizes only");
  static constexpr int RowsAtCompileTime = K;
  static constexpr int ColsAtCompileTime = M;
  static constexpr bool IsRowMajor = false;

  void set(const Eigen::Matrix<double, K, M>& m) {
    matrix = m;
    for (int j = 0; j < M; ++j) {
      for (int k = 0; k < K; ++k) {
        packets[2 * (k + K * j)] = m(k, j);
        packets[2 * (k + K * j) + 1] = m(k, j);
      }
    }
  }
  const double* data() const { return packets; }

  Eigen::Matrix<double, K, M> matrix = Eigen::Matrix<double, K, M>::Zero();
  alignas(16) double packets[2 * K * M] = {};
};

template <class M>
inline bool packet_aligned(const M& m) {
  return (reinterpret_cast<std::uintptr_t>(m.data()) % 16) == 0;
}

#if TRON_SMALL_PRODUCTS_SSE2
namespace sse2 {

// Column J of C (N rows, packets from row J0) = C0(:, J) (kAdd; c0 may be c) or 0 (kAssign)
// plus L(:, :) R(:, J).
template <int N, int K, int J, Part P, Combine C, Side S, int KR>
inline void product_column(const double* l, const double* r, const double* c0, double* c) {
  constexpr int p0 = P == Part::kLower ? J / 2 : 0;
  constexpr int np = N / 2;
  __m128d acc[np];
#pragma GCC unroll 8
  for (int p = p0; p < np; ++p) {
    if constexpr (C == Combine::kAdd) {
      acc[p] = _mm_load_pd(c0 + N * J + 2 * p);
    } else if constexpr (C == Combine::kAddTransposed) {
      acc[p] = _mm_set_pd(c0[J + KR * (2 * p + 1)], c0[J + KR * (2 * p)]);  // C0' (KR = M)
    } else {
      acc[p] = _mm_setzero_pd();
    }
  }
#pragma GCC unroll 8
  for (int k = 0; k < K; ++k) {
    // R(k, J): stored K x M (plain), M x K (transposed, KR = M) or as packets (broadcast).
    __m128d s;
    if constexpr (S == Side::kBroadcast) {
      s = _mm_load_pd(r + 2 * (k + K * J));
    } else {
      s = _mm_set1_pd(S == Side::kPlain ? r[k + K * J] : r[J + KR * k]);
    }
#pragma GCC unroll 8
    for (int p = p0; p < np; ++p) {
      acc[p] = _mm_add_pd(acc[p], _mm_mul_pd(_mm_load_pd(l + N * k + 2 * p), s));
    }
  }
#pragma GCC unroll 8
  for (int p = p0; p < np; ++p) _mm_store_pd(c + N * J + 2 * p, acc[p]);
}

template <int N, int K, Part P, Combine C, Side S, int KR, int... J>
inline void product_columns(const double* l,
                            const double* r,
                            const double* c0,
                            double* c,
                            std::integer_sequence<int, J...>) {
  (product_column<N, K, J, P, C, S, KR>(l, r, c0, c), ...);
}

// Entry (I, J) of C = C0(I, J) (kAdd; c0 may be c) or 0 (kAssign) plus L(:, I)' R(:, J)
// (columns of N rows).
template <int N, int KC, int I, int J, Combine C>
inline void dot_entry(const double* l, const double* r, const double* c0, double* c) {
  __m128d acc = _mm_mul_pd(_mm_load_pd(l + N * I), _mm_load_pd(r + N * J));
#pragma GCC unroll 8
  for (int p = 1; p < N / 2; ++p) {
    acc = _mm_add_pd(acc, _mm_mul_pd(_mm_load_pd(l + N * I + 2 * p), _mm_load_pd(r + N * J + 2 * p)));
  }
  const double v = _mm_cvtsd_f64(_mm_add_sd(acc, _mm_unpackhi_pd(acc, acc)));
  if (C == Combine::kAdd) {
    c[I + KC * J] = c0[I + KC * J] + v;
  } else {
    c[I + KC * J] = v;
  }
}

template <int N, int KC, int M, Part P, Combine C, int... E>
inline void dot_entries(const double* l,
                        const double* r,
                        const double* c0,
                        double* c,
                        std::integer_sequence<int, E...>) {
  // Entry E = I + KC * J; in the lower part only I >= J.
  ((P == Part::kFull || E % KC >= E / KC ? dot_entry<N, KC, E % KC, E / KC, C>(l, r, c0, c)
                                         : void()),
   ...);
}

}  // namespace sse2
#endif

namespace impl {

// C = C0 + L R or L R' (kAdd) or C = L R or L R' (kAssign; C0 unused) on the part P.
template <Part P, Combine C, Side S, class M0, class ML, class MR, class MC>
inline void product(const M0& C0, const ML& L, const MR& R, MC& out) {
  constexpr int N = ML::RowsAtCompileTime, K = ML::ColsAtCompileTime;
  constexpr int M = MC::ColsAtCompileTime;
  static_assert(N > 0 && K > 0 && M > 0, "fixed sizes only");
  static_assert(MC::RowsAtCompileTime == N, "C has the rows of L");
  static_assert(C == Combine::kAddTransposed
                    ? (M0::RowsAtCompileTime == M && M0::ColsAtCompileTime == N)
                    : (M0::RowsAtCompileTime == N && M0::ColsAtCompileTime == M),
                "C0 has C's shape (transposed with kAddTransposed)");
  static_assert(C != Combine::kAddTransposed || P == Part::kFull, "a transposed C0 in full");
  static_assert(S != Side::kTransposed
                    ? (MR::RowsAtCompileTime == K && MR::ColsAtCompileTime == M)
                    : (MR::RowsAtCompileTime == M && MR::ColsAtCompileTime == K),
                "R does not match L and C");
  static_assert(P == Part::kFull || N == M, "the lower part needs a square C");
  static_assert(!ML::IsRowMajor || K == 1, "column-major L");
  static_assert(!MC::IsRowMajor || M == 1, "column-major C");
  static_assert(!M0::IsRowMajor || M == 1, "column-major C0");
  static_assert(!MR::IsRowMajor || MR::RowsAtCompileTime == 1 || MR::ColsAtCompileTime == 1,
                "column-major R");
#if TRON_SMALL_PRODUCTS_SSE2
  if constexpr (N % 2 == 0) {
    TRON_ASSERT(packet_aligned(L) && packet_aligned(out) && packet_aligned(C0));
    sse2::product_columns<N, K, P, C, S, M>(L.data(), R.data(), C0.data(), out.data(),
                                            std::make_integer_sequence<int, M>());
    return;
  }
#endif
  if constexpr (C == Combine::kAdd) {
    if (static_cast<const void*>(C0.data()) != static_cast<const void*>(out.data())) out = C0;
  }
  if constexpr (C == Combine::kAddTransposed) out = C0.transpose();
  if constexpr (S == Side::kBroadcast) {
    if constexpr (C != Combine::kAssign) {
      out.noalias() += L * R.matrix;
    } else {
      out.noalias() = L * R.matrix;
    }
  } else if constexpr (S == Side::kPlain) {
    if constexpr (C != Combine::kAssign) {
      out.noalias() += L * R;
    } else {
      out.noalias() = L * R;
    }
  } else {
    if constexpr (C != Combine::kAssign) {
      out.noalias() += L * R.transpose();
    } else {
      out.noalias() = L * R.transpose();
    }
  }
}

// C = C0 + L'R (kAdd) or C = L'R (kAssign; C0 unused) on the part P.
template <Part P, Combine C, class M0, class ML, class MR, class MC>
inline void transposed_product(const M0& C0, const ML& L, const MR& R, MC& out) {
  constexpr int N = ML::RowsAtCompileTime, K = ML::ColsAtCompileTime;
  constexpr int M = MR::ColsAtCompileTime;
  static_assert(N > 0 && K > 0 && M > 0, "fixed sizes only");
  static_assert(MR::RowsAtCompileTime == N, "R has the rows of L");
  static_assert(MC::RowsAtCompileTime == K && MC::ColsAtCompileTime == M, "C is K x M");
  static_assert(M0::RowsAtCompileTime == K && M0::ColsAtCompileTime == M, "C0 is K x M");
  static_assert(P == Part::kFull || K == M, "the lower part needs a square C");
  static_assert(C != Combine::kAddTransposed, "product() and product_plus() only");
  static_assert(!ML::IsRowMajor || K == 1, "column-major L");
  static_assert(!MR::IsRowMajor || M == 1, "column-major R");
  static_assert(!MC::IsRowMajor || M == 1 || K == 1, "column-major C");
  static_assert(!M0::IsRowMajor || M == 1 || K == 1, "column-major C0");
#if TRON_SMALL_PRODUCTS_SSE2
  if constexpr (N % 2 == 0) {
    TRON_ASSERT(packet_aligned(L) && packet_aligned(R));
    sse2::dot_entries<N, K, M, P, C>(L.data(), R.data(), C0.data(), out.data(),
                                     std::make_integer_sequence<int, K * M>());
    return;
  }
#endif
  if constexpr (C == Combine::kAdd) {
    if (static_cast<const void*>(C0.data()) != static_cast<const void*>(out.data())) out = C0;
    out.noalias() += L.transpose() * R;
  } else {
    out.noalias() = L.transpose() * R;
  }
}

}  // namespace impl

/// C (N x M) = or += L (N x K) times R (K x M), or times R' with R (M x K) when S is
/// kTransposed (R a Broadcast<K, M> when S is kBroadcast); with Part::kLower (N == M) only the entries described at Part are written.
/// Every argument is a fixed-size column-major Eigen matrix (or column vector); C must not
/// alias L or R.
template <Part P = Part::kFull, Combine C = Combine::kAdd, Side S = Side::kPlain, class ML,
          class MR, class MC>
inline void product(const ML& L, const MR& R, MC& out) {
  impl::product<P, C, S>(out, L, R, out);
}

/// C = C0 + L R (or + L R' with Side::kTransposed): product<P, Combine::kAdd, S> on a copy
/// of C0 without the copy. C0 (C's shape, column-major) may be C itself; with Part::kLower
/// the entries outside the part are left as they were or set to C0's.
template <Part P = Part::kFull, Side S = Side::kPlain, class M0, class ML, class MR, class MC>
inline void product_plus(const M0& C0, const ML& L, const MR& R, MC& out) {
  impl::product<P, Combine::kAdd, S>(C0, L, R, out);
}

/// C = C0' + L R with C0 (M x N for the N x M C, column-major, not aliasing C): the same sums
/// in the same order as product_plus on a transposed copy of C0, without the copy.
template <Side S = Side::kPlain, class M0, class ML, class MR, class MC>
inline void transposed_start_product_plus(const M0& C0, const ML& L, const MR& R, MC& out) {
  impl::product<Part::kFull, Combine::kAddTransposed, S>(C0, L, R, out);
}

/// C (K x M) = or += L' R with L (N x K) and R (N x M): dot products of columns. With
/// Part::kLower (K == M) only the entries on and below the diagonal are written.
template <Part P = Part::kFull, Combine C = Combine::kAdd, class ML, class MR, class MC>
inline void transposed_product(const ML& L, const MR& R, MC& out) {
  impl::transposed_product<P, C>(out, L, R, out);
}

/// C = C0 + L'R: transposed_product<P, Combine::kAdd> on a copy of C0 without the copy (C0
/// may be C; with Part::kLower the entries above the diagonal are left or set to C0's).
template <Part P = Part::kFull, class M0, class ML, class MR, class MC>
inline void transposed_product_plus(const M0& C0, const ML& L, const MR& R, MC& out) {
  impl::transposed_product<P, Combine::kAdd>(C0, L, R, out);
}

/// y = A x for a small fixed-size A, one entry at a time, each sum in column order. Scalar on
/// purpose: its operands were mostly just
/// stored entry by entry (Quu, its inverse, Qu), and packet loads of those would wait for the
/// stores to retire.
template <class MA, class MX, class MY>
inline void scalar_product(const MA& A, const MX& x, MY& y) {
  constexpr int N = MA::RowsAtCompileTime, K = MA::ColsAtCompileTime;
  static_assert(N > 0 && K > 0 && MX::SizeAtCompileTime == K && MY::SizeAtCompileTime == N,
                "fixed sizes that match");
#pragma GCC unroll 8
  for (int i = 0; i < N; ++i) {
    double s = A(i, 0) * x[0];
#pragma GCC unroll 8
    for (int k = 1; k < K; ++k) s += A(i, k) * x[k];
    y[i] = s;
  }
}

/// a'b for small fixed-size vectors, summed in index order (scalar, for scalar_product's
/// reason).
template <class MA, class MB>
inline double scalar_dot(const MA& a, const MB& b) {
  constexpr int N = MA::SizeAtCompileTime;
  static_assert(N > 0 && MB::SizeAtCompileTime == N, "fixed sizes that match");
  double s = a[0] * b[0];
#pragma GCC unroll 8
  for (int i = 1; i < N; ++i) s += a[i] * b[i];
  return s;
}

/// max_i |v_i| of a small fixed-size vector, read entry by entry (for scalar_product's
/// reason); a NaN entry is skipped unless it is the first (callers test finiteness apart).
template <class MV>
inline double abs_max_entry(const MV& v) {
  constexpr int N = MV::SizeAtCompileTime;
  static_assert(N > 0, "fixed sizes only");
  double m = std::abs(v[0]);
#pragma GCC unroll 8
  for (int i = 1; i < N; ++i) m = std::max(m, std::abs(v[i]));
  return m;
}

/// Whether every entry of some fixed-size matrices is finite: the products x * 0 (0 for a
/// finite x, NaN otherwise) summed in one accumulator, a packet of two with SSE2. A plain sum
/// of the entries would be cheaper but can overflow to infinity on finite entries.
class FiniteProbe {
 public:
  template <class M>
  void add(const M& m) {
    constexpr int S = M::SizeAtCompileTime;
    static_assert(S > 0, "fixed sizes only");
    const double* x = m.data();  // contiguous: a plain fixed-size matrix or vector
#if TRON_SMALL_PRODUCTS_SSE2
    const __m128d zero = _mm_setzero_pd();
#pragma GCC unroll 32
    for (int i = 0; i + 1 < S; i += 2) acc_ = _mm_add_pd(acc_, _mm_mul_pd(_mm_loadu_pd(x + i), zero));
    if constexpr (S % 2 == 1) acc_ = _mm_add_sd(acc_, _mm_mul_sd(_mm_load_sd(x + S - 1), zero));
#else
    for (int i = 0; i < S; ++i) acc_ += x[i] * 0.0;
#endif
  }

  /// add() for a small vector just stored entry by entry, read the same way (a packet load
  /// of two such stores waits for them to retire); the same test.
  template <class M>
  void add_entries(const M& m) {
    constexpr int S = M::SizeAtCompileTime;
    static_assert(S > 0, "fixed sizes only");
    const double* x = m.data();
#if TRON_SMALL_PRODUCTS_SSE2
    const __m128d zero = _mm_setzero_pd();
#pragma GCC unroll 8
    for (int i = 0; i < S; ++i) acc_ = _mm_add_sd(acc_, _mm_mul_sd(_mm_load_sd(x + i), zero));
#else
    for (int i = 0; i < S; ++i) acc_ += x[i] * 0.0;
#endif
  }

  /// True when every entry added so far is finite.
  bool finite() const {
#if TRON_SMALL_PRODUCTS_SSE2
    return _mm_cvtsd_f64(_mm_add_sd(acc_, _mm_unpackhi_pd(acc_, acc_))) == 0.0;
#else
    return acc_ == 0.0;
#endif
  }

 private:
#if TRON_SMALL_PRODUCTS_SSE2
  __m128d acc_ = _mm_setzero_pd();
#else
  double acc_ = 0.0;
#endif
};

/// Copies the strict lower triangle of the square fixed-size V into its upper one. With SSE2
/// and an even size, by 2 x 2 blocks transposed in registers and stored as packets: the
/// packet kernels then load V's columns from stores of their own width (scalar stores into
/// half a packet defeat store-to-load forwarding, and in the backward pass each such load of
/// Vxx waited for the stores to retire: 5-10% of the pass on the satellite task).
template <class MV>
inline void mirror_lower(MV& V) {
  constexpr int N = MV::RowsAtCompileTime;
  static_assert(N > 0 && MV::ColsAtCompileTime == N, "square, fixed size");
#if TRON_SMALL_PRODUCTS_SSE2
  if constexpr (N % 2 == 0) {
    TRON_ASSERT(packet_aligned(V));
    double* v = V.data();
#pragma GCC unroll 8
    for (int q = 0; q < N / 2; ++q) {
#pragma GCC unroll 8
      for (int p = 0; p < q; ++p) {
        const __m128d a = _mm_load_pd(v + N * (2 * p) + 2 * q);
        const __m128d b = _mm_load_pd(v + N * (2 * p + 1) + 2 * q);
        _mm_store_pd(v + N * (2 * q) + 2 * p, _mm_unpacklo_pd(a, b));
        _mm_store_pd(v + N * (2 * q + 1) + 2 * p, _mm_unpackhi_pd(a, b));
      }
      const __m128d d0 = _mm_load_pd(v + N * (2 * q) + 2 * q);
      const __m128d d1 = _mm_load_pd(v + N * (2 * q + 1) + 2 * q);
      _mm_store_pd(v + N * (2 * q + 1) + 2 * q, _mm_unpackhi_pd(d0, d1));
    }
    return;
  }
#endif
#pragma GCC unroll 8
  for (int j = 1; j < N; ++j) {
#pragma GCC unroll 8
    for (int i = 0; i < j; ++i) V(i, j) = V(j, i);
  }
}

}  // namespace tron::solvers::detail
