"""pipeline/relock.py on a small real DVC project: a code change that keeps the outputs is recorded
(and `dvc status` is clean after), a changed data input, output or command is refused and
dvc.lock left as it was."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT

pytestmark = pytest.mark.integration

DVC_YAML = """\
stages:
  make:
    matrix:
      n: [1, 2]
    cmd: python pipeline/step.py ${item.n}
    params: [scale]
    deps:
      - pipeline/step.py
      - selfconf/helper.py
      - data/in.txt
    outs:
      - out${item.n}.txt:
          cache: false
"""
STEP = """\
import sys
from pathlib import Path
sys.path.insert(0, ".")
import yaml
from selfconf.helper import value
n = int(sys.argv[1])
scale = yaml.safe_load(open("params.yaml"))["scale"]
Path(f"out{n}.txt").write_text(str(value(n) * scale + len(Path("data/in.txt").read_text())))
"""


def _run(cwd: Path, *args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}:{os.environ['PATH']}"}
    return subprocess.run(list(args), cwd=cwd, env=env, capture_output=True, text=True)


def _relock(cwd: Path, *args: str) -> subprocess.CompletedProcess:
    return _run(cwd, sys.executable, str(ROOT / "pipeline" / "relock.py"), *args)


@pytest.fixture
def project(tmp_path):
    (tmp_path / "pipeline").mkdir()
    (tmp_path / "selfconf").mkdir()
    (tmp_path / "data").mkdir()
    (tmp_path / "pipeline" / "step.py").write_text(STEP)
    (tmp_path / "selfconf" / "__init__.py").write_text("")
    (tmp_path / "selfconf" / "helper.py").write_text("def value(n):\n    return 10 * n\n")
    (tmp_path / "data" / "in.txt").write_text("abc")
    (tmp_path / "params.yaml").write_text("scale: 2\nunused: 1\n")
    (tmp_path / "dvc.yaml").write_text(DVC_YAML)
    for cmd in (("git", "init", "-q"), (sys.executable, "-m", "dvc", "init", "-q"),
                (sys.executable, "-m", "dvc", "repro", "-q")):
        proc = _run(tmp_path, *cmd)
        assert proc.returncode == 0, proc.stderr
    return tmp_path


def _status(cwd: Path) -> str:
    return _run(cwd, sys.executable, "-m", "dvc", "status").stdout


def test_a_code_change_that_keeps_the_outputs_is_recorded(project):
    helper = project / "selfconf" / "helper.py"
    helper.write_text("def value(n):\n    # same value, new code\n    return n * 10\n")
    assert "changed deps" in _status(project)
    lock = (project / "dvc.lock").read_text()
    check = _relock(project, "--check")
    assert check.returncode == 0 and "would record make@1" in check.stdout and "would record make@2" in check.stdout
    assert (project / "dvc.lock").read_text() == lock  # --check changes nothing
    done = _relock(project)
    assert done.returncode == 0 and "recorded 2 stage(s)" in done.stdout, done.stdout + done.stderr
    assert "up to date" in _status(project)
    assert (project / "dvc.lock").read_text() != lock
    again = _relock(project)
    assert "nothing to record" in again.stdout


@pytest.mark.parametrize("change, why", [
    ("data", "its input data/in.txt is modified, not code"),
    ("output", "a present output differs from dvc.lock"),
    ("command", "its command or definition changed"),
])
def test_what_may_have_changed_an_output_is_refused(project, change, why):
    (project / "selfconf" / "helper.py").write_text("def value(n):\n    return n * 10\n")  # code: recordable
    if change == "data":
        (project / "data" / "in.txt").write_text("abd")
    elif change == "output":
        (project / "out1.txt").write_text("0")
    else:
        (project / "dvc.yaml").write_text(DVC_YAML.replace("python pipeline", "python -u pipeline"))
    lock = (project / "dvc.lock").read_text()
    proc = _relock(project)
    assert proc.returncode == 1 and why in proc.stdout and "nothing recorded" in proc.stdout, proc.stdout
    assert (project / "dvc.lock").read_text() == lock


def test_targets_limit_what_is_recorded_and_refused(project):
    """Named stages only: the others, stale or refused, are neither recorded nor in the way."""
    (project / "selfconf" / "helper.py").write_text("def value(n):\n    return n * 10\n")  # code: recordable
    (project / "out2.txt").write_text("0")  # make@2 would be refused
    assert _relock(project).returncode == 1
    done = _relock(project, "make@1")
    assert done.returncode == 0 and "record make@1" in done.stdout and "make@2" not in done.stdout, done.stdout
    status = _status(project)
    assert "make@2" in status and "make@1" not in status
    assert _relock(project, "make").returncode == 1  # a stage name covers its members
