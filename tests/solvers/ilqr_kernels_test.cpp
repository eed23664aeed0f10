// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The small fixed-size products of the iLQR passes against Eigen's full products on random
// instances, and the fixed-size iLQR workspace against the dynamic-size one (the same
// iteration computed by the two code paths) on linear and nonlinear problems.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include "solvers/satellite_problem.hpp"
#include "solvers/test_models.hpp"
#include "src/solvers/ilqr_workspace.hpp"
#include "src/solvers/small_products.hpp"
#include "tron/ocp/dual_weights.hpp"
#include "tron/solvers/active_piece_objective.hpp"
#include "tron/solvers/smoothed_objective.hpp"

namespace tron::solvers {
namespace {

using detail::Combine;
using detail::Part;
using detail::Side;

// Entries uniform in [-2, 2], drawn column by column.
Eigen::MatrixXd random_matrix(std::mt19937& rng, int rows, int cols) {
  std::uniform_real_distribution<double> dist(-2.0, 2.0);
  Eigen::MatrixXd M(rows, cols);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) M(i, j) = dist(rng);
  }
  return M;
}

template <int R, int C>
Eigen::Matrix<double, R, C> random_matrix(std::mt19937& rng) {
  return random_matrix(rng, R, C);
}

// Largest |a - b| over the entries the part covers (row >= column for kLower).
template <class MA, class MB>
double max_error(const MA& a, const MB& b, Part part) {
  double e = 0.0;
  for (int j = 0; j < a.cols(); ++j) {
    for (int i = part == Part::kLower ? j : 0; i < a.rows(); ++i) {
      e = std::max(e, std::abs(a(i, j) - b(i, j)));
    }
  }
  return e;
}

