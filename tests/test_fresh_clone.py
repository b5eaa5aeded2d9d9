"""A fresh `git clone` of the committed repository, as a new user meets it: the shipped results
need no training, the README's artifact snippets run as written, and `make repro`'s plan reruns only
what the report's Freshness section says is behind.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT

pytestmark = pytest.mark.integration


def _env() -> dict:
    env = dict(os.environ)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    env.update(SOURCE_DATE_EPOCH="0", MPLBACKEND="Agg")
    for name in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "MUJOCO_GL"):  # the library's own defaults apply
        env.pop(name, None)
    return env


@pytest.fixture(scope="module")
def clone(tmp_path_factory):
    dest = tmp_path_factory.mktemp("fresh") / "selfconf"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(dest)], check=True)
    return dest


def _readme_commands(heading_text: str) -> list[str]:
    """The `.venv/bin/...` lines of the first bash block after ``heading_text`` in README.md."""
    text = (ROOT / "README.md").read_text()
    after = text.split(heading_text, 1)[1]
    block = re.search(r"```bash\n(.*?)```", after, re.S).group(1)
    return [line.split("#")[0].strip() for line in block.splitlines() if line.startswith(".venv/bin/")]


def test_readme_artifact_snippets_run_on_a_fresh_clone(clone):
    commands = _readme_commands("Looking inside the artifacts and rolling a policy out:")
    assert len(commands) == 3, commands
    out = []
    for cmd in commands:
        args = shlex.split(cmd)
        args[0] = str(Path(sys.executable).parent / Path(args[0]).name)
        proc = subprocess.run(args, cwd=clone, env=_env(), capture_output=True, text=True)
        assert proc.returncode == 0, f"{cmd}:\n{proc.stdout}\n{proc.stderr}"
        assert "DISPLAY" not in proc.stderr and "GLFW" not in proc.stderr, proc.stderr
        out.append(proc.stdout)
    log, weights, rollout = out
    assert "training log data/ch9/train/case4_s0/episodes.json: case case4, seed 0, 550 episodes" in log, log
    assert re.search(r"weights data/ch9/train/case4_s0/weights.npz: \d+ tensors", weights), weights
    assert rollout.startswith("case4: 5 simulations of 360 steps") and len(rollout.splitlines()) == 2 + 5 + 1, rollout


def test_fresh_clone_plan_reruns_only_what_is_behind(clone):
    sys.path.insert(0, str(ROOT))
    from selfconf.report import freshness

    behind = set(freshness.stale_stages(clone / "dvc.lock", clone / "params.yaml"))
    proc = subprocess.run([sys.executable, "pipeline/repro.py", "--dry", "--jobs", "2"], cwd=clone, env=_env(),
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    planned = set(re.findall(r"^\s+\d+\. (\S+)", proc.stdout, re.M))
    # nothing of the chapters shipped up to date (Chapters 2 and 5), although numba's caches are absent
    shipped = {"ch2_trajectories", "ch5_smc", "ch5_vga", "ch5_comau", "ch5_profiles", "ch5_adrc", "ch5_sensitivity"}
    assert not planned & shipped, proc.stdout
    # of the ablation, exactly the variants that were never run (not in dvc.lock): the shipped ones count
    import yaml

    locked = set(yaml.safe_load((clone / "dvc.lock").read_text())["stages"])
    variants = yaml.safe_load((clone / "params.yaml").read_text())["ch9_ablation"]["variants"]
    never = [v for v in variants if f"ch9_ablation@{v}" not in locked and f"ch9_ablation@{v}" not in behind]
    line = re.search(r"^\s+\d+\. ch9_ablation\s+(\d+) runs?", proc.stdout, re.M)
    assert (int(line.group(1)) if line else 0) == len(never), (never, proc.stdout)
    groups_behind = {s.split("@")[0] for s in behind}
    if not behind and not never:
        assert "every stage matches dvc.lock: nothing to run" in proc.stdout, proc.stdout
    elif not behind:  # only the never-run variants, and what summarises them
        assert planned <= {"ch9_ablation", "ch9_ablation_eval", "ch9_ablation_summary", "report"}, proc.stdout
    else:  # each planned stage is behind itself or downstream of one that is (the report at the end)
        assert groups_behind <= planned | {"report"}, (groups_behind - planned, proc.stdout)
