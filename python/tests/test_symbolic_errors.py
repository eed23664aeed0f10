# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""Bad symbolic models raise ValueError naming the expression (before anything is compiled)."""
import numpy as np
import pytest
import sympy as sp

from tron import symbolic

P, V, A, B = sp.symbols("p v a b")
K = sp.Symbol("k")


def make(**changes):
    arguments = dict(states=[P, V], controls=[A], continuous=[V, A], dt=0.1,
                     stage_cost=A**2, terminal_cost=P**2, name="bad")
    arguments.update(changes)
    return symbolic.Model(**arguments)


@pytest.mark.parametrize("changes, words", [
    (dict(continuous=[V]), ["continuous", "expected 2 expressions, got 1"]),
    (dict(continuous=[V, A, P]), ["continuous", "expected 2 expressions, got 3"]),
    (dict(continuous=[V, K * A]), ["continuous[1]", "'k'", "a*k", "neither a state"]),
    (dict(stage_cost=A**2 + K), ["stage_cost", "'k'"]),
    (dict(terminal_cost=P**2 + A), ["terminal_cost", "control 'a'"]),
    (dict(stage_max_terms=[[A]]), ["stage_max_terms[0]", "at least 2 pieces"]),
    (dict(stage_max_terms=[[A, sp.nan]]), ["stage_max_terms[0][1]", "non-finite"]),
    (dict(stage_cost=A**2 + sp.oo), ["stage_cost", "non-finite"]),
    (dict(stage_cost=sp.Float("inf") * A), ["stage_cost", "non-finite"]),
    (dict(stage_cost=A / sp.Integer(0)), ["stage_cost", "non-finite"]),
    (dict(terminal_max_terms=[[P, -P, sp.zoo]]), ["terminal_max_terms[0][2]", "non-finite"]),
    (dict(stage_cost=sp.Function("g")(A)), ["stage_cost", "undefined function", "g(a)"]),
    (dict(stage_cost=sp.Matrix([A, A])), ["stage_cost", "scalar"]),
    (dict(stage_cost="a**2"), ["stage_cost", "string"]),
    (dict(stage_constraints=[symbolic.inequality([A - 1, K])]), ["stage_constraints[0][1]", "'k'"]),
    (dict(terminal_constraints=[symbolic.equality(A)]), ["terminal_constraints[0][0]", "control 'a'"]),
    (dict(stage_constraints=[A - 1]), ["stage_constraints[0]", "inequality()"]),
    (dict(controls=[A, P]), ["'p'", "declared twice"]),
    (dict(states=[P, 2 * V]), ["states", "not a SymPy Symbol"]),
    (dict(continuous=None), ["exactly one of continuous= ", "dynamics="]),
    (dict(dynamics=[P, V]), ["exactly one of"]),
    (dict(dt=0.0), ["dt", "> 0"]),
    (dict(dt=float("nan")), ["dt"]),
    (dict(integrator="rk5"), ["integrator", "rk5", "euler, rk3, rk4"]),
    (dict(parameters={"bad name": B}), ["parameter names", "bad name"]),
    (dict(parameters={"b": [B, 2]}), ["parameters['b']", "not a SymPy Symbol"]),
    (dict(defaults={"c": 1.0}), ["defaults", "'c'"]),
])
def test_bad_models_name_the_expression(changes, words):
    with pytest.raises(ValueError) as error:
        make(**changes)
    for word in words:
        assert word in str(error.value), (word, str(error.value))


def test_bad_parameter_values_and_constraint_options(tmp_path):
    model = make(stage_cost=A**2 + B * P, parameters={"b": B}, name="bad_values")
    with pytest.raises(ValueError, match="parameter 'b' has no value"):
        model.problem(10, [0.0, 0.0], cache_dir=tmp_path)
    with pytest.raises(ValueError, match=r"parameters\['b'\]: entries must be finite"):
        model.problem(10, [0.0, 0.0], {"b": np.inf}, cache_dir=tmp_path)
    with pytest.raises(ValueError, match=r"parameters\['b'\]: expected shape"):
        model.problem(10, [0.0, 0.0], {"b": [1.0, 2.0]}, cache_dir=tmp_path)
    with pytest.raises(ValueError, match="unknown parameter 'c'"):
        model.problem(10, [0.0, 0.0], {"b": 1.0, "c": 2.0}, cache_dir=tmp_path)
    with pytest.raises(ValueError, match="x0"):
        model.problem(10, [0.0, np.nan], {"b": 1.0}, cache_dir=tmp_path)
    with pytest.raises(ValueError, match="first_step"):
        symbolic.inequality(A, first_step=-1)
    with pytest.raises(ValueError, match="penalty"):
        symbolic.equality(A, penalty=-1.0)


def test_functions_without_cpp_are_named(tmp_path):
    """A function SymPy cannot print as C++ is reported with the block it is in."""
    model = make(stage_cost=A**2 + sp.Heaviside(P), name="no_cpp")
    with pytest.raises(ValueError, match="stage_cost: no C[+][+] for DiracDelta"):
        model.compile(cache_dir=tmp_path)