// C += L R, C = L R, C += L R' and their lower parts, and C += L'R, against Eigen.
template <int N, int K, int M>
void check_products(std::mt19937& rng) {
  SCOPED_TRACE(testing::Message() << N << " x " << K << " x " << M);
  const double tol = 1e-13 * K;
  for (int rep = 0; rep < 20; ++rep) {
    const Eigen::Matrix<double, N, K> L = random_matrix<N, K>(rng);
    const Eigen::Matrix<double, K, M> R = random_matrix<K, M>(rng);
    const Eigen::Matrix<double, M, K> Rt = R.transpose();
    const Eigen::Matrix<double, N, M> C0 = random_matrix<N, M>(rng);
    const Eigen::Matrix<double, N, M> added = C0 + L * R;

    Eigen::Matrix<double, N, M> C = C0;
    detail::product(L, R, C);
    EXPECT_LE(max_error(C, added, Part::kFull), tol);
    C = C0;
    detail::product<Part::kFull, Combine::kAssign>(L, R, C);
    EXPECT_LE(max_error(C, (L * R).eval(), Part::kFull), tol);
    C = C0;
    detail::product<Part::kFull, Combine::kAdd, Side::kTransposed>(L, Rt, C);
    EXPECT_LE(max_error(C, added, Part::kFull), tol);
    // R as packets of duplicated entries.
    detail::Broadcast<K, M> Rb;
    Rb.set(R);
    C = C0;
    detail::product<Part::kFull, Combine::kAdd, Side::kBroadcast>(L, Rb, C);
    EXPECT_LE(max_error(C, added, Part::kFull), tol);
    C = random_matrix<N, M>(rng);
    detail::product<Part::kFull, Combine::kAssign, Side::kBroadcast>(L, Rb, C);
    EXPECT_LE(max_error(C, (L * R).eval(), Part::kFull), tol);
    C = random_matrix<N, M>(rng);
    detail::product_plus<Part::kFull, Side::kBroadcast>(C0, L, Rb, C);
    EXPECT_LE(max_error(C, added, Part::kFull), tol);

    // C'C-like products: L'L2 for a second left factor.
    const Eigen::Matrix<double, N, M> L2 = random_matrix<N, M>(rng);
    const Eigen::Matrix<double, K, M> T0 = random_matrix<K, M>(rng);
    Eigen::Matrix<double, K, M> Tc = T0;
    detail::transposed_product(L, L2, Tc);
    EXPECT_LE(max_error(Tc, (T0 + L.transpose() * L2).eval(), Part::kFull), tol);
    Tc = T0;
    detail::transposed_product<Part::kFull, Combine::kAssign>(L, L2, Tc);
    EXPECT_LE(max_error(Tc, (L.transpose() * L2).eval(), Part::kFull), tol);
    Tc = random_matrix<K, M>(rng);
    detail::transposed_product_plus(T0, L, L2, Tc);
    EXPECT_LE(max_error(Tc, (T0 + L.transpose() * L2).eval(), Part::kFull), tol);

    // C = C0 + L R from a separate C0 (C's previous contents are not read), and in place.
    C = random_matrix<N, M>(rng);
    detail::product_plus(C0, L, R, C);
    EXPECT_LE(max_error(C, added, Part::kFull), tol);
    C = random_matrix<N, M>(rng);
    detail::product_plus<Part::kFull, Side::kTransposed>(C0, L, Rt, C);
    EXPECT_LE(max_error(C, added, Part::kFull), tol);
    C = C0;
    detail::product_plus(C, L, R, C);
    EXPECT_LE(max_error(C, added, Part::kFull), tol);
    // C = C0' + L R from C0 stored transposed: the same sums as product_plus on a transposed
    // copy, to the last bit.
    {
      const Eigen::Matrix<double, M, N> C0t = C0.transpose();
      Eigen::Matrix<double, N, M> copied;
      detail::product_plus(C0, L, R, copied);
      C = random_matrix<N, M>(rng);
      detail::transposed_start_product_plus(C0t, L, R, C);
      EXPECT_LE(max_error(C, added, Part::kFull), tol);
      EXPECT_EQ(max_error(C, copied, Part::kFull), 0.0);
      detail::Broadcast<K, M> Rp;
      Rp.set(R);
      C = random_matrix<N, M>(rng);
      detail::transposed_start_product_plus<Side::kBroadcast>(C0t, L, Rp, C);
      EXPECT_EQ(max_error(C, copied, Part::kFull), 0.0);
    }

    if constexpr (N == M) {
      C = random_matrix<N, M>(rng);
      detail::product_plus<Part::kLower>(C0, L, R, C);
      EXPECT_LE(max_error(C, added, Part::kLower), tol);
      C = random_matrix<N, M>(rng);
      detail::product_plus<Part::kLower, Side::kTransposed>(C0, L, Rt, C);
      EXPECT_LE(max_error(C, added, Part::kLower), tol);
      C = C0;
      detail::product<Part::kLower>(L, R, C);
      EXPECT_LE(max_error(C, added, Part::kLower), tol);
      C = C0;
      detail::product<Part::kLower, Combine::kAdd, Side::kTransposed>(L, Rt, C);
      EXPECT_LE(max_error(C, added, Part::kLower), tol);
      // Entries well above the diagonal are left alone (the lower part is half the work).
      if constexpr (N >= 4 && N % 2 == 0 && TRON_SMALL_PRODUCTS_SSE2) {
        EXPECT_EQ(C(0, N - 1), C0(0, N - 1));
      }
    }
    if constexpr (K == M) {
      Tc = T0;
      detail::transposed_product<Part::kLower>(L, L2.template leftCols<M>().eval(), Tc);
      const Eigen::Matrix<double, K, M> full = T0 + L.transpose() * L2.template leftCols<M>();
      EXPECT_LE(max_error(Tc, full, Part::kLower), tol);
      Tc = random_matrix<K, M>(rng);
      detail::transposed_product_plus<Part::kLower>(T0, L, L2.template leftCols<M>().eval(), Tc);
      EXPECT_LE(max_error(Tc, full, Part::kLower), tol);
    }
  }
}

