# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""Control bounds and side constraints from Python, checked against independent truth: the
optimality conditions of the box- or constraint-restricted QP computed here with NumPy
(projected gradient, KKT with the returned multipliers), an accelerated projected gradient
solve, and the same problem through `tron solve`."""
import json
import subprocess

import numpy as np
import pytest

import tron
from conftest import (SOURCE_DIR, accelerated_proximal_gradient, cli_has, cli_solve,
                      condensed_quadratic, double_integrator)

needs_cli_solve = pytest.mark.skipif(not cli_has("solve", "--out"),
                                     reason="this build's `tron solve` does not read problem files yet")

T = 20
X0 = np.array([1.0, -0.5, 0.2, 0.1])
Q, R, QT = np.eye(4), 0.1 * np.eye(2), 10.0 * np.eye(4)
U_MIN, U_MAX = np.array([-0.6, -np.inf]), np.array([0.6, 0.4])


def quadratic(A, B, x0):
    """The test QP's J(u) on the stacked controls: value, gradient, Hessian, x = c + Gamma u."""
    return condensed_quadratic(A, B, x0, Q, R, QT, T)


def box_qp_by_projected_gradient(grad, H, lo, hi):
    """min of the QP over the box lo <= u <= hi by accelerated projected gradient (FISTA)."""
    return accelerated_proximal_gradient(grad, H, lambda v, step: np.clip(v, lo, hi))


def bounded_problem(**bounds):
    A, B = double_integrator(T)
    return tron.Problem(T, X0, tron.LinearDynamics(A, B),
                        stage_cost=tron.Cost(smooth=tron.QuadraticCost(Q, R)),
                        terminal_cost=tron.Cost(smooth=tron.QuadraticCost(QT)), **bounds)


@pytest.mark.parametrize("solver", ["tron", "ilqr"])
def test_control_bounds_meet_the_projected_gradient_conditions(solver):
    A, B = double_integrator(T)
    value, grad, H, _, _ = quadratic(A, B, X0)
    lo, hi = np.tile(U_MIN, T), np.tile(U_MAX, T)
    # The bounds matter: the unbounded optimum leaves the box.
    free = np.linalg.solve(H, -grad(np.zeros(H.shape[0])))
    assert np.any(free < lo - 1e-3) or np.any(free > hi + 1e-3)

    problem = bounded_problem(u_min=U_MIN, u_max=U_MAX)
    result = tron.solve(problem, solver=solver)
    assert result.status == "converged", result.message
    u = result.u.reshape(-1)                      # u_0, u_1, ... stacked, as in `quadratic`
    assert np.all(u >= lo) and np.all(u <= hi)    # every iterate is feasible, so is the result
    assert np.sum((u == lo) | (u == hi)) >= 1     # some bound is active
    g = grad(u)
    projected = u - np.clip(u - g, lo, hi)
    assert np.max(np.abs(projected)) <= 1e-6 * max(1.0, np.max(np.abs(g)))
    best = value(box_qp_by_projected_gradient(grad, H, lo, hi))
    assert abs(result.objective - best) <= 1e-8 * best
    assert result.objective == pytest.approx(value(u), rel=1e-12)


def test_control_bounds_on_a_problem_can_be_set_read_and_cleared():
    problem = bounded_problem()
    assert problem.control_bounds is None
    unbounded = tron.solve(problem)
    problem.set_control_bounds(U_MIN, U_MAX)
    lo, hi = problem.control_bounds
    np.testing.assert_array_equal(lo, U_MIN)
    np.testing.assert_array_equal(hi, U_MAX)
    bounded = tron.solve(problem)
    assert np.all(bounded.u <= U_MAX) and np.all(bounded.u >= U_MIN)
    assert bounded.objective > unbounded.objective    # the box cuts off the free optimum
    assert bounded.multipliers is None                # no side constraints: no multipliers
    same = tron.solve(bounded_problem(u_min=U_MIN, u_max=U_MAX))
    np.testing.assert_array_equal(same.u, bounded.u)
    problem.set_control_bounds(u_max=[np.inf, 0.4])   # one side, one component
    np.testing.assert_array_equal(problem.control_bounds[0], [-np.inf, -np.inf])
    problem.clear_control_bounds()
    assert problem.control_bounds is None
    np.testing.assert_array_equal(tron.solve(problem).u, unbounded.u)


