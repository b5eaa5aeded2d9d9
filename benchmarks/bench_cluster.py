"""The pipeline runner's two backends side by side: the smoke matrix on local processes and on a
local Ray (pipeline/cluster.py), in one run, so the ratio shows what Ray costs per task here.

A copy of the checkout gets the smoke params (tests/smoke_overrides.yaml); then, alternating the
backends ``--repeats`` times so that machine load hits both alike, ``make rebuild``'s runner
reruns the targets (default: Chapter 6's trainings and evaluations, the smoke matrix) with
``--jobs`` jobs. Reported: the wall time of each backend (median), their ratio, Ray's overhead per
task ((ray - local) / runs) and the time to start the local Ray (included in the Ray wall time),
and whether both gave the same dvc.lock.

    .venv/bin/python benchmarks/bench_cluster.py [--targets ch6_eval] [--jobs 2] [--repeats 2]

Writes ``benchmarks/results/cluster.json``. About 5 minutes here.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results" / "cluster.json"
sys.path.insert(0, str(ROOT / "tests"))
from conftest import smoke_params_dict  # noqa: E402  (the smoke params, one home)
from test_pipeline_dvc import _copy_repo  # noqa: E402  (the checkout copy the smoke test makes)


def _run(repo: Path, backend: str, jobs: int, targets: list[str]) -> tuple[float, int, str]:
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}",
               OMP_NUM_THREADS="1", SOURCE_DATE_EPOCH="0", MPLBACKEND="Agg", MUJOCO_GL="disable")
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "pipeline/repro.py", "--mode", "rebuild", "--jobs", str(jobs), "--no-push",
                           "--backend", backend, *targets], cwd=repo, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if proc.returncode:
        raise SystemExit(f"{backend} backend failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
    runs = int(re.search(r"(\d+) run\(s\), with", proc.stdout).group(1))
    return wall, runs, (repo / "dvc.lock").read_text()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--targets", nargs="+", default=["ch6_eval"])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=2)
    args = ap.parse_args(argv)
    import ray

    t0 = time.perf_counter()
    ray.init(num_cpus=args.jobs, include_dashboard=False, log_to_driver=False)
    ray_start = time.perf_counter() - t0
    ray.shutdown()
    with tempfile.TemporaryDirectory() as tmp:
        repo = _copy_repo(Path(tmp), smoke_params_dict())
        walls: dict[str, list[float]] = {"local": [], "ray": []}
        locks: dict[str, str] = {}
        for _ in range(args.repeats):
            for backend in ("local", "ray"):
                wall, runs, locks[backend] = _run(repo, backend, args.jobs, args.targets)
                walls[backend].append(wall)
                print(f"{backend:>5}: {runs} runs in {wall:.1f} s")
    local, on_ray = statistics.median(walls["local"]), statistics.median(walls["ray"])
    out = {"targets": args.targets, "jobs": args.jobs, "runs": runs, "repeats": args.repeats,
           "local_s": round(local, 2), "ray_s": round(on_ray, 2), "ray_over_local": round(on_ray / local, 3),
           "ray_overhead_per_task_s": round((on_ray - local) / runs, 2), "ray_start_s": round(ray_start, 2),
           "same_dvc_lock": locks["local"] == locks["ray"]}
    print(f"local {local:.1f} s, ray {on_ray:.1f} s: ratio {out['ray_over_local']}, Ray's overhead "
          f"{out['ray_overhead_per_task_s']} s per task ({runs} tasks; starting a local Ray {ray_start:.1f} s); "
          f"same dvc.lock: {out['same_dvc_lock']}")
    RESULTS.write_text(json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