TEST(SmallProducts, MatchEigenOnRandomInstances) {
  std::mt19937 rng(7);
  check_products<6, 6, 6>(rng);  // Vxx A, A'(Vxx A)
  check_products<6, 6, 3>(rng);  // Vxx B, A'(Vxx B)
  check_products<6, 3, 6>(rng);  // Qux'K
  check_products<6, 3, 3>(rng);  // Qux'Quu^-1, B'(Vxx B)
  check_products<6, 6, 1>(rng);  // A'p
  check_products<6, 3, 1>(rng);  // B'p, Qux'k
  check_products<4, 2, 4>(rng);
  check_products<4, 4, 2>(rng);
  check_products<3, 3, 3>(rng);  // odd rows: the Eigen path
  check_products<3, 2, 3>(rng);
  check_products<2, 1, 2>(rng);
  check_products<8, 5, 8>(rng);
  check_products<5, 3, 5>(rng);  // odd sizes: the Eigen path
  check_products<6, 5, 1>(rng);
}

// The finiteness probe: true for finite entries (also huge ones whose plain sum overflows),
// false once any entry of any added matrix is NaN or infinite, at odd and even sizes.
template <int R, int C>
void check_probe(std::mt19937& rng) {
  SCOPED_TRACE(testing::Message() << R << " x " << C);
  const Eigen::Matrix<double, R, C> M = random_matrix<R, C>(rng);
  const Eigen::Matrix<double, 2, 3> other = random_matrix<2, 3>(rng);
  {
    detail::FiniteProbe probe;
    probe.add(M);
    probe.add(other);
    EXPECT_TRUE(probe.finite());
  }
  {
    detail::FiniteProbe probe;
    const Eigen::Matrix<double, R, C> huge =
        Eigen::Matrix<double, R, C>::Constant(std::numeric_limits<double>::max());
    probe.add(huge);
    probe.add(huge);
    EXPECT_TRUE(probe.finite());
  }
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (double b : bad) {
    for (int i = 0; i < R * C; ++i) {  // every position, the last (odd) one included
      Eigen::Matrix<double, R, C> Mb = M;
      Mb.data()[i] = b;
      detail::FiniteProbe probe;
      probe.add(other);
      probe.add(Mb);
      probe.add(other);
      EXPECT_FALSE(probe.finite()) << "entry " << i << " = " << b;
      detail::FiniteProbe by_entries;  // the same test, reading entry by entry
      by_entries.add(other);
      by_entries.add_entries(Mb);
      EXPECT_FALSE(by_entries.finite()) << "entry " << i << " = " << b;
    }
  }
  detail::FiniteProbe by_entries;
  by_entries.add_entries(M);
  by_entries.add_entries(other);
  EXPECT_TRUE(by_entries.finite());
}

TEST(FiniteProbe, DetectsEveryNonFiniteEntry) {
  std::mt19937 rng(5);
  check_probe<6, 6>(rng);
  check_probe<3, 6>(rng);
  check_probe<3, 3>(rng);
  check_probe<3, 1>(rng);
  check_probe<1, 1>(rng);
  check_probe<5, 1>(rng);
}

// The scalar kernels (y = A x, a'b, max |v_i|) against Eigen.
template <int N, int K>
void check_scalar_kernels(std::mt19937& rng) {
  SCOPED_TRACE(testing::Message() << N << " x " << K);
  for (int rep = 0; rep < 20; ++rep) {
    const Eigen::Matrix<double, N, K> A = random_matrix<N, K>(rng);
    const Eigen::Matrix<double, K, 1> x = random_matrix<K, 1>(rng);
    const Eigen::Matrix<double, K, 1> y = random_matrix<K, 1>(rng);
    Eigen::Matrix<double, N, 1> Ax = random_matrix<N, 1>(rng);
    detail::scalar_product(A, x, Ax);
    EXPECT_LE((Ax - A * x).cwiseAbs().maxCoeff(), 1e-14 * K);
    EXPECT_NEAR(detail::scalar_dot(x, y), x.dot(y), 1e-14 * K);
    EXPECT_EQ(detail::abs_max_entry(x), x.cwiseAbs().maxCoeff());  // exact: no rounding
    const Eigen::Matrix<double, K, 1> negated = -x;
    EXPECT_EQ(detail::abs_max_entry(negated), x.cwiseAbs().maxCoeff());
  }
}

