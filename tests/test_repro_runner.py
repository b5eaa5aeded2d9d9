"""`make repro` / `make verify` / `make rebuild` (pipeline/repro.py) on a tiny real DVC project.

The project has a cheap stage, a training matrix (a DVC-cached model and a git-tracked policy per
member, like the thesis' trainings), and a summary downstream; the runner is the repository's own
file, run as a process in that project. Covers the plan and its cost, cheapest-first order, the
fresh-clone no-op (DVC-cached outputs absent), verify's byte comparison, and Ctrl-C.
"""

from __future__ import annotations

import json
import re
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import ROOT

DVC_YAML = """\
stages:
  summary:
    cmd: python -c "import pathlib as p; t=sorted(x.read_text() for x in p.Path('train').glob('*.txt')); p.Path('summary.txt').write_text('|'.join(t))"
    deps:
      - train
    outs:
      - summary.txt:
          cache: false
  train:
    meta: {training: true}
    matrix:
      seed: [0, 1]
    cmd: python -c "import pathlib as p; p.Path('models').mkdir(exist_ok=True); p.Path('train').mkdir(exist_ok=True); p.Path('models/s${item.seed}.bin').write_bytes(b'${item.seed}'*1000); p.Path('train/s${item.seed}.txt').write_text('policy ${item.seed} ' + p.Path('params.yaml').read_text().split()[-1])"
    params:
      - lr
    outs:
      - models/s${item.seed}.bin
      - train/s${item.seed}.txt:
          cache: false
  cheap:
    cmd: python -c "import pathlib as p; p.Path('cheap.txt').write_text('cheap')"
    outs:
      - cheap.txt:
          cache: false
"""


def _env() -> dict:
    env = dict(os.environ)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    return env


