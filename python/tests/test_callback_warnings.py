# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""Python callbacks evaluated at trial points that overflow (line searches try long steps):
NumPy's floating-point warnings are silenced for the duration of each model call (np.errstate
semantics, restored after), the callback's inf / NaN makes the solver reject the trial, and the
solve goes on; nothing floods stderr, and the caller's NumPy settings are left as they were."""
import warnings

import numpy as np

import tron


def exploding_problem(overflows):
    """x' = x + 0.1 sinh(100 u), cost (x - 1000)^2 + 1e-3 u^2: from u = 0 the first trial
    steps (u near 10) overflow sinh and the square; `overflows` counts the calls that did."""
    def step(t, x, u):
        out = np.array([x[0] + 0.1 * np.sinh(100.0 * u[0])])
        overflows.append(not np.all(np.isfinite(out)))
        return out
    cost = tron.SmoothCost(lambda t, x, u: float((x[0] - 1000.0) ** 2 + 1e-3 * u @ u))
    return tron.Problem(10, [0.0], tron.Dynamics(step, 1, 1), tron.Cost(smooth=cost))


def test_overflowing_trials_raise_no_warnings_and_are_rejected():
    overflows = []
    problem = exploding_problem(overflows)
    before = np.geterr()
    np.seterr(over="raise")  # a caller's own setting, restored after every model call
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # any NumPy warning would raise here
            result = tron.solve(problem, solver="ilqr", max_iterations=30)
        assert np.geterr()["over"] == "raise"
    finally:
        np.seterr(**before)
    assert any(overflows)  # trials did overflow ...
    assert result.usable and np.isfinite(result.objective)  # ... and were rejected
    assert result.objective < 0.5 * problem.objective(np.zeros((10, 1)))
