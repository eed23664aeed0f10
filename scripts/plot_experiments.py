#!/usr/bin/env -S /usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""Figures of the paper's trajectory tasks from `tron run` result files.

Usage: plot_experiments.py DIR [TASK ...]
DIR holds one folder per task (diffdrive, needle, satellite) with SOLVER.json result files
(DESIGN.md result format). Writes, per task folder:
  objective.png   objective vs wall time, log scales, every solver (paper Figs. 3-5, right)
  path.png        diffdrive: the paths among obstacles and walls, start and goal (Fig. 3 left)
  spin.png        needle: spin rate w_t over time, TRON and ADMM (Fig. 4 left)
  l1.png          satellite: |u_t|_1 over time, TRON and ADMM (Fig. 5 left)
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"tron": "tab:blue", "tron_paper": "tab:cyan", "ilqr": "tab:red", "admm": "tab:green"}
LABELS = {"tron": "TRON", "tron_paper": "TRON, fixed eta", "ilqr": "iLQR", "admm": "ADMM"}

# The diff-drive scene (EXPERIMENTS.md section 2; the same numbers as experiments/diffdrive.cpp).
ROBOT_RADIUS = 1.675
OBSTACLES = [(0, -13.5), (10, -5), (-9.5, -5), (-2, 3), (8, 7), (11, 20), (-12, 8), (-11, 21),
             (-1, 16), (-11, -19), (10 + math.sqrt(2), -15 - math.sqrt(2))]
OBSTACLE_RADIUS = 2.0
BOX = (-20.0, 20.0, -30.0, 30.0)
START = (0.0, -25.0)
GOAL = (0.0, 25.0)


def load_results(folder):
    results = {}
    for name in sorted(os.listdir(folder)):
        if name.endswith(".json") and name[:-5] in COLOURS:
            with open(os.path.join(folder, name)) as f:
                results[name[:-5]] = json.load(f)
    return results


def plot_objective(folder, task, results):
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for solver, r in results.items():
        history = r.get("history", [])
        times = [max(h["time_s"], 1e-6) for h in history]
        values = [h["objective"] for h in history]
        if not times:
            continue
        ax.plot(times, values, color=COLOURS[solver], label="%s (%.4g)" % (LABELS[solver],
                                                                          r["objective"]))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel("objective")
    ax.set_title("%s: objective vs time" % task)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "objective.png"), dpi=120)
    plt.close(fig)


def plot_path(folder, results):
    fig, ax = plt.subplots(figsize=(5, 7))
    for c in OBSTACLES:
        ax.add_patch(plt.Circle(c, OBSTACLE_RADIUS, color="0.4"))
        ax.add_patch(plt.Circle(c, OBSTACLE_RADIUS + ROBOT_RADIUS, fill=False, ls=":",
                                color="0.5", lw=0.8))
    x0, x1, y0, y1 = BOX
    ax.plot([x0, x1, x1, x0, x0], [y0, y0, y1, y1, y0], color="k", lw=2)
    for solver, r in results.items():
        xs = [s[0] for s in r["x"]]
        ys = [s[1] for s in r["x"]]
        n = len(xs)
        # Lighter earlier, darker later (as the paper's figure).
        cmap = {"tron": "Blues", "tron_paper": "Purples"}.get(solver, "Reds")
        ax.scatter(xs, ys, c=range(n), cmap=cmap, s=6, vmin=-n / 3, vmax=n)
        ax.plot(xs, ys, color=COLOURS.get(solver, "k"), lw=0.8,
                label="%s (%.4g)" % (LABELS.get(solver, solver), r["objective"]))
    ax.plot(*START, marker="D", color="k", ms=8, label="start")
    ax.plot(*GOAL, marker="D", color="tab:green", ms=8, label="goal")
    ax.set_aspect("equal")
    ax.set_xlim(x0 - 1, x1 + 1)
    ax.set_ylim(y0 - 1, y1 + 1)
    ax.set_title("diffdrive: paths")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "path.png"), dpi=120)
    plt.close(fig)


def plot_controls(folder, results, name, title, ylabel, value):
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for solver in ("tron", "tron_paper", "admm"):
        if solver not in results:
            continue
        u = results[solver]["u"]
        ax.step(range(len(u)), [value(ut) for ut in u], where="post", color=COLOURS[solver],
                label=LABELS[solver])
    ax.set_xlabel("time step t")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(folder, name), dpi=120)
    plt.close(fig)


def plot_task(root, task):
    folder = os.path.join(root, task)
    if not os.path.isdir(folder):
        return
    results = load_results(folder)
    if not results:
        return
    plot_objective(folder, task, results)
    if task == "diffdrive":
        plot_path(folder, results)
    elif task == "needle":
        plot_controls(folder, results, "spin.png", "needle: spin rate", "w_t [rad/s]",
                      lambda ut: ut[1])
    elif task in ("satellite", "satellite-limited"):
        plot_controls(folder, results, "l1.png", "satellite: L1 norm of the thrust",
                      "|u_t|_1", lambda ut: sum(abs(v) for v in ut))


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    root = argv[1]
    tasks = argv[2:] or ["diffdrive", "needle", "satellite"]
    for task in tasks:
        plot_task(root, task)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