def _sh(args, cwd, check=True):
    proc = subprocess.run(args, cwd=cwd, env=_env(), capture_output=True, text=True)
    if check and proc.returncode:
        raise AssertionError(f"{args} failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
    return proc


def _repro(cwd, *args, check=True):
    return _sh([sys.executable, "pipeline/repro.py", "--jobs", "2", "--no-push", *args], cwd, check=check)


@pytest.fixture
def project(tmp_path):
    (tmp_path / "pipeline").mkdir()
    for name in ("repro.py", "cluster.py"):
        shutil.copy2(ROOT / "pipeline" / name, tmp_path / "pipeline" / name)
    (tmp_path / "dvc.yaml").write_text(DVC_YAML)
    (tmp_path / "params.yaml").write_text("lr: 1\n")
    (tmp_path / "benchmarks" / "results").mkdir(parents=True)
    (tmp_path / "benchmarks" / "results" / "stage_seconds.json").write_text(
        json.dumps({"summary": 1.0, "train@0": 600.0, "train@1": 600.0, "cheap": 5.0}))
    _sh(["git", "init", "-q"], tmp_path)
    _sh(["git", "config", "user.email", "t@t"], tmp_path)
    _sh(["git", "config", "user.name", "t"], tmp_path)
    _sh([sys.executable, "-m", "dvc", "init", "-q"], tmp_path)
    (tmp_path / ".gitignore").write_text("data/logs/\n")
    return tmp_path


def _commit_all(cwd):
    _sh(["git", "add", "-A"], cwd)
    _sh(["git", "commit", "-qm", "results"], cwd)


def test_plan_prints_cost_and_runs_cheap_stages_first(project):
    out = _repro(project, "--dry").stdout
    lines = [m.group(1) for m in re.finditer(r"^\s+\d+\. (\S+)", out, re.M)]
    assert lines == ["cheap", "train", "summary"], out
    # 2 x 600 s of training on 2 jobs, + 5 s + 1 s
    assert "3 stage(s), 4 run(s), with 2 job(s); estimated 10 min" in out, out
    assert not (project / "cheap.txt").exists()  # --dry runs nothing


def test_fresh_clone_is_a_no_op_and_a_params_change_reruns_what_it_touches(project):
    _repro(project)
    assert (project / "summary.txt").read_text() == "policy 0 1|policy 1 1"
    assert "nothing to run" in _repro(project).stdout
    _commit_all(project)
    clone = project.parent / "clone"
    _sh(["git", "clone", "-q", str(project), str(clone)], project.parent)
    assert not (clone / "models" / "s0.bin").exists()  # DVC-cached: not in a clone
    assert "every stage matches dvc.lock: nothing to run" in _repro(clone).stdout
    (clone / "params.yaml").write_text("lr: 2\n")
    out = _repro(clone).stdout
    assert "2 stage(s), 3 run(s)" in out and "cheap" not in out.split("logs:")[0], out
    assert (clone / "summary.txt").read_text() == "policy 0 2|policy 1 2"
    times = json.loads((clone / "data" / "logs" / "stage_seconds.json").read_text())
    assert set(times) == {"train@0", "train@1", "summary"}


def test_the_runner_records_what_a_serial_dvc_repro_would(project):
    _repro(project)
    first = (project / "dvc.lock").read_text()
    _sh([sys.executable, "-m", "dvc", "repro", "-f"], project)
    assert (project / "dvc.lock").read_text() == first
    # the entries stand in dvc.yaml's order, whichever member finished first
    assert re.findall(r"^  (\S+):$", first, re.M) == ["summary", "train@0", "train@1", "cheap"]


def test_targets_run_only_those_stages_and_what_they_need(project):
    out = _repro(project, "--dry", "train@1").stdout
    assert "1 stage(s), 1 run(s)" in out and re.search(r"^\s+1\. train\s+1 run", out, re.M), out
    out = _repro(project, "--dry", "summ*").stdout  # a pattern; the summary needs both trainings
    assert [m.group(1) for m in re.finditer(r"^\s+\d+\. (\S+)", out, re.M)] == ["train", "summary"], out
    _repro(project, "cheap")
    assert (project / "cheap.txt").exists() and not (project / "summary.txt").exists()
    assert "nothing to run" in _repro(project, "cheap").stdout
    bad = _repro(project, "nosuch*", check=False)
    assert bad.returncode == 2 and "target 'nosuch*' matches no stage of dvc.yaml" in bad.stderr, bad.stderr


def test_verify_rederives_downstream_of_training_byte_for_byte(project):
    _repro(project)
    _commit_all(project)
    out = _repro(project, "--mode", "verify")
    assert "2 stage(s), 2 run(s)" in out.stdout  # cheap and summary; the trainings are kept
    assert "byte-identical to the commit" in out.stdout
    # a committed result the code does not produce is caught, and named
    (project / "summary.txt").write_text("policy 0 1|policy 1 9")
    _commit_all(project)
    bad = _repro(project, "--mode", "verify", check=False)
    assert bad.returncode == 1 and "1 output(s) differ from the commit: summary.txt" in bad.stderr, bad.stderr
    # shipped policies that the params no longer train: nothing can be verified
    _sh(["git", "checkout", "-q", "summary.txt"], project)
    (project / "params.yaml").write_text("lr: 3\n")
    _commit_all(project)
    stale = _repro(project, "--mode", "verify", check=False)
    assert stale.returncode == 1 and "2 training stage(s) differ from dvc.lock" in stale.stderr, stale.stderr


def _interruptible():
    """SIGINT as in a terminal: a test run started in the background of a non-interactive shell
    (`pytest ... &`) inherits SIGINT ignored, and Python keeps an ignored SIGINT ignored."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.mark.parametrize("backend", ["local", "ray"])
def test_ctrl_c_stops_the_runs_with_one_line(project, backend):
    text = (project / "dvc.yaml").read_text().replace(
        "p.Path('models/s${item.seed}.bin')", "__import__('time').sleep(120) or p.Path('models/s${item.seed}.bin')")
    (project / "dvc.yaml").write_text(text)
    proc = subprocess.Popen([sys.executable, "pipeline/repro.py", "--jobs", "2", "--no-push", "--backend", backend], cwd=project, env=_env(),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                            preexec_fn=_interruptible)
    deadline = time.time() + 300  # hang guards only: a loaded 2-core machine needs minutes to plan and stop
    log = project / "data" / "logs" / "train_1.log"
    while time.time() < deadline and not (log.exists() and (backend == "local" or "[ray] attempt" in log.read_text())):
        time.sleep(0.2)
    time.sleep(1.0)
    os.killpg(proc.pid, signal.SIGINT)  # what Ctrl-C in a terminal sends to the foreground job
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 130, (out, err)
    assert "Traceback" not in err
    lines = [l for l in err.splitlines() if l.startswith("interrupted:")]
    assert len(lines) == 1 and "run `make repro` again to go on" in lines[0], err
    assert (project / "cheap.txt").exists() and not (project / "summary.txt").exists()
    left = []
    for proc_dir in Path("/proc").iterdir():  # the sleeping "trainings" must be gone
        try:
            if proc_dir.name.isdigit() and b"sleep(120)" in (proc_dir / "cmdline").read_bytes():
                left.append(proc_dir.name)
        except OSError:
            pass
    assert not left, f"training processes left running: {left}"


def test_finished_members_are_recorded_several_per_dvc_call():
    """The runner's Recorder: members finishing while one `dvc commit` runs go into the next call,
    so 8 members take far fewer than 8 calls; every member is recorded exactly once, and a failed
    call reports its members."""
    import threading

    sys.path.insert(0, str(ROOT / "pipeline"))
    from repro import Recorder

    calls, gate = [], threading.Event()

    def commit(batch):
        calls.append(list(batch))
        if len(calls) == 1:
            gate.wait(10)  # the first call is slow: the other members finish meanwhile
        return 0

    rec = Recorder(commit, tries=1, wait_s=0)
    first = threading.Thread(target=rec.add, args=("m0",))
    first.start()
    while not calls:
        time.sleep(0.01)
    others = [threading.Thread(target=rec.add, args=(f"m{i}",)) for i in range(1, 8)]
    for th in others:
        th.start()
    for th in others:
        th.join(10)  # they return at once: the running call's member records them
    gate.set()
    first.join(10)
    assert calls[0] == ["m0"] and len(calls) == 2 and sorted(calls[1]) == [f"m{i}" for i in range(1, 8)], calls
    assert not rec.failed and not rec.pending
    bad = Recorder(lambda batch: 1, tries=2, wait_s=0)
    bad.add("x")
    assert bad.failed == ["x"] and bad.calls == 2


def test_verify_tells_float_drift_from_a_change_in_substance():
    """`make verify`'s account of a differing output: only floats moved (by how much, relative to
    each array's magnitude and absolute), or something else changed (a key, a shape, a count)."""
    import io

    import numpy as np

    sys.path.insert(0, str(ROOT / "pipeline"))
    from repro import numeric_difference

    def js(d):
        return json.dumps(d).encode()

    base = {"collisions": [0, 2], "reward": [-8964.065502, -100.0], "rms": 0.22197, "name": "case1"}
    drift = {**base, "reward": [-8964.065592, -100.0]}
    rel, ab = numeric_difference(js(base), js(drift), ".json")
    assert ab == pytest.approx(9.0e-5, rel=1e-6) and rel == pytest.approx(9.0e-5 / 8964.065592, rel=1e-6)
    assert numeric_difference(js(base), js(base), ".json") == (0.0, 0.0)
    for changed in ({**base, "collisions": [0, 3]}, {**base, "name": "case2"}, {**base, "extra": 1.0},
                    {**base, "reward": [-8964.065502]}, {**base, "collisions": [0.0, 2.0]}):
        assert numeric_difference(js(base), js(changed), ".json") is None, changed

    def npz(**arrays):
        buf = io.BytesIO()
        np.savez(buf, **arrays)
        return buf.getvalue()

    a = npz(x=np.array([1.0, 2.0], np.float32), hits=np.array([1, 0]))
    rel, ab = numeric_difference(a, npz(x=np.array([1.0, 2.0 + 2e-6], np.float32), hits=np.array([1, 0])), ".npz")
    assert 0.0 < rel < 2e-6 and 0.0 < ab < 3e-6
    assert numeric_difference(a, npz(x=np.array([1.0, 2.0], np.float32), hits=np.array([1, 1])), ".npz") is None
    assert numeric_difference(a, npz(x=np.array([1.0, 2.0, 3.0], np.float32), hits=np.array([1, 0])), ".npz") is None
    assert numeric_difference(b"a", b"b", ".txt") is None


def test_verify_leaves_wall_times_out_of_the_comparison():
    """Trainings and Chapter 12's experiments write their wall times beside their outputs; they
    differ on every run, are never hashed, and so are not what verify compares."""
    sys.path.insert(0, str(ROOT / "pipeline"))
    from repro import compared

    changed = ["data/ch12/timings/experiments.json", "data/ch9/timings/", "metrics/ch12.json",
               "data/ch12/eval/drl_s0.json", "dvc.lock", "data/timings.json"]
    assert compared(changed) == ["metrics/ch12.json", "data/ch12/eval/drl_s0.json", "dvc.lock", "data/timings.json"]


def test_population_members_run_seed_major():
    # the parallel jobs start different populations (ch9: per case, ch6: per cost) first; the later
    # members then copy their runs out of a finished population. dvc.yaml marks the stages that
    # train populations (meta population), each a matrix whose last axis is the seed
    sys.path.insert(0, str(ROOT / "pipeline"))
    import repro
    import yaml

    ch6 = ["ch6_train@0-0", "ch6_train@0-1", "ch6_train@50-0", "ch6_train@50-1"]
    assert repro._population_order(ch6) == ["ch6_train@0-0", "ch6_train@50-0", "ch6_train@0-1", "ch6_train@50-1"]
    ch9 = ["ch9_train@case1-0", "ch9_train@case1-1", "ch9_train@case2_random_init-0"]
    assert repro._population_order(ch9) == ["ch9_train@case1-0", "ch9_train@case2_random_init-0", "ch9_train@case1-1"]
    stages = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]
    marked = {name for name, st in stages.items() if (st.get("meta") or {}).get("population")}
    assert marked == {"ch6_train", "ch9_train", "ch10_transfer", "ch10_ex_novo", "ch12_train"}
    assert all(list(stages[name]["matrix"])[-1] == "seed" for name in marked)


