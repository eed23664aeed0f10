# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""Benchmark of tron.symbolic (docs/benchmarks.md, "Python"): the cart-pole written in SymPy
against the same cart-pole as a C++ autodiff functor (tron._testing.cartpole_problem), solved
alternately in one run (median of --repeat solves each); the one-time code generation and
compilation into an empty cache; the load of the cached library in a fresh process.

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

TASKS = {  # name: (horizon, x0, q, r, w)
    "cart-pole balance (T = 50)": (50, [0.0, np.pi - 0.5, 0.0, 0.0], 10.0, 0.01, 0.5),
    "cart-pole swing-up (T = 100)": (100, [0.0, 0.0, 0.0, 0.0], 100.0, 0.01, 0.1),
}

LOAD = """
import sys, time
sys.path.insert(0, {tests!r})
import sympy as sp
from symbolic_models import cartpole_model, cartpole_xdot
from tron import symbolic
start = time.perf_counter()
cartpole_xdot(list(sp.symbols("pos theta v omega")), sp.Symbol("f"))  # SymPy's own first use
expressions = time.perf_counter()
model = cartpole_model("rk4", name="bench_cartpole")
model.compile(cache_dir={cache!r})
done = time.perf_counter()
assert symbolic.cache_info()["loaded"] == 1 and symbolic.cache_info()["compiled"] == 0
print(expressions - start, done - expressions)
"""


def one_time_costs():
    with tempfile.TemporaryDirectory() as cache:
        model = cartpole_model("rk4", name="bench_cartpole")
        start = time.perf_counter()
        model.source()
        generated = time.perf_counter()
        model.compile(cache_dir=cache)
        compiled = time.perf_counter()
        loads = []
        for _ in range(3):
            run = subprocess.run([sys.executable, "-c", LOAD.format(tests=str(HERE / "tests"), cache=cache)],
                                 capture_output=True, text=True, env=os.environ, check=True)
            loads.append([float(v) for v in run.stdout.split()])
    return generated - start, compiled - generated, statistics.median(l[1] for l in loads), \
        statistics.median(l[0] for l in loads)  # (model + load, expressions' first build)


def solve_times(repeat):
    rows = []
    for name, (T, x0, q, r, w) in TASKS.items():
        sym = cartpole_model("rk4").problem(T, x0, cartpole_parameters(q, r, w))
        cpp = _tron._testing.cartpole_problem(T, 0.05, "rk4", CONSTANTS, x0, GOAL, [q] * 4, r, w)
        times = {"sym": [], "cpp": []}
        for _ in range(repeat):
            for key, problem in (("sym", sym), ("cpp", cpp)):
                result = tron.solve(problem)
                times[key].append(result.time_s)
                last = result if key == "sym" else last
                other = result
        ts, tc = statistics.median(times["sym"]), statistics.median(times["cpp"])
        rows.append((name, last.iterations, last.inner_iterations, other.inner_iterations, last.objective,
                     other.objective, ts, tc))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    generate, compile_s, load, expressions = one_time_costs()
    print(f"cart-pole (RK4, second derivatives too): code generation {generate:.2f} s, compilation "
          f"{compile_s:.2f} s; in a fresh process, the cached model (Model checks and the library's "
          f"load) {load * 1e3:.0f} ms after {expressions * 1e3:.0f} ms of building its SymPy expressions")
    print("| task | iterations | inner (symbolic / C++) | objective (symbolic / C++) | symbolic solve | "
          "C++ autodiff solve | ratio |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for name, it, inner_s, inner_c, obj_s, obj_c, ts, tc in solve_times(args.repeat):
        print(f"| {name} | {it} | {inner_s} / {inner_c} | {obj_s:.10f} / {obj_c:.10f} | {ts * 1e3:.1f} ms | "
              f"{tc * 1e3:.1f} ms | **{ts / tc:.2f}** |")


if __name__ == "__main__":
    main()
