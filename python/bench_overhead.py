#!/usr/bin/env -S /usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""Overhead of calling a solve from Python against the C++ solve time, on the satellite task.

For each repetition: wall time of tron.solve(problem) in Python (options from keywords, solver
construction, the C++ solve, conversion of the result to NumPy) against the C++ times the
result reports (setup_time_s for the constructor, time_s for solve()). The overhead is
  (python_wall - setup_time_s - time_s) / time_s,
the share of the C++ solve time the Python layer adds. Prints a Markdown table row per solver
(median of the repetitions). Usage: PYTHONPATH=build/python bench_overhead.py [--repeat N]
"""
import argparse
import os
import statistics
import sys
import time

import numpy as np

# This script's directory holds the package's sources (python/tron/) without the extension:
# import the built package from PYTHONPATH instead.
_here = os.path.dirname(os.path.abspath(__file__))
sys.path = [p for p in sys.path if os.path.abspath(p or ".") != _here]

import tron


def satellite_linear_problem():
    """The satellite task (EXPERIMENTS.md section 4) in the linear format: RK4 matrices of the
    Clohessy-Wiltshire model, 1/2 u'u + 100 |u|_1 (R = 0.5 I: the format has no 1/2) and
    1/2 x_T'(100 I) x_T; used when this build has no tron.experiments.satellite()."""
    n = np.sqrt(3.99e14 / 7.231e6 ** 3)
    mass = 4.6
    Ac = np.zeros((6, 6))
    Ac[0:3, 3:6] = np.eye(3)
    Ac[3, 4] = 2 * n
    Ac[4, 3], Ac[4, 1] = -2 * n, 3 * n * n
    Ac[5, 2] = -n * n
    Bc = np.zeros((6, 3))
    Bc[3:6, :] = np.eye(3) / mass
    h = 6000.0 / 99.0
    M = h * Ac
    A = np.eye(6) + M + M @ M / 2 + M @ M @ M / 6 + M @ M @ M @ M / 24
    B = h * (np.eye(6) + M / 2 + M @ M / 6 + M @ M @ M / 24) @ Bc
    x0 = [-0.9784410296423234, -0.20647857489084415, -0.004444054850698648,
          -0.960228995455973, 0.2781013279142361, -0.02489834729357783]
    problem = tron.LinearProblem(A, B, x0, 100, R=0.5 * np.eye(3), l1_u=[100.0] * 3,
                                 terminal={"Q": 50.0 * np.eye(6)}, u0=np.ones((100, 3)))
    problem.solver_options = {"tron": {"schedule": {"eta_initial": 0.1, "eta_min": 0.1}, "max_iterations": 300,
                                       "initial_theta": [0.5, 0.5]},
                              "ilqr": {"max_iterations": 300}}
    return problem


def measure(problem, solver, repeat, **options):
    rows = []
    tron.solve(problem, solver=solver, **options)  # warm-up (page faults, caches)
    for _ in range(repeat):
        start = time.perf_counter()
        result = tron.solve(problem, solver=solver, **options)
        wall = time.perf_counter() - start
        rows.append((wall, result.setup_time_s, result.time_s, result.objective, result.iterations))
    wall = statistics.median(r[0] for r in rows)
    setup = statistics.median(r[1] for r in rows)
    solve = statistics.median(r[2] for r in rows)
    overhead = statistics.median((r[0] - r[1] - r[2]) / r[2] for r in rows)
    return dict(solver=solver, wall=wall, setup=setup, solve=solve, overhead=overhead,
                objective=rows[-1][3], iterations=rows[-1][4])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    if hasattr(tron.experiments, "satellite"):
        problem, source = tron.experiments.satellite(), "tron.experiments.satellite()"
    else:
        problem, source = satellite_linear_problem(), "LinearProblem (RK4 Clohessy-Wiltshire)"
    print(f"satellite task from {source}, median of {args.repeat} runs\n")
    print("| solver | iterations | objective | C++ solve time_s | C++ setup_time_s | Python wall s | overhead (% of solve) |")
    print("|---|---|---|---|---|---|---|")
    for solver in tron.solvers:
        if solver == "admm" and "admm" not in problem.solver_options:
            continue
        m = measure(problem, solver, args.repeat)
        print(f"| {m['solver']} | {m['iterations']} | {m['objective']:.6f} | {m['solve']:.4e} | "
              f"{m['setup']:.2e} | {m['wall']:.4e} | {100 * m['overhead']:.3f} |")


if __name__ == "__main__":
    main()