def test_independent_matrix_stages_share_the_jobs(tmp_path, monkeypatch):
    # consecutive matrix steps that read none of each other's outputs run as one wave: a job
    # freed by one step's last run starts the other step's runs (Chapter 10: 3 transfer
    # populations beside Table 10.2's 6 on 2 cores), every population before any follower that
    # only copies its run out; a step that reads a wave's outputs, or a single stage, waits for it
    sys.path.insert(0, str(ROOT / "pipeline"))
    import threading

    import repro

    def step(name, members, after=(), parallel=True, population=False):
        return repro.Step(name, members, {m: m for m in members}, parallel, {m: 1.0 for m in members},
                          {m: [] for m in members}, frozenset(after), population)

    t = step("t", ["t@both-0", "t@exp-0", "t@model-0", "t@both-1", "t@exp-1", "t@model-1"], population=True)
    s = step("s", ["s@c5-0", "s@c6-0", "s@c5-1", "s@c6-1"], population=True)
    summary = step("summary", ["summary"], after={"t", "s"}, parallel=False)
    late = step("late", ["late@0"], after={"s"})
    free = step("free", ["free@0", "free@1"])
    assert [[x.name for x in w] for w in repro.waves([t, s, summary, late, free])] == [["t", "s"], ["summary"], ["late", "free"]]
    assert [[x.name for x in w] for w in repro.waves([s, late, free])] == [["s"], ["late", "free"]]
    order = [a for _, a in repro.wave_order([(x, a) for x in (t, s) for a in x.members])]
    assert order == ["t@both-0", "t@exp-0", "t@model-0", "s@c5-0", "s@c6-0", "t@both-1", "t@exp-1", "t@model-1",
                     "s@c5-1", "s@c6-1"]
    assert [a for _, a in repro.wave_order([(t, a) for a in t.members])] == t.members  # one step: as planned
    seeds_only = step("p", repro._population_order(["p@0", "p@1"]), population=True)  # a matrix of seeds alone (ch12_train)
    assert [a for _, a in repro.wave_order([(seeds_only, a) for a in seeds_only.members] + [(s, "s@c5-0")])] == ["p@0", "s@c5-0", "p@1"]
    # single trainings planned first in the wave (ch10_scalability before ch10_transfer) start after
    # the populations' first members, the longest runs, and before the followers that only copy
    single = step("single", ["single@c5-0", "single@c5-1"])
    assert [a for _, a in repro.wave_order([(x, a) for x in (single, t) for a in x.members])] == [
        "t@both-0", "t@exp-0", "t@model-0", "single@c5-0", "single@c5-1", "t@both-1", "t@exp-1", "t@model-1"]

    class Clock:
        """Runs take 0.3 s (t@model-0 1.2 s); records when each starts and ends."""

        def __init__(self):
            self.lock, self.events = threading.Lock(), []

        def run(self, cmd, log_path, outs):
            cmd = cmd if isinstance(cmd, str) else cmd[-1]  # a single stage: dvc repro --single-item <address>
            with self.lock:
                self.events.append(("start", cmd, time.perf_counter()))
            time.sleep(1.2 if cmd == "t@model-0" else 0.3)
            with self.lock:
                self.events.append(("end", cmd, time.perf_counter()))
            return 0

        def stop(self):
            pass

    monkeypatch.chdir(tmp_path)  # the runner's logs and timings go to data/logs here
    clock = Clock()
    runner = repro.Runner([t, s, summary], jobs=2, force=True, backend=clock)
    recorded = []
    runner.recorder = repro.Recorder(commit=lambda batch: recorded.extend(batch) or 0)
    assert runner.run() == []
    assert sorted(recorded) == sorted(t.members + s.members)
    at = {(kind, cmd): when for kind, cmd, when in clock.events}
    assert at[("start", "s@c5-0")] < at[("end", "t@model-0")]  # the other job did not wait for t's last population
    assert at[("start", "summary")] >= max(at[("end", m)] for m in t.members + s.members)
