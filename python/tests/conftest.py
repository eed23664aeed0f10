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
