# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""Models the tron.symbolic tests share: the cart-pole of tron._testing (python/src/
testing_cartpole.cpp) written in SymPy, and a unicycle with a disc obstacle, a nonlinear cost,
constraints and parameters for the derivative checks."""
import numpy as np
import sympy as sp

from tron import symbolic

CONSTANTS = (1.0, 0.1, 0.5, 9.81)  # cart mass, pole mass, pole length, gravity
GOAL = np.array([0.0, np.pi, 0.0, 0.0])


def cartpole_xdot(x, f, constants=CONSTANTS):
    """The continuous cart-pole of testing_cartpole.cpp, term for term."""
    mc, mp, length, g = constants
    pos, th, v, om = x
    s, c = sp.sin(th), sp.cos(th)
    den = mc + mp * s * s
    return [v, om, (f + mp * s * (length * om * om + g * c)) / den,
            (-f * c - mp * length * om * om * c * s - (mc + mp) * g * s) / (length * den)]


def cartpole_model(integrator="rk4", dt=0.05, second_order=True, name=None):
    """Stage r f^2 + w |f|, terminal sum_i q_i (x_i - goal_i)^2; r, w, q and the goal are
    parameters."""
    x = list(sp.symbols("pos theta v omega"))
    f = sp.Symbol("f")
    goal, q = list(sp.symbols("goal0:4")), list(sp.symbols("q0:4"))
    r, w = sp.symbols("r w")
    return symbolic.Model(
        x, [f], continuous=cartpole_xdot(x, f), dt=dt, integrator=integrator,
        stage_cost=r * f**2, stage_max_terms=[[w * f, -w * f]],
        terminal_cost=sum(qi * (xi - gi)**2 for qi, xi, gi in zip(q, x, goal)),
        parameters={"goal": goal, "q": q, "r": r, "w": w}, second_order=second_order,
        name=name or f"cartpole_{integrator}")


def cartpole_parameters(q=10.0, r=0.01, w=0.5, goal=GOAL):
    return {"goal": goal, "q": [q] * 4, "r": r, "w": w}


def unicycle_model():
    """A unicycle (px, py, heading; speed, turn rate) by RK3, with a time-varying reference
    (per-step parameter), a disc obstacle as a hinge, a nonlinear smooth cost, an inequality
    (speed limit that grows with t), an equality at the end and an exact penalty."""
    px, py, h = sp.symbols("px py h")
    v, om = sp.symbols("v om")
    t = sp.Symbol("t")
    cx, cy, radius = sp.symbols("cx cy radius")
    ref = list(sp.symbols("ref0:2"))
    x, u = [px, py, h], [v, om]
    distance = sp.sqrt((px - cx)**2 + (py - cy)**2)
    return symbolic.Model(
        x, u, continuous=[v * sp.cos(h), v * sp.sin(h), om], dt=0.1, integrator="rk3",
        stage_cost=0.05 * v**2 + 0.02 * om**2 + 0.1 * ((px - ref[0])**2 + (py - ref[1])**2)
        + 0.01 * sp.exp(0.1 * v) * sp.cos(h) ** 2,
        stage_max_terms=[[0.2 * v, -0.2 * v], [0, 10 * (radius - distance)]],
        terminal_cost=20 * ((px - 2)**2 + (py - 1)**2),
        terminal_max_terms=[[h - 0.1, 0.1 - h]],
        stage_constraints=[symbolic.inequality([v - 1.0 - 0.01 * t, -v - 1.0]),
                           symbolic.inequality(0.3**2 - (px - cx)**2 - (py - cy)**2,
                                               first_step=1, penalty=5.0)],
        terminal_constraints=[symbolic.equality([py - 1.0])],
        parameters={"cx": cx, "cy": cy, "radius": radius}, per_step_parameters={"ref": ref},
        defaults={"radius": 0.5}, time=t, name="unicycle_test")
