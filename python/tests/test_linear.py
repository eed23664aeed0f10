# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""tron.LinearProblem: the JSON format from Python, against the CLI and against independent
solutions (a linear solve for quadratic problems, FISTA for L1 ones)."""
import json
import subprocess

import numpy as np
import pytest

import tron
from conftest import (accelerated_proximal_gradient, cli_has, cli_solve, condensed_quadratic,
                      double_integrator)

needs_cli_solve = pytest.mark.skipif(not cli_has("solve", "--out"),
                                     reason="this build's `tron solve` does not read problem files yet")

T = 20


def l1_problem(**extra):
    A, B = double_integrator(T)
    return tron.LinearProblem(
        A, B, x0=[1.0, -0.5, 0.2, 0.1], horizon=T,
        Q=np.eye(4), R=0.1 * np.eye(2), l1_u=[0.5, 0.3],
        terminal=dict(Q=10.0 * np.eye(4)), **extra)


def condensed_objective(A, B, x0, Q, R, QT, l1_u):
    """J(u) and the pieces FISTA needs, for the stage cost x'Qx + u'Ru + l1_u'|u| and the
    terminal x'QT x (x_0 fixed: its stage term is a constant)."""
    smooth, grad, H, _, _ = condensed_quadratic(A, B, x0, Q, R, QT, T)
    return smooth, grad, H, np.tile(l1_u, T)


def fista(smooth, grad, H, w, iterations=20000):
    def soft_threshold(v, step):
        return np.sign(v) * np.maximum(np.abs(v) - w * step, 0.0)

    u = accelerated_proximal_gradient(grad, H, soft_threshold, iterations)
    return u, smooth(u) + w @ np.abs(u)


def test_quadratic_problem_matches_the_linear_solve():
    A, B = double_integrator(T)
    x0 = np.array([1.0, -0.5, 0.2, 0.1])
    problem = tron.LinearProblem(A, B, x0, T, Q=np.eye(4), R=0.1 * np.eye(2),
                                 terminal={"Q": 10.0 * np.eye(4)})
    smooth, grad, H, _ = condensed_objective(A, B, x0, np.eye(4), 0.1 * np.eye(2),
                                             10.0 * np.eye(4), np.zeros(2))
    u_star = np.linalg.solve(H, -grad(np.zeros(H.shape[0])))
    best = smooth(u_star)
    result = tron.solve(problem)
    assert result.status == "converged", result.message
    assert result.x.shape == (T + 1, 4) and result.u.shape == (T, 2)
    assert abs(result.objective - best) <= 1e-9 * max(1.0, abs(best))
    # The objective is the true one of the returned trajectory.
    assert result.objective == pytest.approx(problem.objective(result.u), rel=1e-12)
    np.testing.assert_allclose(result.x, problem.rollout(result.u), rtol=0, atol=1e-12)


def test_l1_problem_reaches_the_fista_optimum_and_certifies_it():
    problem = l1_problem()
    A, B = double_integrator(T)
    smooth, grad, H, w = condensed_objective(A, B, np.array([1.0, -0.5, 0.2, 0.1]), np.eye(4),
                                             0.1 * np.eye(2), 10.0 * np.eye(4), np.array([0.5, 0.3]))
    _, best = fista(smooth, grad, H, w)
    result = tron.solve(problem)
    assert result.status == "converged", result.message
    assert abs(result.objective - best) <= 1e-6 * max(1.0, abs(best))
    assert np.isfinite(result.lower_bound) and result.lower_bound <= best + 1e-9 * abs(best)
    assert 0.0 <= result.gap <= 1e-6
    assert result.history[0]["iter"] == 0 and len(result.history) == result.iterations + 1
    assert result.duals is not None and result.duals.horizon == T
    theta = result.duals.theta(0, 0)
    assert theta.shape == (2,) and abs(theta.sum() - 1.0) < 1e-12


def test_json_round_trip_gives_the_same_problem():
    problem = l1_problem(max_terms=[[{"ax": [1, 0, 0, 0], "b": -1.0}, {"au": [0, 1]}]])
    again = tron.LinearProblem.from_json(problem.to_json())
    assert again.to_json() == problem.to_json()
    u = np.random.default_rng(1).normal(size=(T, 2))
    assert again.objective(u) == problem.objective(u)
    np.testing.assert_array_equal(again.stage["R"], 0.1 * np.eye(2))


@needs_cli_solve
def test_python_and_cli_results_are_identical(cli, tmp_path):
    problem = l1_problem(max_terms=[[{"ax": [0, 0, 1, 0], "b": -0.5}, {"b": 0.0}]])
    path = tmp_path / "problem.json"
    path.write_text(problem.to_json())
    expected = cli_solve(cli, path, tmp_path)
    from_file = tron.LinearProblem.from_json(path)
    result = tron.solve(from_file)
    assert result.status == expected["status"]
    assert result.objective == expected["objective"]
    assert result.iterations == expected["iterations"]
    assert result.inner_iterations == expected["inner_iterations"]
    np.testing.assert_array_equal(result.x, np.array(expected["x"]))
    np.testing.assert_array_equal(result.u, np.array(expected["u"]))
    assert [h["objective"] for h in result.history] == [h["objective"] for h in expected["history"]]
    if "lower_bound" in expected:
        assert result.lower_bound == expected["lower_bound"]
    # The Python result writes the CLI's file format.
    mine = json.loads(result.to_json())
    for key in ("status", "objective", "iterations", "x", "u", "solver"):
        assert mine[key] == expected[key]
    # Same problem built from keyword arguments: same numbers.
    assert tron.solve(problem).objective == result.objective


@needs_cli_solve
def test_cli_and_python_reject_bad_problems_with_the_same_message(cli, tmp_path):
    A, B = double_integrator(T)
    with pytest.raises(ValueError) as python_error:
        tron.LinearProblem(A, B, np.zeros(4), T, Q=np.eye(3))
    text = json.dumps({"horizon": T, "x0": [0, 0, 0, 0], "A": A.tolist(), "B": B.tolist(),
                       "stage": {"Q": np.eye(3).tolist()}})
    path = tmp_path / "bad.json"
    path.write_text(text)
    run = subprocess.run([str(cli), "solve", str(path), "--quiet"], capture_output=True, text=True)
    assert run.returncode == 2
    assert "stage.Q" in str(python_error.value)
    assert str(python_error.value) in run.stderr
    with pytest.raises(ValueError, match="stage.Q"):
        tron.LinearProblem.from_json(text)


def test_result_reports_describe_the_result():
    problem = l1_problem()
    result = tron.solve(problem)
    brief = result.brief_report()
    assert "\n" not in brief.strip()
    assert brief.startswith("tron: " + result.status)
    assert f"{result.iterations} iterations ({result.inner_iterations} inner)" in brief
    assert f"{result.objective:.10e}" in brief and f"{result.initial_objective:.10e}" in brief
    assert repr(result) == f"<tron.Result {brief}>"
    full = result.full_report()
    assert full.startswith("tron report\n")
    assert f"T = {problem.horizon}, n = {problem.state_dim}, m = {problem.control_dim}" in full
    assert f"final {result.objective:.12e}" in full
    assert f"lower bound {result.lower_bound:.12e}" in full
    assert f"{result.iterations} outer, {result.inner_iterations} inner iterations" in full
    assert result.message in full
    # Other solvers report under their own name.
    assert tron.solve(problem, solver="ilqr").brief_report().startswith("ilqr: ")