TEST(SmallProducts, ScalarKernelsMatchEigen) {
  std::mt19937 rng(11);
  check_scalar_kernels<3, 3>(rng);  // k = -Quu^-1 Qu, Quu k
  check_scalar_kernels<2, 2>(rng);
  check_scalar_kernels<1, 1>(rng);
  check_scalar_kernels<6, 3>(rng);
  check_scalar_kernels<4, 5>(rng);
}

// The unrolled inverse of a small SPD matrix plus a shift, and its negative, against Eigen's
// LLT; a matrix that is not positive definite is refused.
template <int N>
void check_spd_inverse(std::mt19937& rng) {
  SCOPED_TRACE(N);
  for (int rep = 0; rep < 10; ++rep) {
    const Eigen::Matrix<double, N, N> G = random_matrix<N, N>(rng);
    const Eigen::Matrix<double, N, N> H = G * G.transpose();
    const double shift = 0.1 * rep;
    Eigen::Matrix<double, N, N> shifted = H;
    shifted.diagonal().array() += shift;
    // The references at dynamic size, instantiated once for every N.
    const Eigen::LLT<Eigen::MatrixXd> llt{Eigen::MatrixXd(shifted)};
    const Eigen::MatrixXd reference = llt.solve(Eigen::MatrixXd::Identity(N, N));
    Eigen::Matrix<double, N, N> inv, neg;
    double lo = 0.0, hi = 0.0;
    ASSERT_TRUE(small_spd_inverse<N>(H, shift, inv, &lo, &hi));
    const double scale = reference.cwiseAbs().maxCoeff();
    EXPECT_LE((Eigen::MatrixXd(inv) - reference).cwiseAbs().maxCoeff(), 1e-9 * scale);
    // The pivots of L D L' are the squared diagonal of the Cholesky factor.
    const Eigen::VectorXd pivots = llt.matrixLLT().diagonal().array().square();
    EXPECT_NEAR(lo, pivots.minCoeff(), 1e-12 * pivots.maxCoeff());
    EXPECT_NEAR(hi, pivots.maxCoeff(), 1e-12 * pivots.maxCoeff());
    ASSERT_TRUE((small_spd_inverse<N, true>(H, shift, neg, &lo, &hi)));
    EXPECT_EQ((neg + inv).cwiseAbs().maxCoeff(), 0.0);
  }
  Eigen::Matrix<double, N, N> indefinite = Eigen::Matrix<double, N, N>::Identity();
  indefinite(N - 1, N - 1) = -1.0;
  Eigen::Matrix<double, N, N> inv;
  double lo = 0.0, hi = 0.0;
  EXPECT_FALSE(small_spd_inverse<N>(indefinite, 0.0, inv, &lo, &hi));
  EXPECT_TRUE(small_spd_inverse<N>(indefinite, 2.0, inv, &lo, &hi));  // shifted: I and 1
}

TEST(SmallSpdInverse, MatchesEigenWithAndWithoutShift) {
  std::mt19937 rng(11);
  check_spd_inverse<1>(rng);
  check_spd_inverse<2>(rng);
  check_spd_inverse<3>(rng);
  check_spd_inverse<4>(rng);
}

using MatrixXld = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using VectorXld = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

// Q diag(lambda) Q' with Q a random orthogonal matrix (the Q of a random matrix's QR). At
// dynamic size, as everything computed for reference below: only the code under test is
// instantiated once per N, which keeps this file's compile time down.
Eigen::MatrixXd with_eigenvalues(std::mt19937& rng, const Eigen::VectorXd& lambda) {
  const int n = static_cast<int>(lambda.size());
  const Eigen::MatrixXd G = random_matrix(rng, n, n);
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(G).householderQ();
  const Eigen::MatrixXd H = Q * lambda.asDiagonal() * Q.transpose();
  return H.selfadjointView<Eigen::Lower>();  // exactly symmetric
}

