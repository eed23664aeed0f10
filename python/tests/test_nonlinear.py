# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""User-defined nonlinear problems from Python callables: the finite-difference derivatives
against analytic ones, and a unicycle with an L1 control cost against the same problem built in
C++ (tron._testing.unicycle)."""
import numpy as np
import pytest

import tron
from tron import _tron

T, DT = 40, 0.1
X0 = np.array([0.0, 0.0, 0.0])
GOAL = np.array([1.0, 1.0, 0.5 * np.pi])
R = np.diag([0.05, 0.02])
Q = 50.0 * np.eye(3)
L1 = np.array([0.1, 0.05])


def unicycle_step(t, x, u):
    return np.array([x[0] + DT * u[0] * np.cos(x[2]),
                     x[1] + DT * u[0] * np.sin(x[2]),
                     x[2] + DT * u[1]])


def unicycle_jacobian(t, x, u):
    c, s = np.cos(x[2]), np.sin(x[2])
    fx = np.array([[1.0, 0.0, -DT * u[0] * s], [0.0, 1.0, DT * u[0] * c], [0.0, 0.0, 1.0]])
    fu = np.array([[DT * c, 0.0], [DT * s, 0.0], [0.0, DT]])
    return fx, fu


def python_unicycle(jacobian=None, derivatives=False):
    dynamics = tron.Dynamics(unicycle_step, state_dim=3, control_dim=2, jacobian=jacobian)
    if derivatives:
        effort = tron.SmoothCost(lambda t, x, u: float(u @ R @ u),
                                 gradient=lambda t, x, u: (np.zeros(3), 2.0 * R @ u),
                                 hessian=lambda t, x, u: (np.zeros((3, 3)), np.zeros((2, 3)), 2.0 * R))
    else:
        effort = tron.SmoothCost(lambda t, x, u: float(u @ R @ u))
    # L1 as one 2-piece max-term per control: max(w u_i, -w u_i).
    l1_terms = [tron.MaxTerm(lambda t, x, u, i=i: np.array([L1[i] * u[i], -L1[i] * u[i]]),
                             num_pieces=2, affine=True) for i in range(2)]
    goal = tron.SmoothCost(lambda t, x, u: float((x - GOAL) @ Q @ (x - GOAL)))
    return tron.Problem(T, X0, dynamics, tron.Cost(smooth=effort, max_terms=l1_terms),
                        tron.Cost(smooth=goal), u0=np.tile([0.5, 0.0], (T, 1)))


def cpp_unicycle():
    problem = _tron._testing.unicycle(T, DT, X0, GOAL, R, Q, L1)
    problem.u0 = np.tile([0.5, 0.0], (T, 1))
    return problem


def test_finite_difference_derivatives_match_analytic_ones():
    rng = np.random.default_rng(0)
    fd = tron.Dynamics(unicycle_step, 3, 2)
    exact = tron.Dynamics(unicycle_step, 3, 2, jacobian=unicycle_jacobian)
    for _ in range(5):
        x, u = rng.normal(size=3), rng.normal(size=2)
        _, fx, fu = fd.linearize(0, x, u)
        _, fx_e, fu_e = exact.linearize(0, x, u)
        np.testing.assert_allclose(fx, fx_e, atol=1e-9)
        np.testing.assert_allclose(fu, fu_e, atol=1e-9)
    # A smooth cost with non-trivial curvature: f = exp(x0) sin(u0) + x1^2 u1^3.
    f = tron.SmoothCost(lambda t, x, u: float(np.exp(x[0]) * np.sin(u[0]) + x[1] ** 2 * u[1] ** 3))
    x, u = np.array([0.3, -0.7]), np.array([0.4, 1.1])
    d = f.derivatives(0, x, u)
    e0, s0, c0 = np.exp(x[0]), np.sin(u[0]), np.cos(u[0])
    np.testing.assert_allclose(d["lx"], [e0 * s0, 2 * x[1] * u[1] ** 3], rtol=1e-8)
    np.testing.assert_allclose(d["lu"], [e0 * c0, 3 * x[1] ** 2 * u[1] ** 2], rtol=1e-8)
    np.testing.assert_allclose(d["lxx"], [[e0 * s0, 0], [0, 2 * u[1] ** 3]], rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(d["lux"], [[e0 * c0, 0], [0, 6 * x[1] * u[1] ** 2]], rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(d["luu"], [[-e0 * s0, 0], [0, 6 * x[1] ** 2 * u[1]]], rtol=1e-6, atol=1e-6)
    # Max-term: pieces (x0 * u0, x1^2), weighted Hessians w0 [[0,1],[1,0]] (x0,u0) + w1 2 (x1,x1).
    term = tron.MaxTerm(lambda t, x, u: np.array([x[0] * u[0], x[1] ** 2]), num_pieces=2)
    g, gx, gu = term.jacobians(0, x, u)
    np.testing.assert_allclose(gx, [[u[0], 0], [0, 2 * x[1]]], atol=1e-9)
    np.testing.assert_allclose(gu, [[x[0], 0], [0, 0]], atol=1e-9)
    lxx, lux, luu = term.weighted_hessians(0, x, u, [0.25, 0.75])
    np.testing.assert_allclose(lxx, [[0, 0], [0, 1.5]], atol=1e-6)
    np.testing.assert_allclose(lux, [[0.25, 0], [0, 0]], atol=1e-6)
    np.testing.assert_allclose(luu, np.zeros((2, 2)), atol=1e-6)


def test_python_and_cpp_unicycles_agree_on_values():
    py_problem, cpp_problem = python_unicycle(), cpp_unicycle()
    u = np.random.default_rng(3).normal(size=(T, 2))
    np.testing.assert_allclose(py_problem.rollout(u), cpp_problem.rollout(u), rtol=0, atol=1e-12)
    assert py_problem.objective(u) == pytest.approx(cpp_problem.objective(u), rel=1e-12)
    assert py_problem.is_python and not cpp_problem.is_python


@pytest.mark.parametrize("variant", ["finite_differences", "analytic"])
def test_unicycle_with_l1_controls_matches_the_cpp_problem(variant):
    if variant == "analytic":
        problem = python_unicycle(jacobian=unicycle_jacobian, derivatives=True)
    else:
        problem = python_unicycle()
    options = dict(schedule=dict(eta_initial=0.1, eta_decrease=0.5, eta_min=1e-6),
                   max_iterations=100)
    reference = tron.solve(cpp_unicycle(), **options)
    result = tron.solve(problem, **options)
    assert reference.status in ("converged", "max_iterations"), reference.message
    assert result.status in ("converged", "max_iterations"), result.message
    # Independent check of the reported numbers: the true objective of the returned controls.
    assert result.objective == pytest.approx(cpp_unicycle().objective(result.u), rel=1e-12)
    assert abs(result.objective - reference.objective) <= 1e-6 * max(1.0, abs(reference.objective))
    assert result.objective < problem.objective(problem.u0)


@pytest.mark.parametrize("variant", ["finite_differences", "analytic"])
def test_admm_splits_python_l1_terms_as_it_splits_the_cpp_ones(variant):
    # The Python max(w u_i, -w u_i) terms are recognised as L1 control terms, with the weights
    # of the C++ abs_control terms, so ADMM runs the same iterations on both problems.
    if variant == "analytic":
        problem = python_unicycle(jacobian=unicycle_jacobian, derivatives=True)
    else:
        problem = python_unicycle()
    options = dict(rho=1.0, max_iterations=200)
    reference = tron.solve(cpp_unicycle(), solver="admm", **options)
    result = tron.solve(problem, solver="admm", **options)
    assert reference.status in ("converged", "max_iterations"), reference.message
    assert result.status == reference.status, result.message
    assert result.objective == pytest.approx(cpp_unicycle().objective(result.u), rel=1e-12)
    assert abs(result.objective - reference.objective) <= 1e-6 * max(1.0, abs(reference.objective))
    assert result.objective < problem.objective(problem.u0)


def test_admm_refuses_python_max_terms_that_are_not_l1_control_terms():
    dynamics = tron.Dynamics(unicycle_step, state_dim=3, control_dim=2)
    effort = tron.SmoothCost(lambda t, x, u: float(u @ R @ u))
    not_l1 = [
        # Not symmetric (max(w u_0, -2w u_0)), on the state, with an offset, two components.
        tron.MaxTerm(lambda t, x, u: np.array([0.1 * u[0], -0.2 * u[0]]), num_pieces=2, affine=True),
        tron.MaxTerm(lambda t, x, u: np.array([0.1 * x[0], -0.1 * x[0]]), num_pieces=2, affine=True),
        tron.MaxTerm(lambda t, x, u: np.array([0.1 * u[0] + 1, -0.1 * u[0]]), num_pieces=2, affine=True),
        tron.MaxTerm(lambda t, x, u: np.array([u[0] + u[1], -u[0] - u[1]]), num_pieces=2, affine=True),
        # L1 at t = 0 only, and an L1 term not declared affine.
        tron.MaxTerm(lambda t, x, u: np.array([0.1 * u[0], -0.1 * u[0]]) * (t == 0), num_pieces=2,
                     affine=True),
        tron.MaxTerm(lambda t, x, u: np.array([0.1 * u[0], -0.1 * u[0]]), num_pieces=2),
    ]
    for term in not_l1:
        problem = tron.Problem(T, X0, dynamics, tron.Cost(smooth=effort, max_terms=[term]))
        with pytest.raises(ValueError, match="L1"):
            tron.solve(problem, solver="admm", max_iterations=2)