@pytest.mark.parametrize("call", ["init", "set"])
def test_bad_control_bounds_raise_value_error_naming_the_argument(call):
    def apply(**bounds):
        if call == "init":
            bounded_problem(**bounds)
        else:
            bounded_problem().set_control_bounds(**bounds)

    cases = [
        (dict(u_min=[-1.0, -1.0, -1.0], u_max=[1.0, 1.0]), r"u_min: expected shape \(2,\), got \(3,\)"),
        (dict(u_min=[-1.0, -1.0], u_max=np.ones((2, 1))), r"u_max: expected"),
        (dict(u_min=[-1.0, np.nan], u_max=[1.0, 1.0]), r"u_min\[1\]: must not be NaN"),
        (dict(u_min=[-1.0, -1.0], u_max=[np.nan, 1.0]), r"u_max\[0\]: must not be NaN"),
        (dict(u_min=[-1.0, 2.0], u_max=[1.0, 1.0]), r"u_min\[1\] = 2.0 > u_max\[1\] = 1.0: the box is empty"),
        (dict(u_min=[np.inf, -1.0]), r"u_min\[0\]: must be < \+inf"),
        (dict(u_max=[1.0, -np.inf]), r"u_max\[1\]: must be > -inf"),
        (dict(u_min=["a", "b"]), r"u_min"),
    ]
    for bounds, message in cases:
        with pytest.raises(ValueError, match=message):
            apply(**bounds)


def constrained_qp(**extra):
    """A smooth convex QP with every kind of constraint of the linear format."""
    A, B = double_integrator(T)
    # Every kind binds: without them u_0 reaches -3.3, u_1 0.96, the velocities -0.61 and
    # 0.31, p_x + v_x falls to -0.009 (at t = 13) and u_0 + u_1 reaches 0.35.
    constraints = dict(u_min=[-2.0, -np.inf], u_max=[np.inf, 0.6],
                       x_min=[-np.inf, -np.inf, -0.4, -np.inf], x_max=[np.inf, np.inf, np.inf, 0.25],
                       linear=[dict(cx=[-1.0, 0.0, -1.0, 0.0], cu=[0.0, 0.0], d=-0.05),
                               dict(cu=[1.0, 1.0], d=0.3)])
    return tron.LinearProblem(A, B, X0, T, Q=Q, R=R, terminal={"Q": QT},
                              constraints=constraints, **extra)


def constraint_rows(problem):
    """Every row c(u) = g'u + offset <= 0 of problem.constraints in the stacked controls u, as
    lists of (g, offset): stage[t][i] for the constraints of step t in the order of
    Result.multipliers (control bounds, linear rows, state bounds; None where a constraint does
    not apply: state bounds at t = 0) and terminal[i] (state bounds on x_T). Bound rows: for each
    component with a finite bound, the upper one (v - max) then the lower one (min - v)."""
    A, B = double_integrator(T)
    _, _, _, c, Gamma = quadratic(A, B, X0)
    n, m = B.shape
    spec = problem.constraints

    def state(t):          # x_t = offset + G u (x_0 = x0 is fixed)
        if t == 0:
            return X0, np.zeros((n, T * m))
        return c[(t - 1) * n:t * n], Gamma[(t - 1) * n:t * n]

    def control(t):
        G = np.zeros((m, T * m))
        G[:, t * m:(t + 1) * m] = np.eye(m)
        return np.zeros(m), G

    def bounds(lo, hi, offset, G):
        rows = []
        for i in range(len(lo)):
            if np.isfinite(hi[i]):
                rows.append((G[i], offset[i] - hi[i]))
            if np.isfinite(lo[i]):
                rows.append((-G[i], lo[i] - offset[i]))
        return rows

    def linear(t):
        (xo, xG), (_, uG) = state(t), control(t)
        rows = []
        for r in spec["linear"]:
            cx = np.zeros(n) if r["cx"] is None else r["cx"]
            cu = np.zeros(m) if r["cu"] is None else r["cu"]
            rows.append((cx @ xG + cu @ uG, cx @ xo - r["d"]))
        return rows

    stage = [[bounds(spec["u_min"], spec["u_max"], *control(t)), linear(t),
              bounds(spec["x_min"], spec["x_max"], *state(t)) if t >= 1 else None]
             for t in range(T)]
    terminal = [bounds(spec["x_min"], spec["x_max"], *state(T))]
    return stage, terminal