// An SPD matrix's inverse and the pivots of its factorisation L D L' (the squared diagonal of
// its Cholesky factor), in long double, and `moved`: the largest first-order change of a pivot
// d_j under a backward error |dH| <= eps |L||D||L'|, which is |m_j|' |L||D||L'| |m_j| with m_j
// row j of L^-1 (m_j' H m_j = d_j).
struct SpdTruth {
  bool factorised = false;
  MatrixXld inverse;
  VectorXld pivots;
  long double moved = 0.0L;
};

// max |a_ij - b_ij| and max |b_ij| by plain loops: GCC 12 warns (-Warray-bounds) on Eigen's
// unrolled reductions over a 1 x 1 dynamic long double matrix, on a path they do not take.
long double abs_max_difference(const Eigen::MatrixXd& a, const MatrixXld& b) {
  long double e = 0.0L;
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      e = std::max(e, std::abs(static_cast<long double>(a(i, j)) - b(i, j)));
    }
  }
  return e;
}

long double abs_max(const MatrixXld& b) {
  return abs_max_difference(Eigen::MatrixXd::Zero(b.rows(), b.cols()), b);
}

SpdTruth spd_truth(const Eigen::MatrixXd& H) {
  SpdTruth truth;
  const int n = static_cast<int>(H.rows());
  const Eigen::LLT<MatrixXld> llt(H.cast<long double>());
  truth.factorised = llt.info() == Eigen::Success;
  if (!truth.factorised) return truth;
  truth.inverse = llt.solve(MatrixXld::Identity(n, n));
  const MatrixXld Lc = llt.matrixL();
  truth.pivots = Lc.diagonal().array().square();
  const MatrixXld Lc_inv = Lc.triangularView<Eigen::Lower>().solve(MatrixXld::Identity(n, n));
  const MatrixXld G = Lc.cwiseAbs() * Lc.cwiseAbs().transpose();
  for (int j = 0; j < n; ++j) {
    const VectorXld m = std::sqrt(truth.pivots[j]) * Lc_inv.row(j).cwiseAbs().transpose();
    truth.moved = std::max(truth.moved, m.dot(G * m));
  }
  return truth;
}

