"""The Ray backend of `make repro` (pipeline/cluster.py) on a local Ray started by the runner (2 CPUs).

- On a tiny real DVC project: the Ray backend gives the local backend's dvc.lock and outputs.
- On a copy of the repository with the smoke params: a Chapter 6 training whose Ray worker is killed
  (SIGKILL, by the PID the task writes into the run's log) mid-training is retried by Ray, resumes
  from its last resume point and ends with the artifacts of an uninterrupted local run, byte for byte.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from conftest import ROOT, merge, smoke_params_dict
from test_pipeline_dvc import _copy_repo, _env, _run
from test_repro_runner import _repro, project  # noqa: F401  (the tiny project fixture)

sys.path.insert(0, str(ROOT / "pipeline"))
from cluster import ATTEMPT_TAG  # noqa: E402


def _lock_entry(root: Path, address: str) -> dict:
    return yaml.safe_load((root / "dvc.lock").read_text())["stages"][address]


def test_ray_backend_gives_the_local_backends_bytes(project):  # noqa: F811
    local = project.parent / "local"
    shutil.copytree(project, local, symlinks=True)
    _repro(local)
    out = _repro(project, "--backend", "ray").stdout
    assert "backend: ray: 1 node(s), 2 CPU(s) (local)" in out, out
    assert (project / "dvc.lock").read_bytes() == (local / "dvc.lock").read_bytes()
    for rel in ("summary.txt", "cheap.txt", "train/s0.txt", "train/s1.txt", "models/s1.bin"):
        assert (project / rel).read_bytes() == (local / rel).read_bytes(), rel
    log = (project / "data" / "logs" / "train_1.log").read_text()
    assert log.count(ATTEMPT_TAG) == 1, log  # the member ran as one Ray task
    assert "nothing to run" in _repro(project, "--backend", "ray").stdout


def test_a_killed_worker_is_retried_and_resumes_to_identical_artifacts(tmp_path):
    # Chapter 6 at smoke size, but long enough to be killed between two resume points
    params = merge(smoke_params_dict(), {"ch6": {"episodes": 24, "costs": [0], "thesis_costs": [0], "seeds": [0], "resume_every": 2}})
    target = "ch6_train@0-0"
    local = _copy_repo(tmp_path / "local", params)
    _run([sys.executable, "pipeline/repro.py", "--jobs", "1", "--no-push", target], local)

    ray_repo = _copy_repo(tmp_path / "ray", params)
    proc = subprocess.Popen([sys.executable, "pipeline/repro.py", "--jobs", "1", "--no-push", "--backend", "ray", target],
                            cwd=ray_repo, env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    log_path = ray_repo / "data" / "logs" / "ch6_train_0-0.log"
    resume = ray_repo / "data" / "ch6" / ".population" / "cost0" / ".resume"  # a cost's seeds are one population
    pid, deadline = None, time.time() + 600
    while time.time() < deadline and proc.poll() is None:
        text = log_path.read_text() if log_path.exists() else ""
        found = re.search(re.escape(ATTEMPT_TAG) + r" (\d+)", text)
        if found and resume.exists():  # past a resume point, not finished
            pid = int(found.group(1))
            break
        time.sleep(0.1)
    assert pid is not None, f"the training never reached a resume point under Ray:\n{proc.communicate()}"
    os.kill(pid, signal.SIGKILL)  # the Ray worker, not the training: the training dies with it
    out, err = proc.communicate(timeout=900)
    assert proc.returncode == 0, (out, err)
    log = log_path.read_text()
    assert log.count(ATTEMPT_TAG) == 2, log  # the first attempt, then Ray's retry
    assert "resuming data/ch6/.population/cost0/.resume after episode" in log, log
    for rel in ("data/ch6/train/cost0_s0/episodes.json", "data/ch6/train/cost0_s0/weights.npz"):
        assert (ray_repo / rel).read_bytes() == (local / rel).read_bytes(), rel
    assert _lock_entry(ray_repo, target) == _lock_entry(local, target)  # model zip and replay buffer too
    assert not resume.exists()
