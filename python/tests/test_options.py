# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""Every field of every solver Options struct is a keyword of tron.solve under its C++ name:
the one list the keyword tables are generated from (python/src/option_lists.hpp, read back
through tron._testing.option_lists) is compared with the structs' declarations in the C++
headers; every listed keyword is accepted; an unknown one names the closest valid name."""
import re

import numpy as np
import pytest

import tron
from tron import _tron
from conftest import SOURCE_DIR, double_integrator

HEADERS = {"IlqrOptions": "solvers/ilqr.hpp", "TronIlqrOptions": "solvers/tron_ilqr.hpp",
           "AdmmOptions": "solvers/admm.hpp",
           "AugmentedLagrangianOptions": "solvers/augmented_lagrangian.hpp",
           "ScheduleOptions": "core/schedule.hpp"}


def declared_fields(struct):
    """(type, name) of the data members of `struct`, in order, read from its header."""
    text = (SOURCE_DIR / "include" / "tron" / HEADERS[struct]).read_text()
    body = re.search(r"struct %s \{(.*?)\n\};" % struct, text, re.S).group(1)
    body = re.sub(r"//[^\n]*", "", body)
    body = re.sub(r"\[\[nodiscard\]\][^;]*;", "", body)  # member functions
    body = re.sub(r"\{[^{}]*\}", "", body)  # brace initialisers
    return re.findall(r"^\s*([\w:<>]+\s*\**)\s+(\w+)\s*(?:=[^;]*)?;", body, re.M)


def normalised(type_name):
    return type_name.replace("::tron::", "").replace("solvers::", "").replace("core::", "").replace(" ", "")


@pytest.mark.parametrize("struct", sorted(HEADERS))
def test_the_option_list_is_every_field_of_the_struct(struct):
    listed = [(normalised(t), name) for name, _, t in _tron._testing.option_lists()[struct]]
    declared = [(normalised(t), name) for t, name in declared_fields(struct)]
    assert len(declared) >= 7  # the header was read
    assert listed == declared


def small_problem(**kwargs):
    A, B = double_integrator(5)
    return tron.LinearProblem(A, B, np.ones(4), 5, Q=np.eye(4), R=np.eye(2), l1_u=[0.1, 0.1], **kwargs)


@pytest.mark.parametrize("solver, constrained", [("tron", False), ("ilqr", False), ("admm", False),
                                                 ("tron", True), ("ilqr", True), ("admm", True)])
def test_every_listed_field_is_a_keyword(solver, constrained):
    struct = ("AugmentedLagrangianOptions" if constrained else
              {"tron": "TronIlqrOptions", "ilqr": "IlqrOptions", "admm": "AdmmOptions"}[solver])
    keywords = [name for name, kind, _ in _tron._testing.option_lists()[struct] if kind != "Fixed"]
    defaults = tron.default_options(solver, constrained=constrained)
    assert list(defaults) == keywords
    options = {k: v for k, v in defaults.items() if k not in ("log", "callback")}
    problem = small_problem(constraints=dict(u_max=[1.0, 1.0])) if constrained else small_problem()
    reference = tron.solve(problem, solver=solver)
    again = tron.solve(problem, solver=solver, **options)  # every field, at its default
    assert np.array_equal(reference.u, again.u)


def test_the_fields_the_docs_name_are_keywords():
    problem = small_problem()
    base = tron.solve(problem)
    scaled = tron.solve(problem, cost_scale=1.0, skip_certificates=False, second_order_from_iteration=2)
    assert scaled.status == base.status == "converged"
    assert abs(scaled.objective - base.objective) <= 1e-6 * abs(base.objective)
    with pytest.raises(ValueError, match="cost_scale"):
        tron.solve(problem, cost_scale=-1.0)
    with pytest.raises(TypeError, match="skip_certificates"):
        tron.solve(problem, skip_certificates=1)


def test_unknown_keywords_name_the_closest_valid_one():
    problem = small_problem()
    with pytest.raises(TypeError, match=r"'max_iteration'; did you mean 'max_iterations'\?"):
        tron.solve(problem, max_iteration=3)
    with pytest.raises(TypeError, match=r"'cost_scal'; did you mean 'cost_scale'\?"):
        tron.solve(problem, cost_scal=1.0)
    with pytest.raises(TypeError, match=r"option 'inner' got an unexpected keyword argument "
                                        r"'regularisation_min'; did you mean 'regularization_min'\?"):
        tron.solve(problem, inner={"regularisation_min": 1e-6})
    with pytest.raises(TypeError) as error:
        tron.solve(problem, solver="ilqr", zzz=1)
    assert "did you mean" not in str(error.value) and "(options: max_iterations" in str(error.value)


def test_constructors_name_an_unknown_keyword_and_the_closest_one():
    A, B = double_integrator(5)
    with pytest.raises(TypeError, match=r"LinearProblem\(\) got an unexpected keyword argument 'Qx'; "
                                        r"did you mean 'Q'\? \(arguments: A, B, x0, horizon"):
        tron.LinearProblem(A, B, np.ones(4), 5, Qx=np.eye(4))
    with pytest.raises(TypeError, match=r"Problem\(\) .* 'stage'; did you mean 'stage_cost'\?"):
        tron.Problem(5, np.zeros(4), tron.LinearDynamics(A, B), stage=None)
    with pytest.raises(TypeError, match=r"QuadraticCost\(\) .* 'x_rf'; did you mean 'x_ref'\?"):
        tron.QuadraticCost(np.eye(4), x_rf=np.zeros(4))
    assert tron.QuadraticCost(np.eye(4), x_ref=np.zeros(4)) is not None  # valid keywords pass
