# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""Solves of problems without Python parts release the GIL (a probe in the solvers' iteration
callback says so, and solves in parallel threads give the serial results); Ctrl-C during a
solve or a run raises KeyboardInterrupt at the end of the current iteration."""
import json
import signal
import threading
import time

import numpy as np
import pytest

import tron
from conftest import double_integrator
from tron import _tron


def test_solves_in_parallel_threads_give_the_serial_results():
    A, B = double_integrator(30)
    problem = tron.LinearProblem(A, B, [1.0, -1.0, 0.5, 0.0], 30, Q=np.eye(4), R=0.1 * np.eye(2),
                                 l1_u=[0.2, 0.2])
    serial = tron.solve(problem).objective
    results = [None] * 4

    def work(k):
        results[k] = tron.solve(problem).objective

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == [serial] * 4


def python_dynamics_problem(horizon=10):
    """A problem whose dynamics call back into Python (so its solves keep the GIL)."""
    A, B = double_integrator(horizon)
    A, B = np.asarray(A), np.asarray(B)
    dynamics = tron.Dynamics(lambda t, x, u: A @ x + B @ u, state_dim=4, control_dim=2,
                             jacobian=lambda t, x, u: (A, B))
    return tron.Problem(horizon, [1.0, -1.0, 0.5, 0.0], dynamics,
                        tron.Cost(smooth=tron.QuadraticCost(np.eye(4), 0.1 * np.eye(2)),
                                  max_terms=tron.l1_controls([0.2, 0.2])),
                        tron.Cost(smooth=tron.QuadraticCost(np.eye(4))))


@pytest.mark.parametrize("solver", ["tron", "ilqr", "admm"])
def test_the_gil_is_released_during_solves_without_python_parts(solver):
    # The probe counts, in the solver's own iteration callback, whether the thread held the GIL:
    # a fact of the solve, not of thread scheduling.
    A, B = double_integrator(30)
    problem = tron.LinearProblem(A, B, [1.0, -1.0, 0.5, 0.0], 30, Q=np.eye(4), R=0.1 * np.eye(2),
                                 l1_u=[0.2, 0.2])
    _tron._testing.gil_counts(reset=True)
    result = tron.solve(problem, solver=solver)
    held, released = _tron._testing.gil_counts()
    assert released >= 1 and held == 0


@pytest.mark.parametrize("solver", ["tron", "ilqr", "admm"])
def test_the_gil_is_kept_during_solves_of_problems_with_python_parts(solver):
    problem = python_dynamics_problem()
    assert problem.is_python
    _tron._testing.gil_counts(reset=True)
    result = tron.solve(problem, solver=solver)
    held, released = _tron._testing.gil_counts()
    assert held >= 1 and released == 0


def endless_problem():
    """A 4000-step problem with every stopping rule off: its solve runs until interrupted (or
    until the 120 s time limit, which fails the tests below)."""
    A, B = double_integrator(4000, dt=0.01)
    return tron.LinearProblem(A, B, [1.0, -1.0, 0.5, 0.0], 4000, Q=np.eye(4),
                              R=0.01 * np.eye(2), l1_u=[0.3, 0.3], terminal={"Q": 100 * np.eye(4)})


ENDLESS = dict(max_iterations=100000, stationarity_tolerance=0.0, gap_tolerance=0.0,
               schedule={"eta_min": 1e-300}, time_limit_s=120.0)


def interrupt_main_soon(delay_s, seen):
    """SIGINT to this process from a timer thread, as Ctrl-C would send it; then appends the
    probe's count of iterations without the GIL to `seen` (at least the count at the signal)."""
    def fire():
        signal.pthread_kill(threading.main_thread().ident, signal.SIGINT)
        seen.append(_tron._testing.gil_counts(reset=False)[1])

    timer = threading.Timer(delay_s, fire)
    timer.start()
    return timer


main_thread_only = pytest.mark.skipif(threading.current_thread() is not threading.main_thread(),
                                      reason="signals reach the main thread only")


@main_thread_only
def test_ctrl_c_during_a_solve_without_the_gil_raises_keyboard_interrupt():
    problem = endless_problem()
    seen = []
    _tron._testing.gil_counts(reset=True)
    timer = interrupt_main_soon(0.3, seen)
    try:
        with pytest.raises(KeyboardInterrupt):
            tron.solve(problem, **ENDLESS)
    finally:
        timer.join()
    held, released = _tron._testing.gil_counts()
    # It was solving without the GIL, and stopped at the end of the iteration the signal came
    # in: at most one more iteration callback after the count taken just after the signal (a
    # solve that ignored it would go on to its time limit, raising only then).
    assert held == 0 and released >= 1
    assert released <= seen[0] + 1


@main_thread_only
def test_ctrl_c_during_tron_run_raises_keyboard_interrupt_and_starts_nothing_more(tmp_path):
    # The lasso takes milliseconds, the diff drive's TRON seconds (a hundred outer iterations):
    # SIGINT goes as soon as the lasso's result is written: the diff drive is then either not
    # started yet (it must not start) or solving (it must stop at the end of its iteration);
    # the needle and satellite runs after it must not start.
    lasso = tmp_path / "lasso" / "tron.json"

    def interrupt_after_lasso():
        for _ in range(60000):
            if lasso.exists():
                break
            time.sleep(0.001)
        signal.pthread_kill(threading.main_thread().ident, signal.SIGINT)

    trigger = threading.Thread(target=interrupt_after_lasso)
    trigger.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            tron.run("all", solvers=["tron"], out=str(tmp_path), figures=False, progress=False)
    finally:
        trigger.join()
    assert not (tmp_path / "needle" / "tron.json").exists()
    assert not (tmp_path / "satellite" / "tron.json").exists()
    assert json.loads(lasso.read_text())["status"] == "max_iterations"
    diffdrive = tmp_path / "diffdrive" / "tron.json"
    if diffdrive.exists():
        interrupted = json.loads(diffdrive.read_text())
        assert interrupted["status"] == "interrupted"
        # Stopped at the end of the iteration the signal came in (row 0 = the initial guess).
        budget = tron.experiments.diffdrive().solver_options["tron"]["max_iterations"]
        assert interrupted["iterations"] < budget
