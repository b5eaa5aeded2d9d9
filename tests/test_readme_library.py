"""The README's library snippets (its ```python blocks) run as written, from the repository root, on
the shipped results: a module that moves or a signature that changes fails here, not in a reader's
hands.

Every block runs except the one that reads the reader's own recordings (``my_recordings/``);
its functions (``read_set``, ``load_policy``, ``run_references``) are imported here, so a rename
still fails, and ``tests/test_teleop_*`` run them on generated bags.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys

import pytest

from conftest import ROOT

USER_DATA = "my_recordings/"


def _blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", (ROOT / "README.md").read_text(), re.S)


def _env() -> dict:
    return {**os.environ, "OMP_NUM_THREADS": "1", "MUJOCO_GL": "disable", "MPLBACKEND": "Agg"}


def test_the_readme_has_its_library_snippets():
    blocks = _blocks()
    assert len(blocks) >= 7 and sum(USER_DATA in b for b in blocks) == 1, len(blocks)


@pytest.mark.parametrize("k", range(len(_blocks())))
def test_readme_python_block_runs(k):
    code = _blocks()[k]
    if USER_DATA in code:  # the reader's data: import what it names, run nothing
        code = "\n".join(line for line in code.splitlines() if line.startswith(("from ", "import ")))
    res = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=_env(), capture_output=True, text=True,
                         timeout=900)
    assert res.returncode == 0, f"README block {k}:\n{code}\n{res.stderr[-3000:]}"
