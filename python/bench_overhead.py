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
import statistics
import time

import tron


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
    problem = tron.experiments.satellite()
    print("| solver | iterations | objective | C++ solve time_s | C++ setup_time_s | Python wall s | overhead (% of solve) |")
    print("|---|---|---|---|---|---|---|")
    for solver in tron.solvers:
        m = measure(problem, solver, args.repeat)
        print(f"| {m['solver']} | {m['iterations']} | {m['objective']:.6f} | {m['solve']:.4e} | "
              f"{m['setup']:.2e} | {m['wall']:.4e} | {100 * m['overhead']:.3f} |")


if __name__ == "__main__":
    main()
