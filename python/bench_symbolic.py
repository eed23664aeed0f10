# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""Benchmark of tron.symbolic (docs/benchmarks.md, "Python"): the cart-pole and the needle
written in SymPy against the same models as C++ autodiff functors (tron._testing.cartpole_problem,
tron._testing.needle_autodiff), solved alternately in one run (median of --repeat solves each);
the one-time code generation and compilation into an empty cache; the cached load in a fresh
process.

    PYTHONPATH=build/python /usr/bin/python3 python/bench_symbolic.py --repeat 5
"""
import argparse
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
# python/ itself holds the sources of the package `tron`: import the built one (PYTHONPATH).
sys.path = [p for p in sys.path if pathlib.Path(p or ".").resolve() != HERE]
sys.path.insert(0, str(HERE / "tests"))

import tron  # noqa: E402
from tron import _tron, symbolic  # noqa: E402
from symbolic_models import CONSTANTS, GOAL, cartpole_model, cartpole_parameters  # noqa: E402
from symbolic_needle import needle_model  # noqa: E402

CARTPOLE = {  # name: (horizon, x0, q, r, w)
    "cart-pole balance (T = 50)": (50, [0.0, np.pi - 0.5, 0.0, 0.0], 10.0, 0.01, 0.5),
    "cart-pole swing-up (T = 100)": (100, [0.0, 0.0, 0.0, 0.0], 100.0, 0.01, 0.1),
}

LOAD = """
import sys, time
sys.path.insert(0, {tests!r})
import sympy as sp
from {module} import {function}
from tron import symbolic
start = time.perf_counter()
model = {function}()
model.compile(cache_dir={cache!r})
done = time.perf_counter()
assert symbolic.cache_info()["loaded"] == 1 and symbolic.cache_info()["compiled"] == 0
print(done - start)
"""


def one_time_costs(module, function, make):
    """(code generation, compilation, cached load in a fresh process: the model's SymPy
    expressions built, checked and the library loaded)."""
    with tempfile.TemporaryDirectory() as cache:
        model = make()
        start = time.perf_counter()
        model.source()
        generated = time.perf_counter()
        model.compile(cache_dir=cache)
        compiled = time.perf_counter()
        loads = []
        for _ in range(3):
            script = LOAD.format(tests=str(HERE / "tests"), cache=cache, module=module, function=function)
            run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                                 env=os.environ, check=True)
            loads.append(float(run.stdout))
    return generated - start, compiled - generated, statistics.median(loads)


def alternate(pairs, repeat):
    """Solves each (name, symbolic, cpp) pair alternately `repeat` times: rows of the table."""
    rows = []
    for name, sym, cpp in pairs:
        times = {"sym": [], "cpp": []}
        results = {}
        for _ in range(repeat):
            for key, problem in (("sym", sym), ("cpp", cpp)):
                results[key] = tron.solve(problem)
                times[key].append(results[key].time_s)
        a, b = results["sym"], results["cpp"]
        ts, tc = statistics.median(times["sym"]), statistics.median(times["cpp"])
        zeros = [int(np.sum(np.abs(r.u) < 1e-8)) for r in (a, b)]
        rows.append((name, a.iterations, a.inner_iterations, b.inner_iterations, a.objective, b.objective,
                     zeros, ts, tc))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--no-needle", action="store_true", help="the cart-pole only")
    args = parser.parse_args()
    models = [("cart-pole (RK4, with second derivatives)", "symbolic_models", "cartpole_model", cartpole_model)]
    if not args.no_needle:
        models.append(("needle (discrete SE(3) step, first derivatives)", "symbolic_needle", "needle_model",
                       needle_model))
    for name, module, function, make in models:
        generate, compile_s, load = one_time_costs(module, function, make)
        print(f"{name}: code generation {generate:.2f} s, compilation {compile_s:.2f} s, cached load "
              f"{load * 1e3:.0f} ms (fresh process: SymPy expressions built, checked, library loaded)")
    pairs = []
    for name, (T, x0, q, r, w) in CARTPOLE.items():
        pairs.append((name, cartpole_model("rk4").problem(T, x0, cartpole_parameters(q, r, w)),
                      _tron._testing.cartpole_problem(T, 0.05, "rk4", CONSTANTS, x0, GOAL, [q] * 4, r, w)))
    if not args.no_needle:
        reference = _tron._testing.needle_autodiff()
        needle = needle_model().problem(100, reference.x0, u0=reference.u0)
        needle.solver_options = reference.solver_options
        pairs.append(("needle (T = 100, the task's TRON settings)", needle, reference))
    print("| task | iterations | inner (symbolic / C++) | objective (symbolic / C++) | zeros | symbolic solve | "
          "C++ autodiff solve | ratio |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for name, it, inner_s, inner_c, obj_s, obj_c, zeros, ts, tc in alternate(pairs, args.repeat):
        print(f"| {name} | {it} | {inner_s} / {inner_c} | {obj_s:.10f} / {obj_c:.10f} | {zeros[0]} / {zeros[1]} | "
              f"{ts * 1e3:.1f} ms | {tc * 1e3:.1f} ms | **{ts / tc:.2f}** |")


if __name__ == "__main__":
    main()
