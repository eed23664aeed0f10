#!/usr/bin/env -S /usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""The two panels of the paper's Fig. 2 from `tron run lasso` results.

Usage: plot_lasso.py DIR   (DIR holds tron.json, newton.json, subgradient.json)
Writes DIR/objective.png (gap to the best objective found vs iteration, log scale, every method
present) and DIR/duals.png (TRON's duals theta vs iteration). Exits 3 with a one-line reason
when matplotlib is missing, 2 on bad input.
"""
import json
import os
import sys


def load(directory, solver):
    path = os.path.join(directory, solver + ".json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def main(argv):
    if len(argv) != 2:
        print("usage: plot_lasso.py DIR", file=sys.stderr)
        return 2
    directory = argv[1]
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (apt-get install python3-matplotlib)")
        return 3

    results = {s: load(directory, s) for s in ("tron", "newton", "subgradient")}
    results = {s: r for s, r in results.items() if r is not None}
    if not results:
        print("no lasso results in " + directory)
        return 2
    labels = {"tron": "TRON", "newton": "Newton method", "subgradient": "Subgradient method"}
    colours = {"tron": "tab:blue", "newton": "tab:red", "subgradient": "tab:green"}

    objectives = {s: [h["objective"] for h in r["history"]] for s, r in results.items()}
    best = min(min(v for v in o if v is not None) for o in objectives.values())

    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for s, values in objectives.items():
        gaps = [max(v - best, 1e-16) for v in values if v is not None]
        ax.semilogy(range(len(gaps)), gaps, color=colours[s], linewidth=2, label=labels[s])
    ax.set_xlabel("iteration")
    ax.set_ylabel("objective - best objective found (%.11f)" % best)
    ax.set_title("Lasso: objective gap vs iteration")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "objective.png"), dpi=120)
    plt.close(fig)

    tron = results.get("tron")
    if tron is not None and "theta" in tron["history"][0]:
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
        styles = ["-", "-."]
        term_colours = ["steelblue", "peru", "seagreen", "orchid"]
        terms = len(tron["history"][0]["theta"])
        for i in range(terms):
            for p in range(2):
                series = [h["theta"][i][p] for h in tron["history"]]
                name = ("theta" if p == 0 else "bar theta") + "_%d" % i
                ax.plot(range(len(series)), series, styles[p], linewidth=2,
                        color=term_colours[i % len(term_colours)],
                        label="%s (piece %s0.05 w_%d)" % (name, "+" if p == 0 else "-", i))
        ax.set_xlabel("iteration")
        ax.set_ylabel("dual weight theta")
        ax.set_ylim(-0.05, 1.05)
        ax.set_title("Lasso: TRON's duals vs iteration")
        ax.grid(True, alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(directory, "duals.png"), dpi=120)
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
