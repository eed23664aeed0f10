# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""Bad input and failing callbacks are Python exceptions (never a crash), naming what was wrong,
and a failed solve leaves everything usable."""
import traceback

import numpy as np
import pytest

import tron
from conftest import double_integrator


def small_problem(**kwargs):
    A, B = double_integrator(5)
    return tron.LinearProblem(A, B, np.ones(4), 5, Q=np.eye(4), R=np.eye(2), **kwargs)


def python_problem(step, horizon=5):
    dynamics = tron.Dynamics(step, state_dim=2, control_dim=1)
    stage = tron.Cost(smooth=tron.SmoothCost(lambda t, x, u: float(x @ x + u @ u)))
    return tron.Problem(horizon, [1.0, 0.0], dynamics, stage)


def linear_step(t, x, u):
    return np.array([x[0] + 0.1 * x[1], x[1] + 0.1 * u[0]])


@pytest.mark.parametrize("kwargs, name", [
    (dict(Q=np.eye(3)), "stage.Q"),
    (dict(R=np.eye(2)[:1]), "stage.R"),
    (dict(l1_u=[1.0, 2.0, 3.0]), "stage.l1_u"),
    (dict(l1_u=[1.0, -2.0]), "stage.l1_u"),
    (dict(x_ref=np.zeros((4, 1))), "stage.x_ref"),
    (dict(terminal={"Q": np.eye(5)}), "terminal.Q"),
    (dict(terminal={"bogus": 1}), "terminal.bogus"),
    (dict(max_terms=[[{"ax": [1, 0, 0, 0]}]]), "stage.max_terms[0]"),
    (dict(max_terms=[[{"ax": [1, 0, 0]}, {"b": 1.0}]]), "stage.max_terms[0][0].ax"),
    (dict(max_terms=[[{"ax": [1, 0, 0, 0], "c": 2}, {"b": 1.0}]]), "stage.max_terms[0][0].c"),
    (dict(terminal={"max_terms": [[{"au": [1, 0]}, {"b": 1.0}]]}), "terminal.max_terms[0][0].au"),
])
def test_bad_linear_problems_name_the_field(kwargs, name):
    A, B = double_integrator(5)
    kwargs.setdefault("Q", np.eye(4))
    with pytest.raises(ValueError) as error:
        tron.LinearProblem(A, B, np.ones(4), 5, **kwargs)
    assert name in str(error.value)


def test_wrong_shapes_dtypes_and_nans_raise_value_error():
    A, B = double_integrator(5)
    with pytest.raises(ValueError, match="x0"):
        tron.LinearProblem(A, B, np.ones((4, 1)), 5)
    with pytest.raises(ValueError, match="stage.Q"):
        tron.LinearProblem(A, B, np.ones(4), 5, Q=np.eye(4) * (1 + 1j))
    with pytest.raises(ValueError, match="A"):
        tron.LinearProblem(A.astype(str), B, np.ones(4), 5)
    with pytest.raises(ValueError, match="stage.Q"):
        tron.LinearProblem(A, B, np.ones(4), 5, Q=np.full((4, 4), np.nan))
    bad = np.ones(4)
    bad[2] = np.nan
    with pytest.raises(ValueError, match="x0"):
        tron.LinearProblem(A, B, bad, 5)
    with pytest.raises(ValueError, match="x0"):
        tron.Problem(5, [np.inf, 0.0], tron.Dynamics(linear_step, 2, 1))
    with pytest.raises(ValueError, match="x0"):
        tron.Problem(5, [0.0, 0.0, 0.0], tron.Dynamics(linear_step, 2, 1))
    problem = small_problem()
    with pytest.raises(ValueError, match="u0"):
        tron.solve(problem, u0=np.zeros((4, 2)))
    with pytest.raises(ValueError, match="u0"):
        tron.solve(problem, u0=np.full((5, 2), np.nan))
    with pytest.raises(ValueError, match="u"):
        problem.objective(np.zeros((5, 3)))


def test_options_unknown_keywords_and_bad_values():
    problem = small_problem()
    with pytest.raises(TypeError, match="max_iteration"):
        tron.solve(problem, max_iteration=3)
    with pytest.raises(TypeError, match="schedule"):
        tron.solve(problem, solver="ilqr", schedule={"eta_initial": 0.1})
    with pytest.raises(TypeError, match="max_iterations"):
        tron.solve(problem, max_iterations="ten")
    with pytest.raises(TypeError, match="max_iterations"):
        tron.solve(problem, max_iterations=2.5)
    with pytest.raises(TypeError, match="regularization_typo"):
        tron.solve(problem, inner={"regularization_typo": 1.0})
    with pytest.raises(ValueError, match="eta_decrease"):
        tron.solve(problem, schedule={"eta_decrease": 1.5})
    with pytest.raises(ValueError, match="solver"):
        tron.solve(problem, solver="newton")
    # Valid options are applied: one outer iteration only.
    assert tron.solve(problem, max_iterations=1).iterations == 1
    assert set(tron.default_options("tron")) >= {"max_iterations", "schedule", "inner", "gap_tolerance"}
    assert tron.default_options("ilqr")["max_iterations"] == 200
    # The boolean iLQR options, also as TRON's inner options.
    ilqr_defaults = tron.default_options("ilqr")
    assert ilqr_defaults["interpolate_backtracking"] is False
    assert ilqr_defaults["second_order_dynamics"] is False
    assert tron.default_options("tron")["inner"]["interpolate_backtracking"] is False
    plain = tron.solve(problem, solver="ilqr", max_iterations=5)
    interpolated = tron.solve(problem, solver="ilqr", max_iterations=5, interpolate_backtracking=True)
    assert interpolated.objective <= interpolated.initial_objective
    assert interpolated.objective == pytest.approx(plain.objective, rel=1e-9)
    with pytest.raises(TypeError, match="interpolate_backtracking"):
        tron.solve(problem, solver="ilqr", interpolate_backtracking="yes")
    # DDP on linear dynamics is Gauss-Newton (no curvature to add); Python dynamics without
    # second derivatives refuse it, with the field named.
    ddp = tron.solve(problem, solver="ilqr", max_iterations=5, second_order_dynamics=True)
    assert ddp.objective == pytest.approx(plain.objective, rel=1e-12)
    with pytest.raises(ValueError, match="second_order_dynamics"):
        tron.solve(python_problem(linear_step), solver="ilqr", second_order_dynamics=True)


class Boom(RuntimeError):
    pass


def exploding_step(t, x, u):
    if t == 3:
        raise Boom("dynamics failed at t = 3")
    return linear_step(t, x, u)


@pytest.mark.parametrize("solver", ["tron", "ilqr"])
def test_exception_in_dynamics_reaches_the_caller_with_its_traceback(solver):
    problem = python_problem(exploding_step)
    with pytest.raises(Boom, match="t = 3") as error:
        tron.solve(problem, solver=solver)
    frames = "".join(traceback.format_exception(error.type, error.value, error.tb))
    assert "exploding_step" in frames
    # Nothing is left broken: a good problem solves afterwards, in the same thread.
    assert tron.solve(python_problem(linear_step), solver=solver).status in ("converged", "max_iterations")


def test_exception_in_cost_jacobian_and_max_term_callbacks():
    dynamics = tron.Dynamics(linear_step, 2, 1, jacobian=lambda t, x, u: 1 / 0)
    problem = tron.Problem(4, [1.0, 0.0], dynamics,
                           tron.Cost(smooth=tron.SmoothCost(lambda t, x, u: float(u @ u))))
    with pytest.raises(ZeroDivisionError):
        tron.solve(problem)

    def bad_values(t, x, u):
        raise KeyError("piece")
    term = tron.MaxTerm(bad_values, num_pieces=2)
    problem = tron.Problem(4, [1.0, 0.0], tron.Dynamics(linear_step, 2, 1),
                           tron.Cost(max_terms=[term]))
    with pytest.raises(KeyError, match="piece"):
        tron.solve(problem)
    with pytest.raises(KeyError):
        problem.objective(np.zeros((4, 1)))


def test_callbacks_returning_wrong_shapes_raise_value_error():
    problem = python_problem(lambda t, x, u: np.zeros(3))
    with pytest.raises(ValueError, match="Dynamics.step"):
        tron.solve(problem)
    term = tron.MaxTerm(lambda t, x, u: np.zeros(3), num_pieces=2)
    problem = tron.Problem(4, [1.0, 0.0], tron.Dynamics(linear_step, 2, 1), tron.Cost(max_terms=[term]))
    with pytest.raises(ValueError, match="MaxTerm.values"):
        tron.solve(problem)
    with pytest.raises(TypeError):
        tron.Dynamics("not callable", 2, 1)
    with pytest.raises(ValueError, match="num_pieces"):
        tron.MaxTerm(lambda t, x, u: np.zeros(1), num_pieces=1)


def test_exceptions_in_the_iteration_callback_and_the_log():
    problem = small_problem(l1_u=[0.1, 0.1])

    def callback(record):
        if record["iter"] == 2:
            raise Boom("stop here")
    with pytest.raises(Boom, match="stop here"):
        tron.solve(problem, callback=callback)

    class BrokenLog:
        def write(self, text):
            raise OSError("disk full")
    with pytest.raises(OSError, match="disk full"):
        tron.solve(problem, log=BrokenLog())
    # A callback returning False stops the solve cleanly.
    result = tron.solve(problem, callback=lambda record: record["iter"] < 1)
    assert result.status == "user_stop" and result.iterations == 1