// Random SPD matrices of condition numbers 1 to 1e12 and scales 1e-6 to 1e6: the inverse
// against the inverse of the same (double) matrix computed in long double, to the accuracy a
// backward-stable factorisation allows (a few units of kappa * eps), and the pivots against
// the long double factor's (their ratio is the rcond estimate of the callers). Matrices with a
// negative eigenvalue, down to 1e-9 of the largest, are refused.
template <int N>
void check_spd_inverse_conditioned(std::mt19937& rng) {
  SCOPED_TRACE(N);
  constexpr double eps = std::numeric_limits<double>::epsilon();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0.0;  // largest error / (kappa eps) seen
  double worst_pivot = 0.0;  // largest pivot error / (eps |m|'|L||D||L'||m|)
  for (const double kappa : {1.0, 1e3, 1e6, 1e9, 1e12}) {
    for (int rep = 0; rep < 200; ++rep) {
      const double scale = std::pow(10.0, -6.0 + 12.0 * unit(rng));
      Eigen::VectorXd lambda(N);
      for (int i = 0; i < N; ++i) {
        // log-uniform in [1 / kappa, 1], with both ends taken.
        const double e = i == 0 ? 0.0 : i == N - 1 ? 1.0 : unit(rng);
        lambda[i] = scale * std::pow(kappa, -e);
      }
      const Eigen::Matrix<double, N, N> H = with_eigenvalues(rng, lambda);
      const SpdTruth truth = spd_truth(H);
      ASSERT_TRUE(truth.factorised);
      Eigen::Matrix<double, N, N> inv, neg;
      double lo = 0.0, hi = 0.0;
      ASSERT_TRUE(small_spd_inverse<N>(H, 0.0, inv, &lo, &hi)) << "kappa " << kappa;
      const long double norm = abs_max(truth.inverse);
      const double err = static_cast<double>(abs_max_difference(inv, truth.inverse) / norm);
      const double kappa_h = static_cast<double>(norm * H.cwiseAbs().maxCoeff());  // >= kappa/N
      worst = std::max(worst, err / (kappa_h * eps));
      EXPECT_LE(err, 4.0 * N * kappa_h * eps + 4.0 * eps) << "kappa " << kappa << " scale " << scale;
      // The pivots to first order within what the factorisation's backward error moves them.
      const double moved = static_cast<double>(truth.moved);
      const long double* d = truth.pivots.data();
      const double d_min = static_cast<double>(*std::min_element(d, d + N));
      const double d_max = static_cast<double>(*std::max_element(d, d + N));
      const double tol = 2.0 * (N + 1) * eps * moved;
      worst_pivot = std::max(worst_pivot, std::abs(lo - d_min) / (eps * moved));
      EXPECT_NEAR(lo, d_min, tol) << "kappa " << kappa;
      EXPECT_NEAR(hi, d_max, tol) << "kappa " << kappa;
      ASSERT_TRUE((small_spd_inverse<N, true>(H, 0.0, neg, &lo, &hi)));
      EXPECT_EQ((neg + inv).cwiseAbs().maxCoeff(), 0.0);
    }
  }
  ::testing::Test::RecordProperty("worst_error_over_kappa_eps_" + std::to_string(N), std::to_string(worst));
  ::testing::Test::RecordProperty("worst_pivot_" + std::to_string(N), std::to_string(worst_pivot));
  if (N == 1) return;
  for (const double delta : {1.0, 1e-3, 1e-6, 1e-9}) {
    for (int rep = 0; rep < 100; ++rep) {
      Eigen::VectorXd lambda(N);
      for (int i = 0; i < N; ++i) lambda[i] = std::pow(10.0, -3.0 * unit(rng));
      lambda[0] = 1.0;
      lambda[N - 1] = -delta;  // one negative eigenvalue
      const Eigen::Matrix<double, N, N> H = with_eigenvalues(rng, lambda);
      Eigen::Matrix<double, N, N> inv;
      double lo = 0.0, hi = 0.0;
      EXPECT_FALSE(small_spd_inverse<N>(H, 0.0, inv, &lo, &hi)) << "delta " << delta;
      // Shifted past the negative eigenvalue it is positive definite again.
      EXPECT_TRUE(small_spd_inverse<N>(H, 2.0 * delta, inv, &lo, &hi)) << "delta " << delta;
    }
  }
}

TEST(SmallSpdInverse, AccurateUpToConditionNumber1e12AndRefusesIndefinite) {
  std::mt19937 rng(17);
  check_spd_inverse_conditioned<1>(rng);
  check_spd_inverse_conditioned<2>(rng);
  check_spd_inverse_conditioned<3>(rng);
  check_spd_inverse_conditioned<4>(rng);
}

// A NaN anywhere in the lower triangle never passes as a finite inverse with a passing rcond
// test: the call fails, or d_min is NaN (so d_min / d_max > rcond fails) and the inverse has a
// NaN.
template <int N>
void check_spd_inverse_nan() {
  SCOPED_TRACE(N);
  for (int j = 0; j < N; ++j) {
    for (int i = j; i < N; ++i) {
      Eigen::Matrix<double, N, N> H = Eigen::Matrix<double, N, N>::Identity();
      H(i, j) = std::numeric_limits<double>::quiet_NaN();
      Eigen::Matrix<double, N, N> inv;
      double lo = 0.0, hi = 0.0;
      if (small_spd_inverse<N>(H, 0.0, inv, &lo, &hi)) {
        EXPECT_TRUE(std::isnan(lo)) << i << ", " << j;
        EXPECT_FALSE(lo / hi > 1e-300) << i << ", " << j;
        EXPECT_TRUE(inv.hasNaN()) << i << ", " << j;
      }
    }
  }
}

TEST(SmallSpdInverse, NaNFailsTheConditionTest) {
  check_spd_inverse_nan<1>();
  check_spd_inverse_nan<2>();
  check_spd_inverse_nan<3>();
  check_spd_inverse_nan<4>();
}

