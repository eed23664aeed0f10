# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""The steerable needle (experiments/needle.hpp) written in SymPy, branch for branch: the
quaternion composition of the exact SE(3) step with its Taylor branches near zero angle as
Piecewise, the sign flip that keeps the angle in [0, pi], the stage cost with its box barrier
off at t = 0 (the time symbol), the L1 cost 10 |w| and the terminal quadratic. For
python/bench_symbolic.py, against tron._testing.needle_autodiff()."""
import math

import sympy as sp

from tron import symbolic


def half_angle(a2):
    """sin(a/2)/a and cos(a/2) as functions of a^2 (needle.hpp detail::half_angle)."""
    a = sp.sqrt(a2)
    s = sp.Piecewise((0.5 - a2 * (1.0 / 48.0 - a2 * (1.0 / 3840.0 - a2 * (1.0 / 645120.0 - a2 / 185794560.0))),
                      a2 < 1e-2), (sp.sin(0.5 * a) / a, True))
    c = sp.Piecewise((1.0 - a2 * (1.0 / 8.0 - a2 * (1.0 / 384.0 - a2 * (1.0 / 46080.0 - a2 / 10321920.0))),
                      a2 < 1e-2), (sp.cos(0.5 * a), True))
    return s, c


def left_jacobian_coefficients(a2):
    a = sp.sqrt(a2)
    b = sp.Piecewise((0.5 - a2 * (1.0 / 24.0 - a2 * (1.0 / 720.0 - a2 * (1.0 / 40320.0 - a2 / 3628800.0))),
                      a2 < 1e-2), ((1.0 - sp.cos(a)) / a2, True))
    c = sp.Piecewise((1.0 / 6.0 - a2 * (1.0 / 120.0 - a2 * (1.0 / 5040.0 - a2 * (1.0 / 362880.0 - a2 / 39916800.0))),
                      a2 < 1e-2), ((a - sp.sin(a)) / (a2 * a), True))
    return b, c


def cross(a, b):
    return sp.Matrix([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def needle_step(x, u, dt):
    p, r = sp.Matrix(x[:3]), sp.Matrix(x[3:])
    s_r, qw = half_angle(r.dot(r))
    qv = s_r * r
    omega = sp.Matrix([u[0] * u[2] * dt, 0, u[1] * dt])
    linear = sp.Matrix([0, 0, u[0] * dt])
    a2 = omega.dot(omega)
    b, c = left_jacobian_coefficients(a2)
    wl = cross(omega, linear)
    dp = linear + b * wl + c * cross(omega, wl)
    t1 = 2 * cross(qv, dp)
    rotated = dp + qw * t1 + cross(qv, t1)
    s_w, dw = half_angle(a2)
    dv = s_w * omega
    nw = qw * dw - qv.dot(dv)
    nv = qw * dv + dw * qv + cross(qv, dv)
    sign = sp.Piecewise((-1, nw < 0), (1, True))
    nw, nv = sign * nw, sign * nv
    s2 = nv.dot(nv)
    y2 = s2 / nw**2
    factor = sp.Piecewise(((2 / nw) * (1 - y2 * (1.0 / 3.0 - y2 * (1.0 / 5.0 - y2 / 7.0))), s2 < 1e-8),
                          (2 * sp.atan2(sp.sqrt(s2), nw) / sp.sqrt(s2), True))
    return list(p + rotated) + list(factor * nv)


def needle_model(dt=0.1):
    x = list(sp.symbols("p0:3 r0:3"))
    u = list(sp.symbols("v w k"))
    t = sp.Symbol("t")
    nominal, weights = (0.9, 0.0, 1.0), (1.5, 0.5, 1.0)
    effort = sum(0.5 * wi * (ui - ni)**2 for wi, ui, ni in zip(weights, u, nominal))
    barrier = sum(math.exp(-3.0) * (sp.exp(-xi) + sp.exp(xi)) for xi in x[:3])
    goal = (-1.5, -1.5, 2.8, 0.0, 0.0, 0.0)
    return symbolic.Model(
        x, u, dynamics=needle_step(x, u, dt), time=t,
        stage_cost=effort + sp.Piecewise((0, sp.Eq(t, 0)), (barrier, True)),
        stage_max_terms=[[10 * u[1], -10 * u[1]]],
        terminal_cost=0.5 * 100 * sum((xi - gi)**2 for xi, gi in zip(x, goal)),
        second_order=False, name="needle_symbolic")
