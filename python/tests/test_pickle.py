# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""Results, dual weights, linear constraints and symbolic problems pickle, so that they can be
sent to worker processes: an unpickled object equals the original exactly (the result file of
`tron solve --out` is the same text), and an unpickled problem solves to the same bits, also in
a process started from scratch."""
import multiprocessing
import pickle

import numpy as np
import pytest
import sympy as sp

import tron
from tron import symbolic
from conftest import double_integrator


def linear_problem(**kwargs):
    A, B = double_integrator(10)
    return tron.LinearProblem(A, B, np.ones(4), 10, Q=np.eye(4), R=0.1 * np.eye(2), l1_u=[0.5, 0.2],
                              terminal={"Q": 10 * np.eye(4)}, **kwargs)


def same_result(a, b):
    assert a.to_json() == b.to_json()
    assert np.array_equal(a.x, b.x) and np.array_equal(a.u, b.u)
    for name in ("status", "message", "solver", "iterations", "inner_iterations", "line_search_steps",
                 "rejected_steps", "time_s", "setup_time_s", "times", "usable", "brief_report"):
        value_a, value_b = getattr(a, name), getattr(b, name)
        assert (value_a() if callable(value_a) else value_a) == (value_b() if callable(value_b) else value_b), name
    assert a.full_report() == b.full_report()
    np.testing.assert_equal(a.history, b.history)  # NaN == NaN here
    for name in ("objective", "initial_objective", "lower_bound", "gap", "stationarity", "max_violation"):
        np.testing.assert_equal(getattr(a, name), getattr(b, name))


def same_solution(a, b):
    """Two solves of the same problem: the same iterates and numbers (times aside)."""
    assert np.array_equal(a.x, b.x) and np.array_equal(a.u, b.u)
    assert (a.status, a.iterations, a.inner_iterations) == (b.status, b.iterations, b.inner_iterations)
    assert a.objective == b.objective and a.max_violation == b.max_violation
    assert [r["objective"] for r in a.history] == [r["objective"] for r in b.history]


def test_results_and_duals_pickle():
    result = tron.solve(linear_problem())
    assert result.duals is not None and np.isfinite(result.gap)
    copy = pickle.loads(pickle.dumps(result))
    same_result(result, copy)
    assert np.array_equal(copy.duals.flat, result.duals.flat)
    assert copy.duals.horizon == result.duals.horizon and copy.duals.num_terms(0) == 2
    duals = pickle.loads(pickle.dumps(result.duals))
    warm = tron.solve(linear_problem(), duals=result.duals, max_iterations=3)
    warm_copy = tron.solve(linear_problem(), duals=duals, max_iterations=3)
    assert np.array_equal(warm.u, warm_copy.u)
    for solver in ("ilqr", "admm"):
        other = tron.solve(linear_problem(), solver=solver, max_iterations=5)
        assert other.duals is None
        same_result(other, pickle.loads(pickle.dumps(other)))


def test_constrained_results_and_linear_constraints_pickle():
    result = tron.solve(linear_problem(constraints=dict(u_min=[-0.2, -0.2], u_max=[0.2, 0.2])))
    assert result.multipliers is not None
    copy = pickle.loads(pickle.dumps(result))
    same_result(result, copy)
    for t in range(10):
        for a, b in zip(result.multipliers["stage"][t], copy.multipliers["stage"][t]):
            assert np.array_equal(a, b)
    constraint = tron.LinearConstraint([[1.0, 0.0]], [[0.0, 2.0]], [0.5], equality=True)
    again = pickle.loads(pickle.dumps(constraint))
    assert again.equality and again.dim == 1
    x, u = np.array([0.3, 0.1]), np.array([0.2, -0.4])
    assert np.array_equal(again.values(0, x, u), constraint.values(0, x, u))
    bounds = pickle.loads(pickle.dumps(tron.state_bounds([-1.0, -np.inf], [1.0, 2.0])))
    assert bounds.dim == 3


def double_integrator_model():
    p, v, a, goal = sp.symbols("p v a goal")
    return symbolic.Model([p, v], [a], continuous=[v, a], dt=0.1, stage_cost=0.1 * a**2,
                          stage_max_terms=[[0.5 * a, -0.5 * a]], terminal_cost=10 * (p - goal)**2 + v**2,
                          stage_constraints=[symbolic.inequality(v - 0.8, first_step=1)],
                          parameters={"goal": goal}, name="pickle_test")


@pytest.fixture(scope="module")
def problem():
    problem = double_integrator_model().problem(30, [0.0, 0.0], {"goal": 0.5}, u_max=[1.5])
    problem.set_parameters(goal=1.0)
    problem.add_terminal_constraint(tron.state_bounds([-np.inf, -0.01], [np.inf, 0.01]))
    problem.solver_options = {"tron": {"max_iterations": 40}}
    problem.u0 = np.full((30, 1), 0.3)
    return problem


def test_symbolic_problems_pickle(problem):
    copy = pickle.loads(pickle.dumps(problem))
    assert isinstance(copy, symbolic.Problem) and copy.parameters == {"goal": 1.0}
    assert copy.num_constraints == problem.num_constraints == (1, 1)
    assert copy.control_bounds[1][0] == 1.5 and copy.solver_options == problem.solver_options
    assert np.array_equal(copy.u0, problem.u0) and not copy.is_python
    same_solution(tron.solve(problem), tron.solve(copy))


def _solve_in_worker(problem):
    return tron.solve(problem)


def test_a_worker_process_solves_a_pickled_problem(problem):
    """A process started from scratch (spawn): it unpickles the model, loads the compiled
    library from the cache and sends the result back."""
    with multiprocessing.get_context("spawn").Pool(1) as pool:
        remote = pool.apply(_solve_in_worker, (problem,))
    same_solution(remote, tron.solve(problem))
