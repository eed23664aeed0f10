# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""The cart-pole written in SymPy and compiled by tron.symbolic against the same cart-pole as a
C++ autodiff functor (tron._testing.cartpole_problem: ocp::Discretization + AutoDiffDynamics,
QuadraticCost, abs_control): the same iterates and the same number of zero controls. The
balancing task (from 0.5 rad off upright) converges, so the rounding differences of the two
derivative codes do not grow into different paths."""
import numpy as np
import pytest

import tron
from tron import _tron
from symbolic_models import CONSTANTS, GOAL, cartpole_model, cartpole_parameters

T = 50
X0 = np.array([0.0, np.pi - 0.5, 0.0, 0.0])
Q, R, W = 10.0, 0.01, 0.5


@pytest.fixture(scope="module")
def problems():
    symbolic = cartpole_model("rk4").problem(T, X0, cartpole_parameters(Q, R, W))
    cpp = _tron._testing.cartpole_problem(T, 0.05, "rk4", CONSTANTS, X0, GOAL, [Q] * 4, R, W)
    assert not symbolic.is_python  # a compiled model: no Python calls, the GIL is released
    return symbolic, cpp


def test_same_iterates_as_cpp_autodiff(problems):
    """Every TRON iterate (outer iteration k = 1, 2, ... to convergence) of the two problems:
    the same counts and status; the same controls to 1e-9 at the start and at convergence. In
    between, where eta is small and the inner solves stop early, the solve amplifies the
    last-bit differences of the two derivative codes (about 1e-16) to at most a few 1e-8, and
    they shrink again as the duals settle: there the bound is 1e-6."""
    symbolic, cpp = problems
    final = tron.solve(cpp)
    assert final.status == "converged", final.message
    for k in range(1, final.iterations + 1):
        a = tron.solve(symbolic, max_iterations=k)
        b = tron.solve(cpp, max_iterations=k)
        assert a.iterations == b.iterations and a.inner_iterations == b.inner_iterations, k
        assert a.status == b.status
        difference = np.max(np.abs(a.u - b.u))
        assert difference <= (1e-9 if k < 8 or k == final.iterations else 1e-6), (k, difference)
    assert np.max(np.abs(a.u - final.u)) <= 1e-9
    assert abs(a.objective - b.objective) <= 1e-12 * abs(b.objective)
    zeros_a = int(np.sum(np.abs(a.u) < 1e-8))
    zeros_b = int(np.sum(np.abs(b.u) < 1e-8))
    assert zeros_a == zeros_b >= T // 2  # the L1 term makes most forces exactly zero


def test_same_ilqr_iterates(problems):
    """iLQR (the non-smooth baseline) for 30 iterations: the controls agree to 1e-9."""
    symbolic, cpp = problems
    for k in (1, 10, 30):
        a = tron.solve(symbolic, solver="ilqr", max_iterations=k)
        b = tron.solve(cpp, solver="ilqr", max_iterations=k)
        assert a.inner_iterations == b.inner_iterations and np.max(np.abs(a.u - b.u)) <= 1e-9


def test_ddp_reaches_the_same_optimum(problems):
    """TRON with DDP inside (the generated second derivatives of the dynamics) ends at the
    optimum TRON with Gauss-Newton reaches on the C++ problem (whose autodiff dynamics give no
    second derivatives: DDP is refused there)."""
    symbolic, cpp = problems
    ddp = tron.solve(symbolic, inner={"second_order_dynamics": True})
    gauss_newton = tron.solve(cpp)
    assert ddp.status == "converged" and gauss_newton.status == "converged"
    assert abs(ddp.objective - gauss_newton.objective) <= 1e-8 * abs(gauss_newton.objective)
    assert np.max(np.abs(ddp.u - gauss_newton.u)) <= 1e-6
    with pytest.raises(ValueError, match="second"):
        tron.solve(cpp, inner={"second_order_dynamics": True})


def test_symbolic_solves_release_the_gil(problems):
    """No Python runs in a compiled model: the solving thread never holds the GIL (the probe of
    tron._testing.gil_counts, in the solvers' iteration callback)."""
    symbolic, _ = problems
    _tron._testing.gil_counts(reset=True)
    tron.solve(symbolic, max_iterations=5)
    held, released = _tron._testing.gil_counts()
    assert held == 0 and released >= 5
