# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""tron: trajectory optimisation with non-smooth costs (TRON, Vemula & Bagnell).

The C++ library through pybind11 (docs/python.md):
- LinearProblem: the linear problem format of `tron solve` (keyword arguments or JSON);
- Problem, Dynamics, SmoothCost, MaxTerm, Cost: nonlinear problems from Python callables
  (derivatives by finite differences unless given), mixed freely with the C++ parts
  LinearDynamics, QuadraticCost, AffineMaxTerm, abs_control, abs_state, l1_controls,
  l1_states, hinge;
- experiments: the paper's tasks as ready problems, and run() to run them like `tron run`;
- control bounds (Problem(u_min=, u_max=), set_control_bounds) and side constraints
  (LinearProblem(constraints=), or Constraint from LinearConstraint, state_bounds,
  control_bounds added to any Problem), solved by the augmented Lagrangian;
- solve(problem, solver="tron", **options) -> Result.
"""
from . import _tron
from ._tron import (  # noqa: F401
    AffineMaxTerm,
    Constraint,
    Cost,
    DualWeights,
    Dynamics,
    LinearConstraint,
    LinearDynamics,
    MaxTerm,
    Problem,
    QuadraticCost,
    Result,
    SmoothCost,
    abs_control,
    abs_state,
    control_bounds,
    default_options,
    exact_penalties,
    exact_penalty,
    hinge,
    l1_controls,
    l1_states,
    solve,
    solvers,
    state_bounds,
)

if hasattr(_tron, "LinearProblem"):
    from ._tron import LinearProblem  # noqa: F401
if hasattr(_tron, "run"):
    from ._tron import run  # noqa: F401

from . import experiments  # noqa: F401,E402
from ._keywords import check_keywords as _check_keywords  # noqa: E402

_check_keywords(globals(), ["Problem", "Dynamics", "SmoothCost", "MaxTerm", "Cost"] +
                (["LinearProblem"] if "LinearProblem" in globals() else []),
                ["LinearDynamics", "QuadraticCost", "AffineMaxTerm", "abs_control", "abs_state",
                 "l1_controls", "l1_states", "hinge", "LinearConstraint", "state_bounds",
                 "control_bounds", "exact_penalty", "exact_penalties"])


def __getattr__(name):
    # tron.symbolic imports SymPy (slow to import): loaded on first use.
    if name == "symbolic":
        import importlib
        return importlib.import_module(".symbolic", __name__)
    raise AttributeError(f"module 'tron' has no attribute '{name}'")

__all__ = [name for name in dir() if not name.startswith("_")]