// Even sizes take the packet path (2 x 2 blocks transposed in registers), odd ones the scalar.
template <int N>
void check_mirror_lower(std::mt19937& rng) {
  SCOPED_TRACE(N);
  Eigen::Matrix<double, N, N> V = random_matrix<N, N>(rng);
  const Eigen::Matrix<double, N, N> V0 = V;
  detail::mirror_lower(V);
  for (int j = 0; j < N; ++j) {
    for (int i = 0; i < N; ++i) EXPECT_EQ(V(i, j), i >= j ? V0(i, j) : V0(j, i));
  }
}

TEST(SmallProducts, MirrorLowerMakesTheMatrixSymmetric) {
  std::mt19937 rng(3);
  check_mirror_lower<6>(rng);
  check_mirror_lower<4>(rng);
  check_mirror_lower<2>(rng);
  check_mirror_lower<1>(rng);
  check_mirror_lower<3>(rng);
  check_mirror_lower<5>(rng);
}

// The same iterations by the fixed-size and the dynamic-size workspace from the same start,
// to relative tolerance `tol` on the controls (and tighter on the objective).
template <int Nx, int Nu>
void expect_same_runs(const ocp::Problem& problem,
                      StageObjective& objective,
                      const Eigen::MatrixXd& u0,
                      int iterations,
                      double mu,
                      double tol) {
  IlqrOptions options;
  IlqrWorkspaceT<Nx, Nu> fixed(problem, options);
  IlqrWorkspaceT<Eigen::Dynamic, Eigen::Dynamic> dynamic(problem, options);
  fixed.mu = dynamic.mu = mu;
  Eigen::MatrixXd u_fixed = u0, u_dynamic = u0, x_fixed, x_dynamic;
  const double inf = std::numeric_limits<double>::infinity();
  const IlqrRun a = fixed.run(objective, u_fixed, x_fixed, 0.0, iterations, inf, nullptr);
  const IlqrRun b = dynamic.run(objective, u_dynamic, x_dynamic, 0.0, iterations, inf, nullptr);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.status, b.status) << a.reason << " / " << b.reason;
  const double scale = std::max(1.0, u_dynamic.cwiseAbs().maxCoeff());
  EXPECT_LE((u_fixed - u_dynamic).cwiseAbs().maxCoeff(), tol * scale);
  EXPECT_GT((u_fixed - u0).cwiseAbs().maxCoeff(), 1e3 * tol * scale) << "no step was taken";
  EXPECT_NEAR(a.objective, b.objective, 1e-2 * tol * std::max(1.0, std::abs(b.objective)));
  EXPECT_NEAR(a.gradient_norm, b.gradient_norm, 10.0 * tol * std::max(1.0, b.gradient_norm));
  EXPECT_EQ(fixed.counters.line_search_steps, dynamic.counters.line_search_steps);
  EXPECT_EQ(fixed.mu, dynamic.mu);
}

// The satellite's Riccati recursion is ill-conditioned (large time step, terminal weight 100):
// the two code paths agree to about 1e-8 relative after one iteration (and the general code
// run at fixed sizes agrees with it no better).
TEST(IlqrWorkspace, FixedSizeMatchesDynamicOnTheSatellite) {
  const ocp::Problem problem = test::satellite_problem();
  ocp::DualWeights duals(problem);
  SmoothedObjective smoothed(problem, duals, 0.1);
  ActivePieceObjective active(problem);
  const Eigen::MatrixXd u0 = Eigen::MatrixXd::Constant(3, 100, 0.01);
  for (double mu : {0.0, 1e-3}) {  // the short and the general value update
    SCOPED_TRACE(mu);
    expect_same_runs<6, 3>(problem, smoothed, u0, 1, mu, 1e-6);
    expect_same_runs<6, 3>(problem, active, u0, 1, mu, 1e-6);
  }
}