@pytest.mark.parametrize("solver", ["tron", "ilqr"])
def test_constrained_linear_problem_meets_the_kkt_conditions(solver):
    problem = constrained_qp()
    assert problem.has_constraints
    result = tron.solve(problem, solver=solver)
    assert result.status == "converged", result.message
    assert result.max_violation <= 1e-8
    A, B = double_integrator(T)
    value, grad, _, _, _ = quadratic(A, B, X0)
    u = result.u.reshape(-1)
    assert result.objective == pytest.approx(value(u), rel=1e-12)

    stage, terminal = constraint_rows(problem)
    mult = result.multipliers
    assert len(mult["stage"]) == T and len(mult["terminal"]) == 1
    lagrangian_grad = grad(u)
    active = 0
    for t in range(T):
        assert len(mult["stage"][t]) == 3
        for i, rows in enumerate(stage[t]):
            lam = mult["stage"][t][i]
            if rows is None:                     # state bounds do not apply at t = 0
                assert np.all(lam == 0.0)
                continue
            assert lam.shape == (len(rows),)
            for (g, offset), l in zip(rows, lam):
                ci = g @ u + offset
                assert ci <= 1e-8                # feasible
                assert l >= 0.0                  # dual feasible
                assert abs(l * ci) <= 1e-7       # complementary
                lagrangian_grad = lagrangian_grad + l * g
                active += l > 1e-6
    for (g, offset), l in zip(terminal[0], mult["terminal"][0]):
        assert g @ u + offset <= 1e-8 and l >= 0.0 and abs(l * (g @ u + offset)) <= 1e-7
        lagrangian_grad = lagrangian_grad + l * g
    assert active >= 2                           # the constraints bite
    # The box on u is also kept exactly by the inner solver (the problem carries it), so its
    # rows' multipliers may stay 0: stationarity is that of the Lagrangian over the box, the
    # projected gradient condition (at u_i = lower bound the derivative is >= 0, etc.).
    lo = np.tile(problem.constraints["u_min"], T)
    hi = np.tile(problem.constraints["u_max"], T)
    projected = u - np.clip(u - lagrangian_grad, lo, hi)
    assert np.max(np.abs(projected)) <= 1e-6 * max(1.0, np.max(np.abs(grad(u))))
    # ... which the box alone does not explain: the state and linear rows' multipliers count.
    assert np.max(np.abs(u - np.clip(u - grad(u), lo, hi))) > 1e-2


@needs_cli_solve
@pytest.mark.parametrize("solver", ["tron", "ilqr"])
def test_constrained_file_gives_the_cli_result(cli, tmp_path, solver):
    path = SOURCE_DIR / "tests" / "data" / "linear_constrained.json"
    expected = cli_solve(cli, path, tmp_path, "--solver", solver)
    problem = tron.LinearProblem.from_json(path)
    assert problem.has_constraints and problem.constraints["x_min"][0] == -np.inf
    result = tron.solve(problem, solver=solver)
    assert result.status == expected["status"]
    assert result.objective == expected["objective"]
    assert result.max_violation == expected["max_violation"]
    assert result.iterations == expected["iterations"]
    np.testing.assert_array_equal(result.x, np.array(expected["x"]))
    np.testing.assert_array_equal(result.u, np.array(expected["u"]))
    stage = [[list(r) for r in step] for step in result.multipliers["stage"]]
    assert stage == expected["multipliers"]["stage"]
    assert [list(r) for r in result.multipliers["terminal"]] == expected["multipliers"]["terminal"]
    mine = json.loads(result.to_json())
    for key in ("status", "objective", "x", "u", "max_violation", "multipliers"):
        assert mine[key] == expected[key]
    # The same problem from keyword arguments (constraints read back from the file): the same.
    again = tron.LinearProblem.from_json(problem.to_json())
    assert again.to_json() == problem.to_json()
    assert tron.solve(again, solver=solver).objective == result.objective


