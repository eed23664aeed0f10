# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""tron: trajectory optimisation with non-smooth costs (TRON, Vemula & Bagnell).

The C++ library through pybind11: linear problems in the JSON format of the CLI
(LinearProblem), user-defined nonlinear problems from Python callables (Problem, Dynamics,
SmoothCost, MaxTerm, Cost), the paper's experiments (tron.experiments) and the solvers
(tron.solve). See docs/python.md.
"""
from ._tron import (  # noqa: F401
    Cost,
    DualWeights,
    Dynamics,
    MaxTerm,
    Problem,
    Result,
    SmoothCost,
    default_options,
    solve,
    solvers,
)
from . import experiments  # noqa: F401

__all__ = [
    "Cost",
    "DualWeights",
    "Dynamics",
    "MaxTerm",
    "Problem",
    "Result",
    "SmoothCost",
    "default_options",
    "experiments",
    "solve",
    "solvers",
]
