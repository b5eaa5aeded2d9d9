"""``make repro``: ``dvc repro`` with the expensive matrix stages run in parallel processes.

DVC runs one stage at a time, and parallel ``dvc queue`` workers can fail silently
(architecture.md). So, for each group of independent matrix stages in order (``ch6_train@*``,
``ch6_eval@*``, ``ch9_train@*``, ...), this runner asks DVC which members are out of date,
reproduces the stages outside every group that they depend on (``dvc repro``; e.g. the operator
bags of ``ch12_train@*``), runs the members' own ``cmd`` from dvc.yaml in ``--jobs`` worker
processes, and records each finished one with ``dvc commit`` (which hashes its deps and outs
exactly as ``dvc repro`` would). A final ``dvc repro`` runs the rest and finds the matrix stages up
to date. A failed member stops the run after the others finish, with its log named; members
already committed are kept.

    python pipeline/repro.py [--jobs N] [--dry]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

#: Matrix stages whose members are independent of each other, in dependency order.
PARALLEL_GROUPS = ("ch6_train", "ch6_eval", "ch9_train", "ch9_eval", "ch9_ablation", "ch10_transfer", "ch10_ex_novo",
                   "ch10_scalability", "ch11_eval", "ch12_train", "ch12_test")
LOG_DIR = Path("data/logs")
COMMIT_TRIES = 12


def _stages(group: str) -> list[tuple[str, str]]:
    """(address, resolved cmd) of every member of a matrix stage, from DVC itself."""
    from dvc.repo import Repo

    with Repo() as repo:
        return [(s.addressing, s.cmd) for s in repo.index.stages if s.addressing.startswith(f"{group}@")]


def _upstream(addresses: list[str]) -> list[str]:
    """Stages the members depend on that belong to no parallel group (e.g. ``ch12_operator``,
    which makes the bags ``ch12_train@*`` reads), in DVC's graph."""
    import networkx as nx
    from dvc.repo import Repo

    with Repo() as repo:
        graph = repo.index.graph  # edges run from a stage to the stages it depends on
        up = set()
        for stage in repo.index.stages:
            if stage.addressing in addresses:
                up |= {s.addressing for s in nx.descendants(graph, stage)}
    return sorted(a for a in up if a.split("@")[0] not in PARALLEL_GROUPS)


def _outdated(addresses: list[str]) -> list[str]:
    from dvc.repo import Repo

    with Repo() as repo:
        return [a for a in addresses if repo.status(targets=[a])]


def _population_order(addresses: list[str]) -> list[str]:
    """Members trained in populations (``ch9_train@<case>-<seed>``: one population per case) in
    seed-major order, so that the parallel jobs start different populations and the later members
    copy their runs from a finished one (selfconf.rl.population); other groups keep DVC's order."""
    def seed_major(a: str) -> tuple:
        group, _, item = a.partition("@")
        case, _, seed = item.rpartition("-")
        return (int(seed), case) if group == "ch9_train" and seed.isdigit() else (0, a)

    return sorted(addresses, key=seed_major) if all(a.startswith("ch9_train@") for a in addresses) else addresses


def _run(address: str, cmd: str) -> tuple[str, int, float]:
    LOG_DIR.mkdir(parents=True, exist_ok=True)
    log = LOG_DIR / f"{address.replace('@', '_')}.log"
    t0 = time.perf_counter()
    with open(log, "w") as fh:
        rc = subprocess.run(cmd, shell=True, stdout=fh, stderr=subprocess.STDOUT).returncode
    for _ in range(COMMIT_TRIES if rc == 0 else 0):  # another member may hold DVC's lock briefly
        rc = subprocess.run([sys.executable, "-m", "dvc", "commit", "-f", "-q", address]).returncode
        if rc == 0:
            break
        time.sleep(5)
    return address, rc, time.perf_counter() - t0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--dry", action="store_true", help="list what would run in parallel, run nothing")
    args = ap.parse_args(argv)
    for group in PARALLEL_GROUPS:
        members = dict(_stages(group))
        todo = _population_order(_outdated(list(members)))
        print(f"{group}: {len(todo)} of {len(members)} out of date" + (f", running with {args.jobs} jobs" if todo else ""))
        if args.dry or not todo:
            continue
        before = _upstream(todo)
        if before and subprocess.run([sys.executable, "-m", "dvc", "repro", *before]).returncode:
            print(f"stopping: {', '.join(before)} (needed by {group}) failed", file=sys.stderr)
            return 1
        failed = []
        with ThreadPoolExecutor(max_workers=args.jobs) as pool:  # threads only wait on processes
            for address, rc, secs in pool.map(lambda a: _run(a, members[a]), todo):
                print(f"  {address}: {'done' if rc == 0 else f'FAILED (rc {rc})'} in {secs:.0f} s")
                if rc:
                    failed.append(address)
        if failed:
            logs = ", ".join(str(LOG_DIR / f"{a.replace('@', '_')}.log") for a in failed)
            print(f"stopping: {len(failed)} stage(s) failed; see {logs}", file=sys.stderr)
            return 1
    if args.dry:
        return 0
    return subprocess.run([sys.executable, "-m", "dvc", "repro"]).returncode


if __name__ == "__main__":
    sys.exit(main())