// With a thrust box that the unconstrained steps leave: the box-QP gains (K from the free
// rows, handed to the forward pass transposed) by both code paths.
TEST(IlqrWorkspace, FixedSizeMatchesDynamicOnTheBoundedSatellite) {
  ocp::Problem problem = test::satellite_problem();
  problem.set_control_bounds(Eigen::Vector3d::Constant(-0.02), Eigen::Vector3d::Constant(0.02));
  ocp::DualWeights duals(problem);
  SmoothedObjective smoothed(problem, duals, 0.1);
  const Eigen::MatrixXd u0 = Eigen::MatrixXd::Constant(3, 100, 0.01);
  for (double mu : {0.0, 1e-3}) {
    SCOPED_TRACE(mu);
    expect_same_runs<6, 3>(problem, smoothed, u0, 1, mu, 1e-6);
    expect_same_runs<6, 3>(problem, smoothed, u0, 3, mu, 1e-6);
  }
}

// x = (px, py, heading, speed), u = (acceleration, turn rate).
class Car final : public ocp::Dynamics {
 public:
  int state_dim() const override { return 4; }
  int control_dim() const override { return 2; }
  void step(int, const Eigen::Ref<const Eigen::VectorXd>& x,
            const Eigen::Ref<const Eigen::VectorXd>& u,
            Eigen::Ref<Eigen::VectorXd> x_next) const override {
    x_next[0] = x[0] + dt_ * x[3] * std::cos(x[2]);
    x_next[1] = x[1] + dt_ * x[3] * std::sin(x[2]);
    x_next[2] = x[2] + dt_ * u[1];
    x_next[3] = x[3] + dt_ * u[0];
  }
  void linearize(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> x_next,
                 Eigen::Ref<Eigen::MatrixXd> fx, Eigen::Ref<Eigen::MatrixXd> fu) const override {
    step(t, x, u, x_next);
    fx.setIdentity();
    fx(0, 2) = -dt_ * x[3] * std::sin(x[2]);
    fx(0, 3) = dt_ * std::cos(x[2]);
    fx(1, 2) = dt_ * x[3] * std::cos(x[2]);
    fx(1, 3) = dt_ * std::sin(x[2]);
    fu.setZero();
    fu(2, 1) = dt_;
    fu(3, 0) = dt_;
  }
  std::unique_ptr<ocp::Dynamics> clone() const override { return std::make_unique<Car>(*this); }

 private:
  double dt_ = 0.1;
};

TEST(IlqrWorkspace, FixedSizeMatchesDynamicOnANonlinearProblem) {
  const int T = 40, n = 4, m = 2;
  Eigen::MatrixXd H = 0.01 * Eigen::MatrixXd::Identity(n + m, n + m);
  H.bottomRightCorner(m, m) = 0.1 * Eigen::MatrixXd::Identity(m, m);
  H(0, 4) = H(4, 0) = 0.005;  // a cross term: lux != 0
  Eigen::VectorXd goal(4);
  goal << 1.0, 0.6, 0.3, 0.0;
  const Eigen::MatrixXd HT = 10.0 * Eigen::MatrixXd::Identity(n, n);
  ocp::Cost stage, terminal;
  stage.set_smooth(std::make_unique<test::TestQuadratic>(H, Eigen::VectorXd::Zero(n + m)));
  stage.add_max_term(test::abs_control(n, m, 0, 0.3));
  stage.add_max_term(test::abs_control(n, m, 1, 0.3));
  terminal.set_smooth(
      std::make_unique<test::TestQuadratic>(HT, -HT * goal, 0.5 * goal.dot(HT * goal)));
  const ocp::Problem problem(T, Eigen::VectorXd::Zero(n), std::make_unique<Car>(),
                             std::move(stage), std::move(terminal));
  ocp::DualWeights duals(problem);
  SmoothedObjective smoothed(problem, duals, 0.05);
  ActivePieceObjective active(problem);
  const Eigen::MatrixXd u0 = Eigen::MatrixXd::Constant(m, T, 0.2);
  for (double mu : {0.0, 1e-2}) {
    SCOPED_TRACE(mu);
    expect_same_runs<4, 2>(problem, smoothed, u0, 1, mu, 1e-10);
    expect_same_runs<4, 2>(problem, smoothed, u0, 6, mu, 1e-8);
    expect_same_runs<4, 2>(problem, active, u0, 6, mu, 1e-8);
  }
}

}  // namespace
}  // namespace tron::solvers
