"""End to end: the smoke configuration of the whole DVC pipeline, run in a temporary copy.

`make repro`'s runner on the local backend (parallel matrix stages + `dvc commit`), then the same
runner rebuilding everything as Ray tasks (`--backend ray`, a local Ray of 2 CPUs started by the
runner), must give byte-identical dvc.lock, metrics, figures and thesis_tables.md; a plain
`dvc repro` afterwards must rerun nothing (the runner's records are DVC's own; that the runner
equals a serial `dvc repro -f` is checked on a tiny project in test_repro_runner). Also checks that
a bad params.yaml stops the pipeline before any output is written.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from conftest import ROOT, smoke_params_dict

pytestmark = pytest.mark.integration

GENERATED = ("figures", "metrics", "data/ch5", "data/ch6", "data/ch9", "data/ch9_ablation", "data/ch10", "data/ch11", "data/ch12", "data/ch13",
             "thesis_tables.md", "dvc.lock")


def _env() -> dict:
    env = dict(os.environ)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    env.update(OMP_NUM_THREADS="1", SOURCE_DATE_EPOCH="0", MPLBACKEND="Agg")
    return env


def _run(args, cwd, check=True):
    proc = subprocess.run(args, cwd=cwd, env=_env(), capture_output=True, text=True)
    if check and proc.returncode != 0:
        raise AssertionError(f"{' '.join(args)} failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
    return proc


def _copy_repo(dest: Path, params: dict) -> Path:
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT,
                           capture_output=True, text=True, check=True).stdout.split()
    for rel in files:
        if rel.startswith(GENERATED) or not (ROOT / rel).is_file():
            continue
        (dest / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / rel, dest / rel)
    (dest / "params.yaml").write_text(yaml.safe_dump(params, sort_keys=False))
    _run(["git", "init", "-q"], dest)
    return dest


def _outputs(root: Path) -> dict[str, bytes]:
    out = {}
    for name in ("dvc.lock", "thesis_tables.md"):
        out[name] = (root / name).read_bytes()
    for folder in ("figures", "metrics"):
        for p in sorted((root / folder).glob("*")):
            out[f"{folder}/{p.name}"] = p.read_bytes()
    return out


@pytest.fixture(scope="module")
def smoke_repo(tmp_path_factory):
    repo = _copy_repo(tmp_path_factory.mktemp("smoke"), smoke_params_dict())
    # what `make repro` runs: matrix stages in parallel processes, recorded by `dvc commit`
    _run([sys.executable, "pipeline/repro.py", "--jobs", "2"], repo)
    return repo


def test_smoke_pipeline_is_deterministic_and_cached(smoke_repo):
    first = _outputs(smoke_repo)
    assert any(k.startswith("figures/fig_5_") for k in first)
    ray = _run([sys.executable, "pipeline/repro.py", "--mode", "rebuild", "--backend", "ray", "--jobs", "2",
                "--no-push"], smoke_repo)
    assert "backend: ray: 1 node(s), 2 CPU(s) (local)" in ray.stdout, ray.stdout
    second = _outputs(smoke_repo)
    assert first.keys() == second.keys()
    changed = [k for k in first if first[k] != second[k]]
    assert not changed, f"outputs differ between the local and the Ray backend with the same params: {changed}"
    third = _run([sys.executable, "-m", "dvc", "repro"], smoke_repo)
    assert "Running stage" not in third.stdout, third.stdout
    status = _run([sys.executable, "-m", "dvc", "status"], smoke_repo)
    assert "up to date" in status.stdout, status.stdout


def test_smoke_verify_rederives_the_committed_results(smoke_repo):
    """`make verify` on the real stages: the smoke run's outputs committed, Chapter 9's tests and
    summary (downstream of its trainings, which are kept) and Chapter 2 re-derived, every byte as
    committed (test_repro_runner shows on a tiny project that a differing output is named)."""
    git = ["git", "-c", "user.name=smoke", "-c", "user.email=smoke@localhost"]
    _run([*git, "add", "-A"], smoke_repo)
    _run([*git, "commit", "-q", "-m", "smoke run"], smoke_repo)
    verify = [sys.executable, "pipeline/repro.py", "--mode", "verify", "--jobs", "2", "ch2_trajectories", "ch9_summary"]
    out = _run(verify, smoke_repo)
    planned = re.findall(r"^\s+\d+\. (\S+)", out.stdout, re.M)
    assert set(planned) == {"ch2_trajectories", "ch9_eval", "ch9_summary"}, out.stdout
    assert "byte-identical to the commit" in out.stdout, out.stdout


def test_smoke_report_judges_chapter_5(smoke_repo):
    text = (smoke_repo / "thesis_tables.md").read_text()
    for claim in ("C2.traj", "C5.smc", "C5.vga", "C5.switch", "C5.4", "C5.5", "C5.6"):
        line = next(l for l in text.splitlines() if l.startswith(f"| {claim} |"))
        assert "not yet run" not in line, line


def test_smoke_report_judges_chapter_9(smoke_repo):
    text = (smoke_repo / "thesis_tables.md").read_text()
    for claim in ("C3.naf", "C9.learn", "C9.2", "C9.8", "C9.9"):
        line = next(l for l in text.splitlines() if l.startswith(f"| {claim} |"))
        assert "not yet run" not in line, line
    assert "### Table 9.2" in text and "| case4 |" in text
    for number in ("9_1", "9_2", "9_4", "9_5", "9_6", "9_7", "9_8", "9_9", "9_10"):
        assert (smoke_repo / "figures" / f"fig_{number}.png").stat().st_size > 1000, number
    # the artifacts users open with the library
    from selfconf.cli import inspect

    run = smoke_repo / "data" / "ch9"
    assert "transitions: 60 of capacity" in "\n".join(inspect(run / "models" / "case4_s0" / "replay_buffer.pkl"))
    assert "trained steps: 60" in "\n".join(inspect(run / "models" / "case4_s0" / "model.zip"))


def test_smoke_ablation_of_chapter_9(smoke_repo):
    text = (smoke_repo / "thesis_tables.md").read_text()
    section = text.split("## Chapter 9 ablation: why the agent collides")[1].split("\n## ")[0]
    for variant in ("today", "bound", "bound_height", "bound_height_contacts"):
        assert f"| {variant} (" in section, variant
    assert "The ablation supports `" in section
    assert (smoke_repo / "figures" / "fig_9_ablation.png").stat().st_size > 1000
    rows = yaml.safe_load((smoke_repo / "data/ch9_ablation/bound/train/case1_s0/episodes.json").read_text())["episodes"]
    assert "mu_saturated" in rows[-1] and "p_trace" in rows[-1]  # the learner's diagnostics are logged


def test_smoke_report_judges_chapter_6(smoke_repo):
    text = (smoke_repo / "thesis_tables.md").read_text()
    for claim in ("C6.cost", "C6.learn"):
        line = next(l for l in text.splitlines() if l.startswith(f"| {claim} |"))
        assert "not yet run" not in line, line
    assert "## Chapter 6: the DRL switching block" in text and "| 50 |" in text
    for number in ("6_3", "6_4", "6_5", "6_6", "6_sweep"):
        assert (smoke_repo / "figures" / f"fig_{number}.png").stat().st_size > 1000, number
    from selfconf.cli import inspect

    run = smoke_repo / "data" / "ch6"
    assert "transitions: 297 of capacity" in "\n".join(inspect(run / "models" / "cost50_s0" / "replay_buffer.pkl"))
    assert "cost 50.0, seed 0, 3 episodes" in "\n".join(inspect(run / "train" / "cost50_s0" / "episodes.json"))


def test_smoke_report_judges_chapter_10(smoke_repo):
    text = (smoke_repo / "thesis_tables.md").read_text()
    for claim in ("C10.1", "C10.2"):
        line = next(l for l in text.splitlines() if l.startswith(f"| {claim} |"))
        assert "not yet run" not in line, line
    assert "### Table 10.1" in text and "| experience |" in text
    assert "### Table 10.2" in text and "| case7 (from case2) |" in text
    for number in ("10_2", "10_3", "10_4", "10_5", "10_6", "10_7"):
        assert (smoke_repo / "figures" / f"fig_{number}.png").stat().st_size > 1000, number
    from selfconf.cli import inspect

    buf = smoke_repo / "data" / "ch10" / "models" / "case4_from_case3_experience_s0" / "replay_buffer.pkl"
    assert "transitions: 120 of capacity 2000" in "\n".join(inspect(buf))  # 60 transferred + 60 own


def test_smoke_report_judges_chapter_12(smoke_repo):
    text = (smoke_repo / "thesis_tables.md").read_text()
    for claim in ("C12.train", "C12.test", "C12.2", "C12.3"):
        line = next(l for l in text.splitlines() if l.startswith(f"| {claim} |"))
        assert "not yet run" not in line, line
    assert "### Table 12.2" in text and "| MPC |" in text
    assert "### Table 12.3" in text and "DRL real-time" in text
    for number in ("12_3", "12_4", "12_5", "12_6", "12_7"):
        assert (smoke_repo / "figures" / f"fig_{number}.png").stat().st_size > 1000, number
    from selfconf.chapters.ch12.bags import read_set
    from selfconf.config import load_params

    p = load_params(smoke_repo / "params.yaml").ch12
    data = smoke_repo / "data" / "ch12"
    assert len(read_set(data / "operator" / "test", p.operator)) == 3
    recorded = read_set(data / "experiments" / "set1_recorded", p.operator)  # what the live DRL run received
    assert len(recorded) == 2 and recorded[0].shape == (60, 3)


def test_smoke_report_judges_chapter_11(smoke_repo):
    text = (smoke_repo / "thesis_tables.md").read_text()
    for claim in ("C11.A", "C11.B", "C11.C", "C11.jitter", "C11.weld", "C11.apf", "C11.plan"):
        line = next(l for l in text.splitlines() if l.startswith(f"| {claim} |"))
        assert "not yet run" not in line, line
    assert "## Chapter 11" in text and "| C | hybrid |" in text
    for number in ("11_1", "11_2", "11_3", "11_4", "11_5", "11_7", "11_8"):
        assert (smoke_repo / "figures" / f"fig_{number}.png").stat().st_size > 1000, number
    import numpy as np

    from selfconf.chapters.ch11.protocol import load_results
    from selfconf.config import load_params

    for shard in (0, 1):  # one repetition per shard, run as separate ch11_eval members
        with np.load(smoke_repo / "data" / "ch11" / "eval" / "C_hybrid" / f"shard{shard}.npz") as z:
            assert list(z["reps"]) == [shard] and z["i_t"].shape == (1, 4)
    p = load_params(smoke_repo / "params.yaml")
    p = p.model_copy(update={"data_dir": str(smoke_repo / p.data_dir)})
    z = load_results(p, "C", "hybrid")
    assert z["i_t"].shape == (2, 4) and z["targets"].shape == (4, 3)  # n_reps x the 2 x 2 grid
    assert (smoke_repo / "data" / "ch11" / "train" / "case_c_s0" / "weights.npz").exists()


def test_smoke_report_judges_chapter_13(smoke_repo):
    text = (smoke_repo / "thesis_tables.md").read_text()
    for claim in ("C13.train", "C13.weld", "C13.replay"):
        line = next(l for l in text.splitlines() if l.startswith(f"| {claim} |"))
        assert "not yet run" not in line, line
    for number in ("13_7", "13_8", "13_9"):
        assert (smoke_repo / "figures" / f"fig_{number}.png").stat().st_size > 1000, number
    from selfconf.config import load_params
    from selfconf.replay.bags import read_joint_states

    p = load_params(smoke_repo / "params.yaml").ch13
    replay = smoke_repo / "data" / "ch13" / "replay"
    t, q = read_joint_states(replay / "real", p.replay.real_topic)  # the emulator's side, over TCP
    tv, qv = read_joint_states(replay / "virtual", p.replay.virtual_topic)
    assert len(tv) == p.weld.n_steps + 1 and len(t) > len(tv) and q.shape[1] == 6


def test_bad_params_stop_before_any_output(tmp_path):
    params = smoke_params_dict()
    params["ch5"]["comau"]["control"]["dec"]["K_P"][1] = -1.0
    params["ch5"]["vga"]["control"]["switching"]["T_dw"] = 0.0
    params["ch2"]["cubic"]["q_f_deg"] = float("nan")  # non-finite values (issue 17), as .nan/.inf in YAML
    params["ch9"]["env"]["control_dt"] = float("inf")
    repo = _copy_repo(tmp_path, params)
    assert ".inf" in (repo / "params.yaml").read_text()
    proc = _run([sys.executable, "-m", "dvc", "repro"], repo, check=False)
    assert proc.returncode != 0
    log = proc.stdout + proc.stderr
    # the first stage to run stops on the whole file, every bad key named in one message
    for key in ("ch5.comau.control.dec.K_P.1", "ch5.vga.control.switching.T_dw", "ch2.cubic.q_f_deg",
                "ch9.env.control_dt: Input should be a finite number"):
        assert key in log, log
    assert "OverflowError" not in log and "Traceback" not in log, log
    assert not (repo / "metrics").exists() or not any((repo / "metrics").iterdir())
