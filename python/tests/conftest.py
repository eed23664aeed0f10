# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""Shared fixtures of the Python test suite: where the CLI and the sources are (ctest passes
TRON_CLI and TRON_SOURCE_DIR; run by hand, the defaults are the repository's build/)."""
import os
import pathlib

import numpy as np
import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("TRON_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = pathlib.Path(os.environ.get("TRON_CLI", SOURCE_DIR / "build" / "tron"))


@pytest.fixture
def source_dir():
    return SOURCE_DIR


@pytest.fixture
def cli():
    assert CLI.exists(), f"the CLI {CLI} is not built"
    return CLI


def cli_has(subcommand, option):
    """True when `tron SUBCOMMAND --help` lists OPTION (parts of the CLI land separately)."""
    import subprocess
    if not CLI.exists():
        return False
    run = subprocess.run([str(CLI), subcommand, "--help"], capture_output=True, text=True)
    return option in run.stdout


def cli_solve(cli, problem_path, out_dir, *options):
    """`tron solve PROBLEM --out OUT --quiet [options]`: the parsed result file (the run must
    succeed)."""
    import json
    import subprocess
    out = pathlib.Path(out_dir) / "result.json"
    run = subprocess.run([str(cli), "solve", str(problem_path), "--out", str(out), "--quiet", *options],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return json.loads(out.read_text())


def has_experiment(name):
    import tron
    return hasattr(tron.experiments, name)


def double_integrator(horizon=20, dt=0.1):
    """A, B of a 2-d double integrator (n = 4, m = 2), exactly discretised."""
    A = np.eye(4)
    A[0, 2] = A[1, 3] = dt
    B = np.zeros((4, 2))
    B[0, 0] = B[1, 1] = 0.5 * dt * dt
    B[2, 0] = B[3, 1] = dt
    return A, B


def condensed(A, B, x0, T):
    """x = Phi x0 + Gamma u (x stacked x_1..x_T, u stacked u_0..u_{T-1})."""
    n, m = B.shape
    Phi = np.zeros((T * n, n))
    Gamma = np.zeros((T * n, T * m))
    power = np.eye(n)
    for t in range(T):
        power = A @ power
        Phi[t * n:(t + 1) * n] = power
        for s in range(t + 1):
            Gamma[t * n:(t + 1) * n, s * m:(s + 1) * m] = np.linalg.matrix_power(A, t - s) @ B
    return Phi @ x0, Gamma


def condensed_quadratic(A, B, x0, Q, R, QT, T):
    """J(u) = sum_{t<T} x_t'Q x_t + u_t'R u_t + x_T'QT x_T (no factor 1/2) on the stacked
    controls u = (u_0, ..., u_{T-1}) (x_0 = x0 is fixed: its stage term is a constant): the
    value and gradient functions, the Hessian and the condensed map x = c + Gamma u."""
    n, _ = B.shape
    c, Gamma = condensed(A, B, x0, T)
    W = np.kron(np.eye(T), Q)
    W[-n:, -n:] = QT
    Rb = np.kron(np.eye(T), R)
    const = x0 @ Q @ x0

    def value(u):
        x = c + Gamma @ u
        return x @ W @ x + u @ Rb @ u + const

    def grad(u):
        return 2.0 * Gamma.T @ (W @ (c + Gamma @ u)) + 2.0 * Rb @ u

    return value, grad, 2.0 * (Gamma.T @ W @ Gamma + Rb), c, Gamma


def accelerated_proximal_gradient(grad, H, prox, iterations=20000):
    """min of a smooth convex quadratic (gradient `grad`, Hessian H) plus a simple term by FISTA
    from u = 0: prox(v, step) is the proximal map of the simple term (soft thresholding for L1,
    clipping for a box)."""
    L = np.linalg.eigvalsh(H).max()
    u = np.zeros(H.shape[0])
    y, t = u.copy(), 1.0
    for _ in range(iterations):
        u_next = prox(y - grad(y) / L, 1.0 / L)
        t_next = 0.5 * (1.0 + np.sqrt(1.0 + 4.0 * t * t))
        y = u_next + (t - 1.0) / t_next * (u_next - u)
        u, t = u_next, t_next
    return u