@needs_cli_solve
def test_control_bounds_of_a_linear_problem_go_to_the_file_and_the_cli(cli, tmp_path):
    A, B = double_integrator(T)
    problem = tron.LinearProblem(A, B, X0, T, Q=Q, R=R, terminal={"Q": QT}, l1_u=[0.1, 0.1])
    assert not problem.has_constraints and problem.constraints is None
    problem.set_control_bounds(U_MIN, U_MAX)
    assert problem.has_constraints
    np.testing.assert_array_equal(problem.constraints["u_max"], U_MAX)
    path = tmp_path / "bounded.json"
    path.write_text(problem.to_json())
    expected = cli_solve(cli, path, tmp_path)
    result = tron.solve(problem)
    assert result.objective == expected["objective"]
    np.testing.assert_array_equal(result.u, np.array(expected["u"]))
    assert np.all(result.u >= U_MIN) and np.all(result.u <= U_MAX)
    problem.clear_control_bounds()
    assert not problem.has_constraints and "constraints" not in json.loads(problem.to_json())


@needs_cli_solve
def test_bad_constraints_raise_the_cli_message(cli, tmp_path):
    A, B = double_integrator(T)
    cases = [
        (dict(u_min=[2.0, 0.0], u_max=[1.0, 1.0]), "constraints.u_min[0]"),
        (dict(u_min=[0.0]), "constraints.u_min"),
        (dict(x_max=[np.nan, 0.0, 0.0, 0.0]), "constraints.x_max"),
        (dict(linear=[dict(cx=[1.0, 0.0, 0.0, 0.0])]), "constraints.linear[0].d: missing required field"),
        (dict(linear=[dict(cu=[1.0], d=1.0)]), "constraints.linear[0].cu"),
        (dict(linear=[dict(d=-1.0)]), "constraints.linear[0]"),
    ]
    for constraints, field in cases:
        with pytest.raises(ValueError) as error:
            tron.LinearProblem(A, B, X0, T, Q=Q, constraints=constraints)
        assert str(error.value).startswith(field), str(error.value)
        if any(isinstance(v, list) and any(isinstance(x, float) and np.isnan(x) for x in v)
               for v in constraints.values()):
            continue                                    # JSON has no NaN
        doc = {"horizon": T, "x0": X0.tolist(), "A": A.tolist(), "B": B.tolist(),
               "constraints": {k: ([None if np.isinf(x) else x for x in v] if k != "linear" else v)
                               for k, v in constraints.items()}}
        path = tmp_path / "bad.json"
        path.write_text(json.dumps(doc))
        run = subprocess.run([str(cli), "solve", str(path), "--quiet"], capture_output=True, text=True)
        assert run.returncode == 2
        assert str(error.value) in run.stderr
    with pytest.raises(ValueError, match="constraints.x_mni: unknown field"):
        tron.LinearProblem(A, B, X0, T, constraints={"x_mni": [0.0] * 4})
    with pytest.raises(ValueError, match="constraints.linear"):
        tron.LinearProblem(A, B, X0, T, constraints={"linear": {"d": 1.0}})


def test_constrained_options_and_arguments():
    problem = constrained_qp()
    defaults = tron.default_options("tron", constrained=True)
    assert {"constraint_tolerance", "penalty_initial", "inner", "admm", "max_inner_iterations"} <= set(defaults)
    assert "gap_tolerance" not in defaults
    assert "constraint_tolerance" not in tron.default_options("tron")
    with pytest.raises(TypeError, match="gap_tolerance"):
        tron.solve(problem, gap_tolerance=1e-6)
    with pytest.raises(ValueError):
        tron.solve(problem, penalty_increase=0.5)
    with pytest.raises(TypeError, match="duals"):
        tron.solve(problem, duals=tron.solve(tron.LinearProblem.from_json(
            SOURCE_DIR / "tests" / "data" / "linear_example.json")).duals)
    rows = []
    short = tron.solve(problem, max_iterations=2, callback=lambda r: rows.append(r["max_violation"]))
    assert short.iterations == 2 and short.status == "max_iterations"
    assert len(rows) >= 2 and all(np.isfinite(v) for v in rows)
    assert [h["max_violation"] for h in short.history][-len(rows):] == rows
