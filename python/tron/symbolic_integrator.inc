// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The discrete dynamics of a tron.symbolic model, pasted into its generated source after the
// block functions dynamics_v, dynamics_vj (and dynamics_h), the constants kN (states), kM
// (controls) and kIntegrator, and jac_times / jac_transpose_times (the products with f's
// Jacobian, its structural zeros left out). Continuous models xdot = f(x, u) are integrated over h with the
// control held exactly as tron::ocp::Discretization does (its probes and its combination, in
// its order of operations); Jacobians follow by the forward chain rule through the stages;
// the weighted second derivatives sum_i w_i d2 x_next,i / dz2 by the second-order adjoint rule:
// with mu_j the adjoint of the stage slope k_j = f(p_j, u), they are
// sum_j D_j' (sum_i mu_j,i hess f_i(p_j, u)) D_j with D_j = d(p_j, u) / dz, the stages' linear
// combinations adding no curvature. Sizes are compile-time constants, so the loops unroll.

namespace {

constexpr int kNz = kN + kM;
constexpr int kStages = kIntegrator == kRk4 ? 4 : kIntegrator == kRk3 ? 3 : 1;

// The rule as p_j = x + h sum_{l<j} a_jl k_l, x_next = x + h sum_j b_j k_j (derivatives).
constexpr double a_coefficient(int j, int l) {
  if (kIntegrator == kRk3) return j == 1 ? 0.5 : j == 2 ? (l == 0 ? -1.0 : 2.0) : 0.0;
  if (kIntegrator == kRk4) return l == j - 1 ? (j == 3 ? 1.0 : 0.5) : 0.0;
  return 0.0;
}
constexpr double b_coefficient(int j) {
  if (kIntegrator == kRk3) return j == 1 ? 4.0 / 6.0 : 1.0 / 6.0;
  if (kIntegrator == kRk4) return (j == 1 || j == 2) ? 2.0 / 6.0 : 1.0 / 6.0;
  return 1.0;
}

struct Stages {
  double probe[kStages][kN];
  double k[kStages][kN];
  double jac[kStages][kN * kNz];  // row-major, from dynamics_vj
  double dp[kStages][kN * kNz];   // d p_j / dz, row-major
  double dk[kStages][kN * kNz];   // d k_j / dz, row-major
};

// d p_j / dz = E + h sum_{l<j} a_jl d k_l / dz (E = [I 0]) and d k_j / dz = J_j D_j, stage
// by stage; a template on the stage so that the rule's zeros drop out at compile time.
template <int J>
void add_stage_derivatives(double h, Stages& s) {
  if constexpr (J < kStages) {
    double* dp = s.dp[J];
    for (int r = 0; r < kN * kNz; ++r) dp[r] = 0.0;
    for (int i = 0; i < kN; ++i) dp[i * kNz + i] = 1.0;
    for (int l = 0; l < J; ++l) {
      const double a = h * a_coefficient(J, l);
      if (a_coefficient(J, l) == 0.0) continue;
      for (int r = 0; r < kN * kNz; ++r) dp[r] += a * s.dk[l][r];
    }
    jac_times(s.jac[J], dp, s.dk[J]);
    add_stage_derivatives<J + 1>(h, s);
  }
}

void run_stages(double t, const double* x, const double* u, const double* p, const double* pt, double h,
                Stages& s, bool derivatives) {
  auto evaluate = [&](int j) {
    if (derivatives) {
      dynamics_vj(t, s.probe[j], u, p, pt, s.k[j], s.jac[j]);
    } else {
      dynamics_v(t, s.probe[j], u, p, pt, s.k[j]);
    }
  };
  const double half_h = h * 0.5;
  for (int i = 0; i < kN; ++i) s.probe[0][i] = x[i];
  evaluate(0);
  if constexpr (kIntegrator == kRk3) {
    for (int i = 0; i < kN; ++i) s.probe[1][i] = x[i] + half_h * s.k[0][i];
    evaluate(1);
    for (int i = 0; i < kN; ++i) s.probe[2][i] = x[i] + h * (2.0 * s.k[1][i] - s.k[0][i]);
    evaluate(2);
  } else if constexpr (kIntegrator == kRk4) {
    for (int i = 0; i < kN; ++i) s.probe[1][i] = x[i] + half_h * s.k[0][i];
    evaluate(1);
    for (int i = 0; i < kN; ++i) s.probe[2][i] = x[i] + half_h * s.k[1][i];
    evaluate(2);
    for (int i = 0; i < kN; ++i) s.probe[3][i] = x[i] + h * s.k[2][i];
    evaluate(3);
  }
  if (!derivatives) return;
  add_stage_derivatives<0>(h, s);
}

void combine(const double* x, const Stages& s, double h, double* x_next) {
  const double sixth_h = h / 6.0;
  for (int i = 0; i < kN; ++i) {
    if constexpr (kIntegrator == kEuler) {
      x_next[i] = x[i] + h * s.k[0][i];
    } else if constexpr (kIntegrator == kRk3) {
      x_next[i] = x[i] + sixth_h * (s.k[0][i] + 4.0 * s.k[1][i] + s.k[2][i]);
    } else {
      x_next[i] = x[i] + sixth_h * (s.k[0][i] + 2.0 * (s.k[1][i] + s.k[2][i]) + s.k[3][i]);
    }
  }
}

}  // namespace

