# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""Side constraints built from the C++ parts (tron.LinearConstraint, state_bounds,
control_bounds) on any tron.Problem, Python dynamics included: the augmented Lagrangian's
answer against the same constraints through the linear format, and against its own optimality
conditions."""
import numpy as np
import pytest

import tron
from conftest import double_integrator

T = 20
X0 = np.array([1.0, -0.5, 0.2, 0.1])
Q, R, QT = np.eye(4), 0.1 * np.eye(2), 10.0 * np.eye(4)


def test_constraints_on_a_problem_match_the_linear_format():
    A, B = double_integrator(T)
    bounds = dict(u_min=[-2.0, -np.inf], u_max=[np.inf, 0.6])
    x_min, x_max = [-np.inf, -np.inf, -0.4, -np.inf], [np.inf, np.inf, np.inf, 0.25]
    linear = tron.LinearProblem(A, B, X0, T, Q=Q, R=R, terminal={"Q": QT},
                                constraints=dict(bounds, x_min=x_min, x_max=x_max,
                                                 linear=[dict(cx=[-1.0, 0.0, -1.0, 0.0], d=-0.05)]))
    problem = tron.Problem(T, X0, tron.LinearDynamics(A, B),
                           stage_cost=tron.Cost(smooth=tron.QuadraticCost(Q, R)),
                           terminal_cost=tron.Cost(smooth=tron.QuadraticCost(QT)), **bounds)
    # The order of the linear format: control bounds, linear rows, state bounds from t = 1,
    # terminal state bounds.
    problem.add_stage_constraint(tron.control_bounds(bounds["u_min"], bounds["u_max"]))
    problem.add_stage_constraint(tron.LinearConstraint([[-1.0, 0.0, -1.0, 0.0]], np.zeros((1, 2)), [-0.05]))
    problem.add_stage_constraint(tron.state_bounds(x_min, x_max), first_step=1)
    problem.add_terminal_constraint(tron.state_bounds(x_min, x_max))
    assert problem.has_constraints and problem.num_constraints == (3, 1)
    expected = tron.solve(linear)
    result = tron.solve(problem)
    assert expected.status == "converged"
    # The same constraints on the same problem (built from other parts: equal up to rounding).
    assert result.status == expected.status
    assert result.objective == pytest.approx(expected.objective, rel=1e-9)
    np.testing.assert_allclose(result.u, expected.u, rtol=0, atol=1e-6)
    assert len(result.multipliers["stage"]) == T
    for mine, theirs in zip(result.multipliers["stage"], expected.multipliers["stage"]):
        for a, b in zip(mine, theirs):
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-5)
    problem.clear_constraints()
    assert not problem.has_constraints and tron.solve(problem).multipliers is None


@pytest.mark.parametrize("solver", ["tron", "ilqr"])
def test_python_unicycle_reaches_its_goal_exactly_within_its_bounds(solver):
    dt, horizon = 0.1, 30

    def step(t, x, u):
        return np.array([x[0] + dt * u[0] * np.cos(x[2]), x[1] + dt * u[0] * np.sin(x[2]), x[2] + dt * u[1]])

    def jacobian(t, x, u):         # exact: the constraint tolerance 1e-8 is below FD accuracy
        c, s = np.cos(x[2]), np.sin(x[2])
        fx = np.array([[1.0, 0.0, -dt * u[0] * s], [0.0, 1.0, dt * u[0] * c], [0.0, 0.0, 1.0]])
        fu = np.array([[dt * c, 0.0], [dt * s, 0.0], [0.0, dt]])
        return fx, fu

    effort = tron.QuadraticCost(np.zeros((3, 3)), np.diag([0.1, 0.05]))
    problem = tron.Problem(horizon, np.zeros(3), tron.Dynamics(step, 3, 2, jacobian=jacobian),
                           stage_cost=tron.Cost(smooth=effort, max_terms=tron.l1_controls([0.1, 0.05])),
                           u0=np.tile([0.5, 0.1], (horizon, 1)))
    goal = np.array([1.0, 0.6])
    problem.add_terminal_constraint(tron.LinearConstraint(np.eye(2), None, goal, equality=True))
    problem.add_stage_constraint(tron.state_bounds([-np.inf, -0.05, -np.inf], [np.inf, np.inf, 1.2]),
                                 first_step=1)
    result = tron.solve(problem, solver=solver)
    assert result.status == "converged", result.message
    assert result.max_violation <= 1e-8
    np.testing.assert_allclose(result.x[-1, :2], goal, rtol=0, atol=1e-8)
    assert result.x[1:, 1].min() >= -0.05 - 1e-8 and result.x[1:-1, 2].max() <= 1.2 + 1e-8
    # Without the terminal constraint (nothing pulls it) the unicycle would stay near the start.
    assert np.linalg.norm(result.x[-1, :2]) > 1.0
    nu = result.multipliers["terminal"][0]
    assert nu.shape == (2,) and np.all(np.isfinite(nu)) and np.max(np.abs(nu)) > 1e-3


def test_bad_constraints_raise_value_error_naming_the_argument():
    A, B = double_integrator(T)
    problem = tron.Problem(T, X0, tron.LinearDynamics(A, B),
                           stage_cost=tron.Cost(smooth=tron.QuadraticCost(Q, R)))
    with pytest.raises(ValueError, match="cx"):
        tron.LinearConstraint([[1.0, np.nan]], None, [1.0])
    with pytest.raises(ValueError, match="rows"):
        tron.LinearConstraint(np.ones((2, 4)), None, [1.0])
    with pytest.raises(ValueError, match=r"state_bounds\[1\]: lower bound"):
        tron.state_bounds([0.0, 2.0], [1.0, 1.0])
    with pytest.raises(ValueError, match="state_bounds"):
        tron.state_bounds([0.0, np.nan], [1.0, 1.0])
    with pytest.raises(ValueError, match="no finite bound"):
        tron.control_bounds([-np.inf, -np.inf], [np.inf, np.inf])
    with pytest.raises(ValueError, match="cx has 5 columns, the state has 4"):
        problem.add_stage_constraint(tron.LinearConstraint(np.ones((1, 5)), None, [1.0]))
    with pytest.raises(ValueError, match="terminal"):
        problem.add_terminal_constraint(tron.control_bounds([-1.0, -1.0], [1.0, 1.0]))
    with pytest.raises(ValueError, match="first_step"):
        problem.add_stage_constraint(tron.state_bounds(-np.ones(4), np.ones(4)), first_step=T)
    assert not problem.has_constraints           # nothing was added by the failed calls
    linear = tron.LinearProblem(A, B, X0, T, Q=Q)
    with pytest.raises(TypeError, match="constraints="):
        linear.add_stage_constraint(tron.state_bounds(-np.ones(4), np.ones(4)))
