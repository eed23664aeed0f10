# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""tron.symbolic's generated derivatives against two independent truths: central differences of
the generated values, and the C++ autodiff cart-pole (python/src/testing_cartpole.cpp: the same
model as a functor through ocp::Discretization, Jacobians by forward mode, second derivatives by
nested forward mode), for Euler, RK3 and RK4; and every kind of block of a richer model (costs,
max-terms, constraints, per-step parameters, the time symbol)."""
import numpy as np
import pytest
import sympy as sp

from tron import _tron
from tron import symbolic
from symbolic_models import CONSTANTS, cartpole_model, cartpole_parameters, unicycle_model

RNG = np.random.default_rng(7)
STEP = 6.0554544523933395e-06  # cbrt(machine epsilon): central differences' best step


def relative_error(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / max(1.0, float(np.max(np.abs(b)))))


def central_jacobian(f, z):
    """d f / dz (rows x len(z)) by central differences with relative steps."""
    columns = []
    for j in range(len(z)):
        h = STEP * max(1.0, abs(z[j]))
        zp, zm = z.copy(), z.copy()
        zp[j] += h
        zm[j] -= h
        columns.append((np.atleast_1d(f(zp)) - np.atleast_1d(f(zm))) / (2 * h))
    return np.array(columns).T


def assemble(xx, ux, uu):
    n, m = xx.shape[0], uu.shape[0]
    out = np.zeros((n + m, n + m))
    out[:n, :n], out[n:, :n], out[:n, n:], out[n:, n:] = xx, ux, np.asarray(ux).T, uu
    return out


@pytest.fixture(scope="module", params=["euler", "rk3", "rk4"])
def cartpole(request):
    model = cartpole_model(request.param)
    parts = model.build(cartpole_parameters(), 10)
    reference = _tron._testing.cartpole_dynamics(CONSTANTS, 0.05, request.param)
    return request.param, parts["dynamics"], reference


def test_dynamics_match_cpp_autodiff_and_central_differences(cartpole):
    integrator, dynamics, reference = cartpole
    assert dynamics.has_second_order and not reference.has_second_order
    for _ in range(5):
        x, u, w = RNG.normal(size=4), RNG.normal(size=1), RNG.normal(size=4)
        nxt, fx, fu = dynamics.linearize(0, x, u)
        ref_next, ref_fx, ref_fu = reference.linearize(0, x, u)
        assert relative_error(nxt, ref_next) <= 1e-12, integrator
        assert relative_error(dynamics.step(0, x, u), nxt) == 0.0  # step and linearize agree
        assert relative_error(fx, ref_fx) <= 1e-10 and relative_error(fu, ref_fu) <= 1e-10
        z = np.concatenate([x, u])
        numeric = central_jacobian(lambda zz: dynamics.step(0, zz[:4], zz[4:]), z)
        assert relative_error(np.hstack([fx, fu]), numeric) <= 1e-8
        # Second derivatives (DDP): sum_i w_i hess x_next,i.
        blocks = assemble(*dynamics.second_order(0, x, u, w))
        ref_blocks = assemble(*_tron._testing.cartpole_second_order(CONSTANTS, 0.05, integrator, x, u, w))
        assert relative_error(blocks, ref_blocks) <= 1e-10
        assert np.abs(ref_blocks).max() > 1e-3  # the check is not of zeros against zeros

        def weighted_gradient(zz):
            _, jx, ju = dynamics.linearize(0, zz[:4], zz[4:])
            return np.hstack([jx, ju]).T @ w
        assert relative_error(blocks, central_jacobian(weighted_gradient, z)) <= 1e-8


def test_discrete_dynamics_and_their_second_derivatives():
    a, b, c = sp.symbols("a b c")
    model = symbolic.Model([a, b], [c], dynamics=[a + 0.1 * sp.sin(b) * c, b * sp.exp(0.2 * a) + c**3],
                           name="discrete_test")
    dynamics = model.build({}, 5)["dynamics"]
    for _ in range(3):
        x, u, w = RNG.normal(size=2), RNG.normal(size=1), RNG.normal(size=2)
        nxt, fx, fu = dynamics.linearize(2, x, u)
        expected = [x[0] + 0.1 * np.sin(x[1]) * u[0], x[1] * np.exp(0.2 * x[0]) + u[0]**3]
        assert relative_error(nxt, expected) <= 1e-15
        z = np.concatenate([x, u])
        numeric = central_jacobian(lambda zz: dynamics.step(2, zz[:2], zz[2:]), z)
        assert relative_error(np.hstack([fx, fu]), numeric) <= 1e-8
        blocks = assemble(*dynamics.second_order(2, x, u, w))
        numeric = central_jacobian(lambda zz: np.hstack(dynamics.linearize(2, zz[:2], zz[2:])[1:]).T @ w, z)
        assert relative_error(blocks, numeric) <= 1e-8


@pytest.fixture(scope="module")
def unicycle():
    model = unicycle_model()
    reference = np.column_stack([np.linspace(0, 2, 11), np.linspace(0, 1, 11)])
    return model, model.build({"cx": 1.0, "cy": 0.4, "ref": reference}, 10), reference


def test_costs_terms_and_constraints_match_central_differences(unicycle):
    model, parts, reference = unicycle
    t = 3
    x, u = np.array([0.7, 0.2, 0.3]), np.array([0.6, -0.2])
    z = np.concatenate([x, u])
    smooth = parts["stage_smooth"]
    d = smooth.derivatives(t, x, u)
    value = lambda zz: smooth.value(t, zz[:3], zz[3:])  # noqa: E731
    expected = 0.05 * u[0]**2 + 0.02 * u[1]**2 + 0.1 * ((x[0] - reference[t, 0])**2 + (x[1] - reference[t, 1])**2) \
        + 0.01 * np.exp(0.1 * u[0]) * np.cos(x[2])**2
    assert relative_error(d["value"], expected) <= 1e-15  # the per-step parameter of step t
    assert relative_error(np.concatenate([d["lx"], d["lu"]]), central_jacobian(value, z)[0]) <= 1e-8
    gradient = lambda zz: np.concatenate([smooth.derivatives(t, zz[:3], zz[3:])[k] for k in ("lx", "lu")])  # noqa: E731
    assert relative_error(assemble(d["lxx"], d["lux"], d["luu"]), central_jacobian(gradient, z)) <= 1e-8
    obstacle = parts["stage_max_terms"][1]
    w = np.array([0.3, 0.7])
    g, gx, gu = obstacle.jacobians(t, x, u)
    numeric = central_jacobian(lambda zz: obstacle.values(t, zz[:3], zz[3:]), z)
    assert relative_error(np.hstack([gx, gu]), numeric) <= 1e-8
    hessians = assemble(*obstacle.weighted_hessians(t, x, u, w))
    numeric = central_jacobian(lambda zz: np.hstack(obstacle.jacobians(t, zz[:3], zz[3:])[1:]).T @ w, z)
    assert relative_error(hessians, numeric) <= 1e-8 and np.abs(hessians).max() > 1e-2
    speed, _ = parts["stage_constraints"][0]
    c, cx, cu = speed.jacobians(t, x, u)
    assert relative_error(c, [u[0] - 1.0 - 0.01 * t, -u[0] - 1.0]) <= 1e-15  # the time symbol
    assert relative_error(np.hstack([cx, cu]), central_jacobian(lambda zz: speed.values(t, zz[:3], zz[3:]), z)) <= 1e-8
    final, _ = parts["terminal_constraints"][0]
    assert final.equality and relative_error(final.values(10, x, np.zeros(0)), [x[1] - 1.0]) == 0.0


def test_structure_is_reported(unicycle):
    """Affine pieces, the L1 control term and the penalty rows are known to the solvers."""
    model, parts, _ = unicycle
    terms = parts["stage_max_terms"]
    assert len(terms) == 2 + 1  # the L1 term, the obstacle hinge, the penalised constraint row
    l1, obstacle, penalty = terms
    g, gx, gu = l1.jacobians(0, np.zeros(3), np.zeros(2))
    assert np.allclose(gu, [[0.2, 0.0], [-0.2, 0.0]]) and not np.any(gx)
    _, _, luu = obstacle.weighted_hessians(0, np.array([0.5, 0.5, 0.0]), np.zeros(2), np.array([0.5, 0.5]))
    assert not np.any(luu)  # the obstacle depends on x alone
    # The penalty is 5 max(0, 0.09 - |p - c|^2), zero before its first step.
    x = np.array([1.0, 0.4, 0.0])
    assert np.allclose(penalty.values(0, x, np.zeros(2)), [0.0, 0.0])
    assert np.allclose(penalty.values(1, x, np.zeros(2)), [0.0, 5 * 0.09])
    assert len(parts["stage_constraints"]) == 1 and len(parts["terminal_constraints"]) == 1


def test_l1_terms_are_recognised_for_admm():
    """w |u| written as [w u, -w u] runs under ADMM (which refuses any other max-term)."""
    p, v, a = sp.symbols("p v a")
    model = symbolic.Model([p, v], [a], continuous=[v, a], dt=0.1, stage_cost=0.1 * a**2,
                           stage_max_terms=[[0.5 * a, -0.5 * a]], terminal_cost=10 * (p - 1)**2 + v**2,
                           name="admm_l1")
    problem = model.problem(30, [0.0, 0.0])
    result = tron_solve(problem, solver="admm")
    assert result.usable
    hinge = symbolic.Model([p, v], [a], continuous=[v, a], dt=0.1, stage_max_terms=[[0, a - 1]],
                           terminal_cost=(p - 1)**2, name="admm_hinge")
    with pytest.raises(ValueError):
        tron_solve(hinge.problem(30, [0.0, 0.0]), solver="admm")


def tron_solve(problem, **options):
    import tron
    return tron.solve(problem, **options)


def test_linear_quadratic_models_are_certified_like_linear_problems():
    """Linear dynamics, convex quadratic costs and affine pieces are reported as such: TRON
    certifies the optimum as it does for the same tron.LinearProblem, at the same objective."""
    import tron
    p, v, a = sp.symbols("p v a")
    dt = 0.1
    model = symbolic.Model([p, v], [a], dynamics=[p + dt * v + 0.5 * dt**2 * a, v + dt * a],
                           stage_cost=p**2 + v**2 + 0.1 * a**2, stage_max_terms=[[0.5 * a, -0.5 * a]],
                           terminal_cost=10 * (p**2 + v**2), name="certified")
    symbolic_result = tron.solve(model.problem(40, [1.0, 0.0]))
    A = np.array([[1.0, dt], [0.0, 1.0]])
    B = np.array([[0.5 * dt**2], [dt]])
    linear = tron.LinearProblem(A, B, [1.0, 0.0], 40, Q=np.eye(2), R=[[0.1]], l1_u=[0.5],
                                terminal={"Q": 10 * np.eye(2)})
    reference = tron.solve(linear)
    assert symbolic_result.status == reference.status == "converged"
    assert np.isfinite(symbolic_result.gap) and symbolic_result.gap <= 1e-6
    assert abs(symbolic_result.objective - reference.objective) <= 1e-8 * reference.objective