// x_next (n) = F(x, u).
extern "C" void dynamics_step(double t, const double* x, const double* u, const double* p, const double* pt, double h,
                   double* x_next) {
  if constexpr (kIntegrator == kDiscrete) {
    (void)h;
    dynamics_v(t, x, u, p, pt, x_next);
  } else {
    Stages s;
    run_stages(t, x, u, p, pt, h, s, false);
    combine(x, s, h, x_next);
  }
}

// x_next and the Jacobians fx (n x n), fu (n x m), column-major with leading dimensions.
extern "C" void dynamics_linearize(double t, const double* x, const double* u, const double* p, const double* pt, double h,
                        double* x_next, double* fx, long ldfx, double* fu, long ldfu) {
  if constexpr (kIntegrator == kDiscrete) {
    (void)h;
    double jac[kN * kNz];
    dynamics_vj(t, x, u, p, pt, x_next, jac);
    for (int i = 0; i < kN; ++i) {
      for (int c = 0; c < kN; ++c) fx[i + ldfx * c] = jac[i * kNz + c];
      for (int c = 0; c < kM; ++c) fu[i + ldfu * c] = jac[i * kNz + kN + c];
    }
  } else {
    Stages s;
    run_stages(t, x, u, p, pt, h, s, true);
    combine(x, s, h, x_next);
    for (int i = 0; i < kN; ++i) {
      for (int c = 0; c < kNz; ++c) {
        double v = c == i ? 1.0 : 0.0;
        for (int j = 0; j < kStages; ++j) v += h * b_coefficient(j) * s.dk[j][i * kNz + c];
        if (c < kN) {
          fx[i + ldfx * c] = v;
        } else {
          fu[i + ldfu * (c - kN)] = v;
        }
      }
    }
  }
}

#if TRON_SYMBOLIC_SECOND_ORDER
// Adds sum_i w_i d2 x_next,i / dz2 into qxx (n x n), qux (m x n), quu (m x m), column-major.
extern "C" void dynamics_add_second_order(double t, const double* x, const double* u, const double* p, const double* pt,
                               double h, const double* w, double* qxx, long ldxx, double* qux, long ldux,
                               double* quu, long lduu) {
  double total[kNz * kNz];
  if constexpr (kIntegrator == kDiscrete) {
    (void)h;
    dynamics_h(t, x, u, p, pt, w, total);
  } else {
    Stages s;
    run_stages(t, x, u, p, pt, h, s, true);
    double mu[kStages][kN];
    for (int j = kStages - 1; j >= 0; --j) {
      for (int i = 0; i < kN; ++i) mu[j][i] = h * b_coefficient(j) * w[i];
      for (int l = j + 1; l < kStages; ++l) {
        if (a_coefficient(l, j) == 0.0) continue;
        double v[kN];
        jac_transpose_times(s.jac[l], mu[l], v);
        for (int i = 0; i < kN; ++i) mu[j][i] += h * a_coefficient(l, j) * v[i];
      }
    }
    for (int k = 0; k < kNz * kNz; ++k) total[k] = 0.0;
    for (int j = 0; j < kStages; ++j) {
      double hess[kNz * kNz], hd[kNz * kNz];
      dynamics_h(t, s.probe[j], u, p, pt, mu[j], hess);
      // D_j (kNz x kNz): rows of x are d p_j / dz, rows of u the identity.
      auto d = [&](int r, int c) { return r < kN ? s.dp[j][r * kNz + c] : (r == c ? 1.0 : 0.0); };
      for (int r = 0; r < kNz; ++r) {
        for (int c = 0; c < kNz; ++c) {
          double v = 0.0;
          for (int k = 0; k < kNz; ++k) v += hess[r * kNz + k] * d(k, c);
          hd[r * kNz + c] = v;
        }
      }
      for (int r = 0; r < kNz; ++r) {
        for (int c = 0; c < kNz; ++c) {
          double v = 0.0;
          for (int k = 0; k < kNz; ++k) v += d(k, r) * hd[k * kNz + c];
          total[r * kNz + c] += v;
        }
      }
    }
  }
  for (int c = 0; c < kN; ++c) {
    for (int r = 0; r < kN; ++r) qxx[r + ldxx * c] += total[r * kNz + c];
    for (int r = 0; r < kM; ++r) qux[r + ldux * c] += total[(kN + r) * kNz + c];
  }
  for (int c = 0; c < kM; ++c) {
    for (int r = 0; r < kM; ++r) quu[r + lduu * c] += total[(kN + r) * kNz + kN + c];
  }
}
#endif
