"""Every benchmark script of ``make bench`` runs end to end at a tiny budget on the repository's
params.yaml, and prints its ratio against the baseline it measures in the same run.

A params change that breaks a benchmark fails here rather than in ``make bench`` (``bench_env.py``
drew actions from the joints' speed limits after ``ch9.env.action_bound`` became 1 rad/s, and the
task refused them). The scripts run in a copy of ``benchmarks/`` so their result files under
``benchmarks/results/`` are written there, never over the committed ones. Not here:
``bench_cluster.py`` (the smoke matrix through Ray twice: ``test_cluster`` runs that backend) and
the pfrl peer of ``bench_naf_peers.py`` (an optional extra).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: script -> (tiny-budget arguments, a line fragment its report must print)
RUNS = {
    "bench_ism_core.py": (["--repeat", "1", "--plain-steps", "500"], "ratio compiled / plain"),
    "bench_env.py": (["--steps", "400", "--repeat", "1"], "ratio to raw"),
    "bench_switching_env.py": (["--episodes", "1"], "ratio environment / kernel"),
    "bench_mpc.py": (["--steps", "10"], "ratio MPC / DRL"),
    "bench_hybrid.py": (["--problems", "2"], "ratio"),
    "bench_population.py": (["--k", "1", "2", "--steps", "30"], "update x K=1"),
    "bench_ch9_matrix.py": (["--episodes", "1", "--cases", "case1", "case4", "--tail", "1"], "ratio wall case / balanced"),
    "bench_transfer_time.py": (["--episodes", "1", "--seeds", "0", "--fill", "500"], "time ratio experience / ex novo"),
    "bench_naf_pendulum.py": (["--seeds", "0", "--steps", "300"], "env steps / s"),
    "bench_naf_peers.py": (["--only", "pendulum", "NAF", "TD3", "--pendulum-steps", "300", "--seeds", "0",
                            "--eval-episodes", "1"], "TD3"),
}


@pytest.fixture(scope="module")
def tree(tmp_path_factory) -> Path:
    """benchmarks/ and params.yaml copied, the library and the shipped data linked."""
    root = tmp_path_factory.mktemp("bench_tree")
    shutil.copytree(ROOT / "benchmarks", root / "benchmarks", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy2(ROOT / "params.yaml", root / "params.yaml")
    for name in ("selfconf", "data"):
        (root / name).symlink_to(ROOT / name, target_is_directory=True)
    return root


def test_every_make_bench_script_is_covered():
    make = (ROOT / "Makefile").read_text()
    listed = {Path(w).name for w in make.split() if w.startswith("benchmarks/bench_")}
    assert listed - {"bench_cluster.py"} == set(RUNS)


@pytest.mark.parametrize("script", sorted(RUNS))
def test_benchmark_runs_at_a_tiny_budget(tree: Path, script: str):
    args, expect = RUNS[script]
    if script == "bench_naf_peers.py":
        args = [*args, "--out", str(tree / "naf_peers.json")]
    committed = {p.name: p.read_bytes() for p in (ROOT / "benchmarks" / "results").iterdir()}
    env = {**os.environ, "OMP_NUM_THREADS": "1", "MUJOCO_GL": "disable", "MPLBACKEND": "Agg"}
    res = subprocess.run([sys.executable, f"benchmarks/{script}", *args], cwd=tree, env=env,
                         capture_output=True, text=True, timeout=900)
    assert res.returncode == 0, f"{script} failed:\n{res.stdout[-2000:]}\n{res.stderr[-4000:]}"
    assert expect in res.stdout, res.stdout[-2000:]
    assert {p.name: p.read_bytes() for p in (ROOT / "benchmarks" / "results").iterdir()} == committed


def _bench_module(name: str):
    import importlib.util

    spec = importlib.util.spec_from_file_location(name, ROOT / "benchmarks" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("n_cases,n_seeds,jobs", [(6, 5, 2), (2, 5, 2), (3, 3, 4), (7, 1, 3), (1, 2, 5)])
def test_ch9_matrix_groupings_cover_every_run_once(n_cases: int, n_seeds: int, jobs: int):
    """bench_ch9_matrix: ``case`` is one population per case over its seeds; ``balanced`` is at
    most ``jobs`` populations whose sizes differ by at most one; both hold every run exactly once."""
    groups = _bench_module("bench_ch9_matrix").groups
    cases, seeds = [f"c{i}" for i in range(n_cases)], list(range(n_seeds))
    runs = [(c, s) for c in cases for s in seeds]
    by_case = groups(cases, seeds, "case", jobs)
    assert by_case == [[(c, s) for s in seeds] for c in cases]
    balanced = groups(cases, seeds, "balanced", jobs)
    assert sorted(r for p in balanced for r in p) == sorted(runs)
    assert len(balanced) == min(jobs, len(runs))
    assert max(map(len, balanced)) - min(map(len, balanced)) <= 1


def _tails_doc(seeds, tail=50, **per_label):
    return {"seeds": seeds, "tail": tail, "tail_per_seed": {"case4": per_label}}


def test_compare_ch9_tails_pools_seeds_and_ranks_the_groupings():
    """compare_ch9_tails: ``case`` and committed runs pool as the shared-generator group, a seed
    measured twice counted once (the committed run kept), ``balanced`` as member streams; the rank
    test separates two groups whose every seed differs and not two drawn from one set."""
    mod = _bench_module("compare_ch9_tails")
    docs = [_tails_doc([0, 1, 2], balanced=[[-20.0, 2], [-21.0, 4], [-22.0, 3]],
                       committed=[[-10.0, 1], [-11.0, 2], [-12.0, 3]]),
            _tails_doc([2, 3, 4], case=[[-99.0, 0], [-13.0, 4], [-14.0, 5]]),
            _tails_doc([3, 4, 5], balanced=[[-23.0, 1], [-24.0, 5], [-25.0, 3]])]
    groups = mod.pool(docs, "case4")
    assert groups["shared"] == {0: (-10.0, 1), 1: (-11.0, 2), 2: (-12.0, 3), 3: (-13.0, 4), 4: (-14.0, 5)}
    assert sorted(groups["member streams"]) == [0, 1, 2, 3, 4, 5]
    result = mod.compare(groups)
    assert result["groups"]["shared"]["worst"] == [-14.0, 5]
    assert result["mann_whitney_p"]["return"] < 0.01  # every member-streams seed is worse
    assert result["mann_whitney_p"]["collisions"] > 0.05  # 1..5 against 1..5: one distribution
    with pytest.raises(ValueError, match="tails differ"):
        mod.pool([docs[0], _tails_doc([7], tail=20, case=[[-1.0, 0]])], "case4")


def test_compare_ch9_tails_since_keeps_each_groups_later_seeds(capsys):
    """``--since shared:2 streams:4``: each group's seeds from its own first seed on; a group not
    named keeps all; a malformed or unknown group is an error naming the expected form."""
    mod = _bench_module("compare_ch9_tails")
    groups = {"shared": {0: (-1.0, 0), 2: (-2.0, 1), 3: (-3.0, 2)}, "member streams": {1: (-4.0, 0), 4: (-5.0, 1)}}
    first = mod.parse_since(["shared:2", "streams:4"])
    assert first == {"shared": 2, "member streams": 4}
    assert mod.since(groups, first) == {"shared": {2: (-2.0, 1), 3: (-3.0, 2)}, "member streams": {4: (-5.0, 1)}}
    assert mod.since(groups, {"shared": 3})["member streams"] == groups["member streams"]
    for bad in (["shared=2"], ["both:3"], ["streams:x"]):
        with pytest.raises(ValueError, match="GROUP:SEED"):
            mod.parse_since(bad)
    with pytest.raises(SystemExit):
        mod.main(["unused.json", "--since", "streams"])
    assert "expected GROUP:SEED" in capsys.readouterr().err


def test_compare_ch9_tails_reads_the_committed_case4_results(capsys):
    """The per-seed Case 4 comparison the README cites, recomputed from the committed files."""
    files = sorted((ROOT / "benchmarks" / "results").glob("ch9_case4_*.json"))
    assert files, "benchmarks/results/ch9_case4_*.json: the per-seed Case 4 runs are committed"
    mod = _bench_module("compare_ch9_tails")
    mod.main([str(f) for f in files])
    out = capsys.readouterr().out
    assert "member streams  n = " in out and "Mann-Whitney U, two-sided" in out
    quoted = out.split("Mann-Whitney U, two-sided: return ")[1].split(",")[0]  # "p = 0.0xx"
    assert f"Returns {quoted}," in (ROOT / "README.md").read_text(), f"README does not quote {quoted}"
    # the seeds trained after the question arose (shared from 15, member streams from 23 on)
    mod.main([str(f) for f in files] + ["--since", "shared:15", "streams:23"])
    fresh = float(capsys.readouterr().out.split("two-sided: return p = ")[1].split(",")[0])
    assert f"returns p = {fresh:.2f}," in (ROOT / "README.md").read_text(), f"README does not quote p = {fresh:.2f}"
