# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""The install check of the test suite (ctest python.install): a fresh virtual environment
(python3 -m venv --system-site-packages, for NumPy and SymPy: no package index is used), `pip
install . --no-build-isolation --no-index` from the source tree, then `import tron` from
another directory must find the installed package, solve a problem and compile a symbolic
model. With $TRON_CMAKE_BUILD_DIR set (ctest sets the build tree) the extension is taken from
that build tree rather than compiled again.

    python3 python/tests/check_install.py SOURCE_DIR"""
import os
import pathlib
import subprocess
import sys
import tempfile

CHECK = r'''
import pathlib, sys
import numpy as np
import sympy as sp
import tron
from tron import symbolic
here = pathlib.Path(tron.__file__).resolve()
assert str(here).startswith(sys.prefix), (here, sys.prefix)  # the installed copy
assert (here.parent / "symbolic_integrator.inc").exists()
A = np.array([[1.0, 0.1], [0.0, 1.0]]); B = np.array([[0.005], [0.1]])
r = tron.solve(tron.LinearProblem(A, B, [1.0, 0.0], 20, Q=np.eye(2), R=[[0.1]], l1_u=[0.5]))
assert r.status == "converged", r
p, v, a = sp.symbols("p v a")
model = symbolic.Model([p, v], [a], continuous=[v, a], dt=0.1, stage_cost=0.1 * a**2,
                       stage_max_terms=[[a, -a]], terminal_cost=10 * (p - 1)**2 + v**2, name="install")
result = tron.solve(model.problem(20, [0.0, 0.0], cache_dir=sys.argv[1]))
assert result.usable and result.x[-1, 0] > 0.5, result
print("installed tron works:", here.parent)
'''


def run(command, **kwargs):
    print("+", " ".join(map(str, command)), flush=True)
    subprocess.run(command, check=True, **kwargs)


def main(source):
    with tempfile.TemporaryDirectory(prefix="tron-install-") as tmp:
        tmp = pathlib.Path(tmp)
        venv = tmp / "venv"
        run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)])
        python = venv / "bin" / "python"
        env = dict(os.environ)
        env.pop("PYTHONPATH", None)  # only the installed package may be found
        run([str(python), "-m", "pip", "install", "--no-build-isolation", "--no-index", "--no-cache-dir",
             "--quiet", str(source)], env=env, cwd=tmp)
        elsewhere = tmp / "elsewhere"
        elsewhere.mkdir()
        run([str(python), "-c", CHECK, str(tmp / "cache")], env=env, cwd=elsewhere)


if __name__ == "__main__":
    main(pathlib.Path(sys.argv[1]).resolve())
