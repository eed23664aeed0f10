# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""The paper's tasks as ready problems: tron.experiments.satellite() and the others return a
tron.Problem with the task's initial controls and solver settings (problem.solver_options)."""
from ._tron import _experiments as _impl

__all__ = [name for name in dir(_impl) if not name.startswith("_")]
globals().update({name: getattr(_impl, name) for name in __all__})
