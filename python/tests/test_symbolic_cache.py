# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""tron.symbolic's disk cache, by its counters (tron.symbolic.cache_info), never by timing: a
second load of the same model uses the cache (also from another process); a changed model or
changed flags compile again; a corrupt, truncated or foreign cache entry is rebuilt, never
loaded; no compiler is a clear error; new parameter values need no compilation."""
import os
import pathlib
import shutil
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

import tron
from tron import symbolic

P, V, A = sp.symbols("p v a")


def model(gain=1.0, name="cache_test"):
    """A double integrator; `gain` changes the model (and so its key)."""
    return symbolic.Model([P, V], [A], continuous=[V, gain * A], dt=0.1, stage_cost=0.1 * A**2,
                          stage_max_terms=[[A, -A]], terminal_cost=10 * (P - sp.Symbol("goal"))**2 + V**2,
                          parameters={"goal": sp.Symbol("goal")}, name=name)


def counts(before):
    now = symbolic.cache_info()
    return {k: now[k] - before[k] for k in now}


def entry(directory):
    """The one cache entry in `directory`: its .so path."""
    libraries = sorted(pathlib.Path(directory).glob("*.so"))
    assert len(libraries) == 1, libraries
    return libraries[0]


def test_second_load_uses_the_cache(tmp_path):
    before = symbolic.cache_info()
    model().compile(cache_dir=tmp_path)
    assert counts(before) == {"generated": 1, "compiled": 1, "loaded": 0, "rebuilt": 0}
    again = model()  # a new object: nothing in memory
    again.compile(cache_dir=tmp_path)
    assert counts(before) == {"generated": 1, "compiled": 1, "loaded": 1, "rebuilt": 0}
    so = entry(tmp_path)
    assert so.with_suffix(".sha256").exists() and so.with_suffix(".cpp").exists()
    # Another process: loads the file without generating or compiling anything.
    script = (f"import sys; sys.path.insert(0, {str(pathlib.Path(__file__).parent)!r})\n"
              "from test_symbolic_cache import model\n"
              "from tron import symbolic\n"
              f"model().compile(cache_dir={str(tmp_path)!r})\n"
              "print(symbolic.cache_info())")
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=os.environ)
    assert run.returncode == 0, run.stderr
    assert "'generated': 0, 'compiled': 0, 'loaded': 1, 'rebuilt': 0" in run.stdout


def test_a_changed_model_or_changed_flags_compile_again(tmp_path):
    before = symbolic.cache_info()
    model().compile(cache_dir=tmp_path)
    model(gain=2.0).compile(cache_dir=tmp_path)
    assert counts(before)["compiled"] == 2
    model().compile(cache_dir=tmp_path, flags=["-O1"])
    assert counts(before)["compiled"] == 3
    model().compile(cache_dir=tmp_path, flags=["-O1"])
    model(gain=2.0).compile(cache_dir=tmp_path)
    assert counts(before) == {"generated": 3, "compiled": 3, "loaded": 2, "rebuilt": 0}
    assert len(list(tmp_path.glob("*.so"))) == 3


def test_new_parameter_values_need_no_compilation(tmp_path):
    problem = model().problem(30, [0.0, 0.0], {"goal": 1.0}, cache_dir=tmp_path)
    before = symbolic.cache_info()
    first = tron.solve(problem)
    problem.set_parameters(goal=-2.0)
    second = tron.solve(problem)
    assert counts(before) == {"generated": 0, "compiled": 0, "loaded": 0, "rebuilt": 0}
    assert first.x[-1, 0] > 0.5 and second.x[-1, 0] < -1.0  # towards each goal
    fresh = tron.solve(model().problem(30, [0.0, 0.0], {"goal": -2.0}, cache_dir=tmp_path))
    assert np.array_equal(second.u, fresh.u) and second.objective == fresh.objective
    assert problem.parameters == {"goal": -2.0}
    with pytest.raises(ValueError, match="goal"):
        problem.set_parameters(goal=np.nan)
    with pytest.raises(ValueError, match="unknown parameter 'gaol'"):
        problem.set_parameters(gaol=1.0)
    assert problem.parameters == {"goal": -2.0}  # a refused update changes nothing


def corrupted_copy(source_dir, target_dir, damage):
    """The cache entry of source_dir copied to target_dir (a path this process has not loaded)
    and damaged there."""
    target_dir.mkdir()
    for path in pathlib.Path(source_dir).iterdir():
        shutil.copy(path, target_dir / path.name)
    so = entry(target_dir)
    damage(so)
    return so


@pytest.fixture(scope="module")
def good(tmp_path_factory):
    """A directory holding the valid cache entry of model() (compiled once for the module)."""
    directory = tmp_path_factory.mktemp("good")
    model().compile(cache_dir=directory)
    return directory


@pytest.mark.parametrize("damage", ["garbage", "truncated", "flipped byte", "no digest"])
def test_a_corrupt_entry_is_rebuilt_never_loaded(tmp_path, good, damage):
    good_bytes = entry(good).read_bytes()

    def spoil(so):
        data = so.read_bytes()
        if damage == "garbage":
            so.write_bytes(b"not a library" * 100)
        elif damage == "truncated":
            so.write_bytes(data[: len(data) // 2])
        elif damage == "flipped byte":
            so.write_bytes(data[:2000] + bytes([data[2000] ^ 0xFF]) + data[2001:])
        else:
            so.with_suffix(".sha256").unlink()
    so = corrupted_copy(good, tmp_path / "bad", spoil)
    before = symbolic.cache_info()
    problem = model().problem(20, [0.0, 0.0], {"goal": 1.0}, cache_dir=tmp_path / "bad")
    c = counts(before)
    assert c["compiled"] == 1 and c["loaded"] == 0
    assert c["rebuilt"] == (0 if damage == "no digest" else 1)
    assert so.read_bytes() == good_bytes  # rebuilt in place, the same bits
    assert tron.solve(problem).usable


def test_a_foreign_library_is_rebuilt(tmp_path, good):
    """A valid library of another model under this model's name (its digest matching) is
    refused by its key."""
    model(gain=3.0).compile(cache_dir=tmp_path / "other")
    mine, other = entry(good), entry(tmp_path / "other")
    target = tmp_path / "swapped"
    target.mkdir()
    shutil.copy(other, target / mine.name)
    shutil.copy(other.with_suffix(".sha256"), target / mine.with_suffix(".sha256").name)
    before = symbolic.cache_info()
    model().compile(cache_dir=target)
    assert counts(before)["rebuilt"] == 1 and counts(before)["compiled"] == 1


def test_no_compiler_is_a_clear_error(tmp_path):
    with pytest.raises(symbolic.CompilerNotFound, match="install"):
        model().compile(cache_dir=tmp_path, compiler="/nonexistent/c++")
    assert not list(tmp_path.glob("*.so"))


def test_the_cache_directory_comes_from_the_environment(tmp_path, monkeypatch):
    monkeypatch.setenv("TRON_CACHE_DIR", str(tmp_path / "from_env"))
    model(name="env_test").compile()
    assert len(list((tmp_path / "from_env").glob("env_test-*.so"))) == 1
