# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""docs/python.md's examples run as written: every ```python block, in order, in one namespace
(so the documented example is complete and stays true)."""
import linecache
import re

from conftest import SOURCE_DIR


def python_blocks(text):
    return re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)


def test_python_md_examples_run(capsys):
    text = (SOURCE_DIR / "docs" / "python.md").read_text()
    blocks = python_blocks(text)
    assert len(blocks) >= 4, "docs/python.md lost its examples"
    namespace = {"__name__": "docs_python_md"}
    import tron
    for k, block in enumerate(blocks):
        if "tron.experiments." in block and not hasattr(tron.experiments, "satellite"):
            continue  # the experiments are not in this build yet
        name = f"docs/python.md[block {k}]"
        # Registered so that a failing example shows its source line in the traceback.
        linecache.cache[name] = (len(block), None, block.splitlines(True), name)
        exec(compile(block, name, "exec"), namespace)
    out = capsys.readouterr().out
    assert "tron.Result" in out
    assert "stage.Q" in out and "max_iteration" in out
    assert "forces below 1e-8:" in out and "DDP inner iterations" in out  # the symbolic examples
    assert "neither a state" in out
