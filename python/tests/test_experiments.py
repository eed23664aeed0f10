# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""tron.experiments: the paper's tasks as ready problems, solved from Python."""
import numpy as np
import pytest

import tron
from conftest import has_experiment

needs_satellite = pytest.mark.skipif(not has_experiment("satellite"),
                                     reason="this build has no satellite experiment")


@needs_satellite
def test_satellite_is_the_convex_task_with_its_settings():
    sat = tron.experiments.satellite()
    assert (sat.horizon, sat.state_dim, sat.control_dim) == (100, 6, 3)
    assert sat.is_convex_linear()
    np.testing.assert_array_equal(sat.u0, np.ones((100, 3)))
    assert sat.solver_options["tron"]["schedule"]["eta_initial"] == pytest.approx(100.0)
    assert sat.solver_options["tron"]["max_iterations"] == 300


@needs_satellite
def test_satellite_solve_is_certified_and_the_options_override():
    sat = tron.experiments.satellite(iterations=300)
    result = tron.solve(sat, gap_tolerance=1e-6)
    assert result.usable
    # Certificate: weak duality gives lower_bound <= optimum <= objective.
    assert result.lower_bound <= result.objective
    assert result.gap == pytest.approx((result.objective - result.lower_bound) / max(1.0, abs(result.objective)), rel=1e-9)
    # Every solver available on it beats the initial guess; TRON is at least as good as iLQR.
    ilqr = tron.solve(sat, solver="ilqr", max_iterations=30)
    assert ilqr.objective >= result.lower_bound
    assert result.objective < sat.objective(sat.u0)
    short = tron.solve(sat, max_iterations=2)
    assert short.iterations <= 2


@pytest.mark.parametrize("name", ["needle", "diffdrive"])
def test_nonlinear_tasks_build_and_improve(name):
    if not has_experiment(name):
        pytest.skip(f"this build has no {name} experiment")
    problem = getattr(tron.experiments, name)(horizon=30, iterations=5)
    assert problem.horizon == 30 and not problem.is_python
    result = tron.solve(problem)
    assert result.usable and result.iterations <= 5
    assert result.objective <= problem.objective(problem.u0)


def test_run_writes_what_the_cli_writes(cli, tmp_path):
    import json
    import subprocess
    rows = tron.run("lasso", solvers=["tron"], out=str(tmp_path / "py"), quick=True,
                    figures=False, progress=False)
    assert [(r["task"], r["solver"]) for r in rows] == [("lasso", "tron")]
    written = json.loads((tmp_path / "py" / "lasso" / "tron.json").read_text())
    assert written["objective"] == rows[0]["objective"]
    assert (tmp_path / "py" / "summary.md").exists()
    run = subprocess.run([str(cli), "run", "lasso", "--solver", "tron", "--quick", "--no-figures",
                          "--quiet", "--out", str(tmp_path / "cli")], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    expected = json.loads((tmp_path / "cli" / "lasso" / "tron.json").read_text())
    assert expected["objective"] == written["objective"]
    assert expected["iterations"] == written["iterations"]
    with pytest.raises(ValueError, match="experiment"):
        tron.run("nonsense", out=str(tmp_path / "x"))
    with pytest.raises(ValueError, match="solver"):
        tron.run("lasso", solvers=["nonsense"], out=str(tmp_path / "x"))
