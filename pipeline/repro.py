"""``make repro`` / ``make verify`` / ``make rebuild``: the DVC pipeline with a plan, its cost, one
progress line, the matrix stages in parallel processes, and a clean stop on Ctrl-C.

Modes:

- ``repro`` (``make repro``): rebuild what is out of date. A stage whose only difference from
  ``dvc.lock`` is missing DVC-cached data (model zips and replay buffers on a fresh clone) counts
  as up to date, as ``dvc repro --allow-missing`` would: a fresh clone with the shipped results is
  a quick check that says every stage matches. A params change reruns the stages it touches.
- ``verify`` (``make verify``): re-derive every stage that does not train (``meta: {training:
  true}`` in dvc.yaml marks those that do) from the shipped policies, then check that ``dvc.lock``
  and every git-tracked output are byte-identical to what was committed.
- ``rebuild`` (``make rebuild``): every stage from scratch.

DVC runs one stage at a time, and parallel ``dvc queue`` workers can fail silently
(architecture.md). So the members of each matrix stage (independent of each other) run their own
``cmd`` from dvc.yaml in ``--jobs`` worker processes and the finished ones are recorded with ``dvc
commit`` (which hashes deps and outs exactly as ``dvc repro`` would), every member finished
meanwhile in the same call (:class:`Recorder`: each DVC call parses and rewrites the whole of
``dvc.lock``, its main cost here); other stages run through
``dvc repro --single-item``. Stages run in dependency order, cheapest ready stage first (so the
Chapter 2 and 5 stages come before hours of training); consecutive matrix stages that read none
of each other's outputs run side by side, their members sharing the jobs (:func:`waves`). Cost estimates come from the wall times
this runner records (``data/logs/stage_seconds.json``), else from the ones measured for the
shipped results (``benchmarks/results/stage_seconds.json``). Every stage's own output goes to
``data/logs/<stage>.log``. A failed member stops the run after the others finish, with its log
named; members already recorded are kept. After ``repro``/``rebuild`` the DVC cache is pushed to
the default remote when one is configured (``.dvc/config``). Where the runs execute is the
backend's business: local processes (default), or Ray tasks on this machine or a cluster
(``--backend ray``, ``pipeline/cluster.py``); either way the driver records them, and dvc.lock's
entries are put in dvc.yaml's order afterwards (:func:`canonical_lock`), so the bytes do not
depend on which run finished first.

Targets (stage names, matrix members or shell patterns: ``ch12_summary``, ``ch6_*``,
``ch9_train@case1-0``) restrict any mode to those stages and what they depend on, as ``dvc repro
<target>`` would (``make repro TARGETS="ch12_summary ch6_summary"``).

    python pipeline/repro.py [--mode repro|verify|rebuild] [--jobs N] [--dry] [--no-push]
                             [--backend local|ray] [--retries N] [TARGET ...]
"""

from __future__ import annotations

import argparse
import heapq
import json
import os
import signal
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

LOG_DIR = Path("data/logs")
#: Wall seconds of each stage (address -> s) measured by this runner on this machine.
LOCAL_TIMES = LOG_DIR / "stage_seconds.json"
#: The same, measured when the shipped results were made (README: the machine).
SHIPPED_TIMES = Path("benchmarks/results/stage_seconds.json")
COMMIT_TRIES = 60


@dataclass
class Step:
    """One unit of the plan: a matrix stage's out-of-date members, or one stage."""

    name: str
    members: list[str]
    cmds: dict[str, str]
    parallel: bool
    seconds: dict[str, float | None] = field(default_factory=dict)
    outs: dict[str, list[str]] = field(default_factory=dict)  # address -> its outputs (paths)
    after: frozenset[str] = frozenset()  # the steps of the plan whose outputs it reads
    population: bool = False  # members train as populations over their seeds (seed-major members)

    def estimate(self, jobs: int) -> float | None:
        known = [s for s in self.seconds.values() if s is not None]
        if len(known) < len(self.members):
            return None
        return sum(known) / (min(jobs, len(known)) if self.parallel else 1)


# ----------------------------------------------------------------------------------------------
# planning


def _group(address: str) -> str:
    return address.split("@")[0]


def _is_training(stage) -> bool:
    return bool((getattr(stage, "meta", None) or {}).get("training"))


def _is_population(stage) -> bool:
    """A matrix stage whose members train as populations over their seeds (selfconf.rl.population)."""
    return bool((getattr(stage, "meta", None) or {}).get("population"))


def _times() -> dict[str, float]:
    out: dict[str, float] = {}
    for path in (SHIPPED_TIMES, LOCAL_TIMES):  # local measurements win
        if path.is_file():
            out.update(json.loads(path.read_text()))
    return out


#: Members finish in parallel threads: one read-modify-write of LOCAL_TIMES at a time.
_TIMES_LOCK = threading.Lock()


def _record_time(address: str, seconds: float) -> None:
    with _TIMES_LOCK:
        LOG_DIR.mkdir(parents=True, exist_ok=True)
        data = json.loads(LOCAL_TIMES.read_text()) if LOCAL_TIMES.is_file() else {}
        data[address] = round(seconds, 1)
        LOCAL_TIMES.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")


def select(targets: list[str], stages: dict, graph) -> set[str]:
    """The addresses ``targets`` name (an address, a matrix stage's name, or a shell pattern of
    either) and every stage they depend on; ValueError naming a target that matches nothing."""
    import fnmatch

    import networkx as nx

    chosen: set[str] = set()
    for t in targets:
        hit = {a for a in stages if fnmatch.fnmatchcase(a, t) or fnmatch.fnmatchcase(_group(a), t)}
        if not hit:
            raise ValueError(f"target {t!r} matches no stage of dvc.yaml (stages: {_some(sorted({_group(a) for a in stages}), 40)})")
        chosen |= hit
    for a in list(chosen):
        chosen |= {s.addressing for s in nx.descendants(graph, stages[a])}  # what it depends on
    return chosen


def plan(mode: str, targets: list[str] | None = None) -> tuple[list[Step], list[str], dict[str, str], list[str]]:
    """The steps ``mode`` runs, in order (with ``targets``: only those stages and their upstream);
    for ``verify`` also the training stages that differ from dvc.lock (then nothing can be
    verified) and the stages left out because an input is not shipped (stage -> the input, or the
    upstream stage left out), and every address in dvc.yaml's order."""
    import networkx as nx
    from dvc.repo import Repo

    with Repo() as repo, repo.lock:
        graph = repo.index.graph  # edges run from a stage to the stages it depends on
        stages = {s.addressing: s for s in repo.index.stages}
        file_order = list(stages)
        order = [s.addressing for s in reversed(list(nx.topological_sort(graph)))]
        if targets:
            scope = select(targets, stages, graph)
            order = [a for a in order if a in scope]
        blocked: list[str] = []
        unshipped: dict[str, str] = {}
        if mode == "rebuild":
            todo = set(order)
        elif mode == "verify":
            blocked = [a for a in order if _is_training(stages[a]) and stages[a].changed(allow_missing=True)]
            todo = {a for a in order if not _is_training(stages[a])}
            unshipped = _unshipped(order, todo, stages, graph)
            todo -= set(unshipped)
        else:
            locked = _locked()
            stale = {a for a in order if a not in locked or stages[a].changed(allow_missing=True)}
            todo = set(stale)
            for a in stale:  # everything downstream reruns once its inputs change
                todo |= {s.addressing for s in nx.ancestors(graph, stages[a])}
            todo &= set(order)  # within the targets' scope
        deps = {a: {s.addressing for s in graph.successors(stages[a])} & todo for a in todo}
        cmds = {a: stages[a].cmd for a in todo}
        outs = {a: [os.path.relpath(o.fs_path) for o in stages[a].outs] for a in todo}
    times = _times()

    units: dict[str, list[str]] = {}  # a matrix stage's members run as one step, in parallel
    for a in order:
        if a in todo:
            units.setdefault(_group(a), []).append(a)
    unit_deps = {u: {_group(d) for m in ms for d in deps[m]} - {u} for u, ms in units.items()}
    for u, ms in units.items():
        inner = {d for m in ms for d in deps[m]} & set(ms)
        assert not inner, f"members of the matrix stage {u} depend on each other ({sorted(inner)}): run them in order"
    steps = {u: Step(u, _population_order(ms) if _is_population(stages[ms[0]]) else ms, {m: cmds[m] for m in ms},
                     "@" in ms[0],
                     {m: times.get(m) for m in ms}, {m: outs[m] for m in ms}, frozenset(unit_deps[u]),
                     _is_population(stages[ms[0]])) for u, ms in units.items()}
    # Kahn's algorithm, cheapest ready step first (unknown cost last, then dvc.yaml order)
    listed = [_group(a) for a in file_order]
    rank = {u: listed.index(u) for u in units}  # dvc.yaml's order
    cost = {u: (s.estimate(1) is None, s.estimate(1) or 0.0, rank[u]) for u, s in steps.items()}
    waiting = {u: set(d) for u, d in unit_deps.items()}
    ready = [(cost[u], u) for u, d in waiting.items() if not d]
    heapq.heapify(ready)
    out: list[Step] = []
    while ready:
        _, u = heapq.heappop(ready)
        out.append(steps[u])
        for v, d in waiting.items():
            if u in d:
                d.discard(u)
                if not d:
                    heapq.heappush(ready, (cost[v], v))
    return out, blocked, unshipped, file_order


def canonical_lock(order: list[str], path: Path = Path("dvc.lock")) -> bool:
    """Put dvc.lock's stages in dvc.yaml's ``order``, each entry's bytes kept; True if it moved any.

    DVC keeps an entry where the stage was first recorded and appends new ones, so the order in
    which parallel runs finish (which a local pool or a Ray cluster decides) would show in the file;
    after this, two runs of the same plan give the same bytes whichever backend ran them."""
    if not path.is_file():
        return False
    lines = path.read_text().splitlines(keepends=True)
    try:
        start = lines.index("stages:\n") + 1
    except ValueError:
        return False
    head, blocks = lines[:start], []
    for line in lines[start:]:
        if line.startswith("  ") and not line.startswith("   "):  # "  <address>:" opens an entry
            blocks.append([line])
        elif blocks:
            blocks[-1].append(line)
        else:
            return False  # not the layout DVC writes: leave it alone
    rank = {a: i for i, a in enumerate(order)}
    name = lambda b: b[0].strip().rstrip(":").strip("'\"")  # noqa: E731
    ordered = sorted(blocks, key=lambda b: (rank.get(name(b), len(rank)), name(b)))
    if ordered == blocks:
        return False
    path.write_text("".join(head + [l for b in ordered for l in b]))
    return True


def _locked() -> set[str]:
    """Addresses recorded in dvc.lock (a stage never run has none, whatever its outputs)."""
    import yaml

    path = Path("dvc.lock")
    if not path.is_file():
        return set()
    return set((yaml.safe_load(path.read_text()) or {}).get("stages", {}))


def _unshipped(order, todo, stages, graph) -> dict[str, str]:
    """Stages of ``todo`` (in topological ``order``) that cannot run from what is in the workspace:
    an input that no stage of ``todo`` makes differs from dvc.lock (a DVC-cached artifact absent
    from a fresh clone), or an upstream stage is itself left out."""
    from dvc.dependency.param import ParamsDependency

    out: dict[str, str] = {}
    for a in order:
        if a not in todo:
            continue
        upstream = [s for s in graph.successors(stages[a]) if s.addressing in todo]
        made = [o.fs_path for s in upstream for o in s.outs]
        left_out = [s.addressing for s in upstream if s.addressing in out]
        if left_out:
            out[a] = f"needs {left_out[0]}"
            continue
        for dep in stages[a].deps:
            if isinstance(dep, ParamsDependency) or dep.fs_path in made or any(dep.fs_path.startswith(m + os.sep) for m in made):
                continue
            if dep.status():
                out[a] = f"{os.path.relpath(dep.fs_path)} is not shipped (DVC cache only)"
                break
    return out


def _population_order(addresses: list[str]) -> list[str]:
    """The members of a matrix stage that trains populations over its seeds (``meta: {population:
    true}`` in dvc.yaml; the seed is the matrix's last axis, ``<stage>@<config>-<seed>``) in
    seed-major order, so that the parallel jobs start different populations and the later members
    copy their runs from a finished one (selfconf.rl.population)."""
    return sorted(addresses, key=lambda a: (_seed(a), a.partition("@")[2].rpartition("-")[0]))


def _seed(address: str) -> int:
    """The seed of a member of a population stage (the matrix's last axis): ``ch9_train@case1-3``
    -> 3, ``ch12_train@1`` -> 1."""
    return int(address.partition("@")[2].rpartition("-")[2])


def waves(steps: list[Step]) -> list[list[Step]]:
    """The plan's steps (in its order) cut into waves that run side by side: consecutive matrix
    steps none of which reads another's outputs. Their members share the jobs, so a step whose
    last population trains alone leaves no job idle while an independent step waits (Chapter 10's
    3 transfer populations beside Table 10.2's 6, on 2 cores). A single stage (``dvc repro
    --single-item``, which holds DVC's lock while it runs) is a wave of its own."""
    out: list[list[Step]] = []
    for step in steps:
        last = out[-1] if out else None
        if last and step.parallel and last[0].parallel and not step.after & {s.name for s in last}:
            last.append(step)
        else:
            out.append([step])
    return out


def wave_order(members: list[tuple[Step, str]]) -> list[tuple[Step, str]]:
    """A wave's members in the order they start: round by round over its steps, round k holding
    each population step's members of its k-th seed (``<stage>@<config>-<seed>``) and round 0
    every member of a step that trains no populations, after the populations: a population's
    first member trains all its seeds, longer than one training of the same budget, so the
    longest runs start first and the single trainings fill the jobs the populations leave free
    (Chapter 10: the 3 transfer populations of 3 start before Case 5's 4 single transfers, instead
    of after them with the last population alone at the end). So the jobs start every population
    of the wave before a member that only waits for its population and copies its run out."""
    steps = {step.name: step for step, _ in members}  # each step once, in the wave's order
    order = {name: i for i, name in enumerate(steps)}
    rounds = {name: {seed: k for k, seed in enumerate(sorted({_seed(m) for m in step.members}))}
              for name, step in steps.items() if step.population}

    def rank(item: tuple[int, tuple[Step, str]]) -> tuple[int, bool, int, int]:
        pos, (step, a) = item
        return (rounds[step.name][_seed(a)] if step.population else 0), not step.population, order[step.name], pos

    return [m for _, m in sorted(enumerate(members), key=rank)]


def _some(items: list[str], n: int) -> str:
    """The first ``n`` of ``items``, comma-separated, with ', ...' when there are more."""
    return ", ".join(items[:n]) + (", ..." if len(items) > n else "")


def _fmt(seconds: float | None) -> str:
    if seconds is None:
        return "?"
    if seconds < 90:
        return f"{seconds:.0f} s"
    return f"{seconds / 60:.0f} min" if seconds < 5400 else f"{seconds / 3600:.1f} h"


def describe(steps: list[Step], jobs: int, mode: str) -> str:
    runs = sum(len(s.members) for s in steps)
    total = [s.estimate(jobs) for s in steps]
    known = sum(t for t in total if t is not None)
    unknown = [s.name for s, t in zip(steps, total) if t is None]
    lines = [f"{mode}: {len(steps)} stage(s), {runs} run(s), with {jobs} job(s); estimated {_fmt(known)}"
             + (f" plus {len(unknown)} stage(s) never timed here" if unknown else "")]
    for i, (s, t) in enumerate(zip(steps, total), 1):
        what = f"{len(s.members)} runs in parallel" if s.parallel and len(s.members) > 1 else f"{len(s.members)} run"
        lines.append(f"  {i:>2}. {s.name:<28} {what:<22} ~{_fmt(t)}")
    lines.append(f"  logs: {LOG_DIR}/<stage>.log")
    return "\n".join(lines)


# ----------------------------------------------------------------------------------------------
# running


class Interrupted(Exception):
    pass


class LocalBackend:
    """Runs commands as processes of this machine (the default backend)."""

    def __init__(self):
        self.children: set[subprocess.Popen] = set()
        self.lock = threading.Lock()
        self.stopping = False

    def describe(self) -> str:
        return f"local processes ({os.cpu_count()} CPU(s) here)"

    def run(self, args: str | list[str], log_path: Path, outs: list[str]) -> int:
        with open(log_path, "w") as log, self.lock:
            if self.stopping:
                return 130
            proc = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
                                    shell=isinstance(args, str))
            self.children.add(proc)
        try:
            return proc.wait()
        finally:
            with self.lock:
                self.children.discard(proc)

    def stop(self) -> None:
        with self.lock:
            self.stopping = True
            for proc in list(self.children):
                try:
                    os.killpg(proc.pid, signal.SIGTERM)
                except ProcessLookupError:
                    pass
        for proc in list(self.children):
            try:
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)

    def close(self) -> None:
        pass


def make_backend(name: str, jobs: int, retries: int):
    """``local`` (processes here) or ``ray`` (pipeline/cluster.py; ``RAY_ADDRESS`` joins a cluster)."""
    if name == "local":
        return LocalBackend()
    try:
        from cluster import RayBackend
    except ImportError as exc:  # ray is the optional `cluster` extra
        raise SystemExit(f"--backend ray needs Ray: make cluster (the `cluster` extra, requirements-cluster.lock): {exc}") from None
    return RayBackend(jobs, retries)


def dvc_commit(addresses: list[str]) -> int:
    """``dvc commit`` of ``addresses`` in one call (one parse and rewrite of dvc.lock)."""
    return subprocess.run([sys.executable, "-m", "dvc", "commit", "-f", "-q", *addresses]).returncode


class Recorder:
    """Records finished matrix members in dvc.lock, several per call of ``commit``: the member that
    finds nobody recording records every member finished so far, and goes on with those that
    finish meanwhile; the others return at once. Only one call runs at a time, so members never
    wait on each other's DVC lock. :attr:`failed` lists the members whose record failed."""

    def __init__(self, commit=dvc_commit, tries: int = COMMIT_TRIES, wait_s: float = 5.0):
        self.commit, self.tries, self.wait_s = commit, tries, wait_s
        self.lock = threading.Lock()
        self.pending: list[str] = []
        self.failed: list[str] = []
        self.calls = 0
        self.stopping = False
        self._busy = False

    def add(self, address: str) -> None:
        """Record ``address`` (its run succeeded), now or within the call that is running."""
        with self.lock:
            self.pending.append(address)
            if self._busy:
                return
            self._busy = True
        while True:
            with self.lock:
                batch, self.pending = self.pending, []
                if not batch:
                    self._busy = False
                    return
            rc = 1
            try:
                for _ in range(self.tries):
                    self.calls += 1
                    rc = self.commit(batch)
                    if rc == 0 or self.stopping:
                        break
                    time.sleep(self.wait_s)
            finally:
                if rc:
                    with self.lock:
                        self.failed.extend(batch)
                        if sys.exc_info()[0] is not None:  # interrupted: leave the others to the next run
                            self._busy = False


class Runner:
    """Runs steps' members through a backend, records them, and shows one progress line."""

    def __init__(self, steps: list[Step], jobs: int, force: bool, backend=None):
        from tqdm import tqdm

        self.steps, self.jobs, self.force = steps, jobs, force
        self.backend = backend or LocalBackend()
        self.recorder = Recorder()
        self.lock = threading.Lock()
        self.stopping = False
        self.done_runs = 0
        self.total_runs = sum(len(s.members) for s in steps)
        known = [t for s in steps for t in s.seconds.values() if t is not None]
        self.default = sorted(known)[len(known) // 2] if known else 60.0
        total = sum(t if t is not None else self.default for s in steps for t in s.seconds.values())
        self.bar = tqdm(total=round(total), unit="s", unit_scale=False, dynamic_ncols=True, smoothing=0.05,
                        bar_format="{desc} |{bar}| ETA {remaining}", file=sys.stderr)

    def run_member(self, step: Step, address: str) -> tuple[str, int]:
        LOG_DIR.mkdir(parents=True, exist_ok=True)
        log_path = LOG_DIR / f"{address.replace('@', '_')}.log"
        t0 = time.perf_counter()
        if step.parallel:
            rc = self.backend.run(step.cmds[address], log_path, step.outs[address])
        else:
            args = [sys.executable, "-m", "dvc", "repro", "--single-item", *(["-f"] if self.force else []), address]
            rc = self.backend.run(args, log_path, step.outs[address])
        secs = time.perf_counter() - t0
        if rc == 0:
            _record_time(address, secs)
        if step.parallel and rc == 0 and not self.stopping:
            self.recorder.add(address)  # in dvc.lock before this future is done (the step waits for all)
        with self.lock:
            self.done_runs += 1
            est = step.seconds.get(address)
            self.bar.update(round(est if est is not None else self.default))
        return address, rc

    def _describe(self, i: int, wave: list[Step]) -> None:
        at = f"{i}" if len(wave) == 1 else f"{i}-{i + len(wave) - 1}"
        names = " + ".join(s.name for s in wave)
        self.bar.set_description_str(f"stage {at}/{len(self.steps)} {names} · runs {self.done_runs}/{self.total_runs}")

    def run(self) -> list[str]:
        """Run every step in order, the steps of a wave (:func:`waves`) side by side; the members
        that failed (the run stops after their wave). Ctrl-C stops the workers' processes and
        raises :class:`Interrupted`."""
        i = 1
        for wave in waves(self.steps):
            members = [(step, a) for step in wave for a in step.members]
            addresses = [a for _, a in members]
            outdated = set(addresses if self.force else _still_outdated(addresses))
            todo = wave_order([(step, a) for step, a in members if a in outdated])
            self._describe(i, wave)
            skipped = [(step, a) for step, a in members if a not in outdated]
            self.done_runs += len(skipped)
            self.bar.update(round(sum(step.seconds[a] if step.seconds[a] is not None else self.default for step, a in skipped)))
            if todo:
                pool = ThreadPoolExecutor(max_workers=self.jobs if wave[0].parallel else 1)  # threads only wait on processes
                futures = [pool.submit(self.run_member, step, a) for step, a in todo]
                try:
                    results = []
                    for f in futures:
                        results.append(f.result())
                        self._describe(i, wave)
                except (KeyboardInterrupt, Interrupted):
                    self.stop()
                    pool.shutdown(wait=True, cancel_futures=True)
                    raise Interrupted from None
                pool.shutdown()
                ran = {a for _, a in todo}
                failed = [a for a, rc in results if rc] + [a for a in self.recorder.failed if a in ran]
                if failed:
                    return failed
            i += len(wave)
        self.bar.set_description_str(f"stage {len(self.steps)}/{len(self.steps)} · runs {self.total_runs}/{self.total_runs}")
        return []

    def stop(self) -> None:
        with self.lock:
            self.stopping = True
        self.recorder.stopping = True
        self.backend.stop()


def _still_outdated(addresses: list[str]) -> list[str]:
    """Members that still differ from dvc.lock (an upstream rerun may have changed nothing)."""
    from dvc.repo import Repo

    with Repo() as repo, repo.lock:
        stages = {s.addressing: s for s in repo.index.stages}
        locked = _locked()
        return [a for a in addresses if a not in locked or stages[a].changed(allow_missing=True)]


def _tracked_changes() -> list[str]:
    """Files that differ from the commit (dvc.lock and git-tracked outputs included), and new ones."""
    out = subprocess.run(["git", "status", "--porcelain"], capture_output=True, text=True, check=True).stdout
    return [line[3:] for line in out.splitlines()]


def compared(paths: list[str]) -> list[str]:
    """Of ``paths``, what verify compares: not the wall times that trainings and Chapter 12's
    experiments write beside their outputs (``data/<chapter>/timings/``), which are never hashed
    and differ on every run."""
    return [p for p in paths if not (p.startswith("data/") and p.split("/")[2:3] == ["timings"])]


def numeric_difference(old: bytes, new: bytes, suffix: str) -> tuple[float, float] | None:
    """How two versions of a JSON or npz output differ: (relative, absolute), the largest
    difference of their floats relative to the largest magnitude of its array (a JSON list of
    floats, an npz array, or a single number; floored at 1e-6) and the largest absolute one, when
    everything else (keys, lengths, shapes, dtypes, integers, booleans, strings, where NaNs are) is
    equal; else None (they differ in substance, or the format is neither)."""
    import io

    import numpy as np

    def floats(a, b) -> tuple[float, float]:
        a, b = np.asarray(a, float), np.asarray(b, float)
        if a.shape != b.shape or not np.array_equal(np.isnan(a), np.isnan(b)):
            raise ValueError
        if a.size == 0:
            return 0.0, 0.0
        a, b = np.nan_to_num(a, nan=0.0), np.nan_to_num(b, nan=0.0)
        diff = float(np.max(np.abs(a - b)))
        return diff / max(float(np.max(np.abs(a))), float(np.max(np.abs(b))), 1e-6), diff

    def worst(pairs) -> tuple[float, float]:
        rel, ab = zip(*pairs) if pairs else ((0.0,), (0.0,))
        return max(rel), max(ab)

    def walk(a, b) -> tuple[float, float]:
        if isinstance(a, dict) or isinstance(b, dict):
            if not (isinstance(a, dict) and isinstance(b, dict)) or a.keys() != b.keys():
                raise ValueError
            return worst([walk(a[k], b[k]) for k in a])
        if isinstance(a, list) or isinstance(b, list):
            if not (isinstance(a, list) and isinstance(b, list)) or len(a) != len(b):
                raise ValueError
            if a and all(type(x) is float for x in a + b):  # a list of floats: one array
                return floats(a, b)
            return worst([walk(x, y) for x, y in zip(a, b)])
        if type(a) is float and type(b) is float:
            return floats(a, b)
        if type(a) is not type(b) or a != b:  # ints, booleans, strings, None; an int that became a float
            raise ValueError
        return 0.0, 0.0

    try:
        if suffix == ".json":
            return walk(json.loads(old), json.loads(new))
        if suffix == ".npz":
            with np.load(io.BytesIO(old)) as fa, np.load(io.BytesIO(new)) as fb:
                if sorted(fa.files) != sorted(fb.files):
                    return None
                pairs = []
                for k in fa.files:
                    x, y = fa[k], fb[k]
                    if x.shape != y.shape or x.dtype != y.dtype:
                        return None
                    if np.issubdtype(x.dtype, np.floating):
                        pairs.append(floats(x, y))
                    elif not np.array_equal(x, y):
                        return None
                return worst(pairs)
    except (ValueError, OSError):
        return None
    return None


def float_drift(paths: list[str]) -> dict[str, tuple[float, float] | None]:
    """:func:`numeric_difference` against the commit (HEAD) of each differing JSON or npz output."""
    out = {}
    for path in paths:
        suffix = Path(path).suffix
        if suffix not in (".json", ".npz") or not Path(path).is_file():
            continue
        old = subprocess.run(["git", "show", f"HEAD:{path}"], capture_output=True)
        if old.returncode == 0:
            out[path] = numeric_difference(old.stdout, Path(path).read_bytes(), suffix)
    return out


def _push() -> None:
    remote = subprocess.run([sys.executable, "-m", "dvc", "remote", "default"], capture_output=True, text=True)
    name = remote.stdout.strip()
    if remote.returncode or not name:
        return
    proc = subprocess.run([sys.executable, "-m", "dvc", "push", "-q"], capture_output=True, text=True)
    print(f"dvc push to '{name}': " + ("done" if proc.returncode == 0 else
                                     f"incomplete (rc {proc.returncode}): {proc.stderr.strip().splitlines()[-1:]}"))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mode", choices=("repro", "verify", "rebuild"), default="repro")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--dry", action="store_true", help="print the plan and its estimated cost, run nothing")
    ap.add_argument("--no-push", action="store_true", help="do not push the DVC cache to the default remote")
    ap.add_argument("--backend", choices=("local", "ray"), default="local",
                    help="where runs execute: local processes, or Ray tasks (RAY_ADDRESS joins a cluster; pipeline/cluster.py)")
    ap.add_argument("--retries", type=int, default=3, help="ray: times a run is retried when its worker dies")
    ap.add_argument("targets", nargs="*", help="stages (names, members or shell patterns) to run with what they need")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    if args.mode == "verify":
        dirty = _tracked_changes()
        if dirty:
            print(f"verify: the working tree differs from the commit before anything ran ({_some(dirty, 5)}); "
                  "commit or restore them first", file=sys.stderr)
            return 1
    try:
        steps, blocked, unshipped, order = plan(args.mode, args.targets)
    except ValueError as exc:
        print(f"{args.mode}: {exc}", file=sys.stderr)
        return 2
    if blocked:
        print(f"verify: {len(blocked)} training stage(s) differ from dvc.lock ({_some(blocked, 4)}): the shipped "
              "policies are not what the code and params train; run `make repro` first", file=sys.stderr)
        return 1
    for a, why in unshipped.items():
        print(f"verify: leaving out {a}: {why}", file=sys.stderr)
    if not steps:
        print(f"every stage matches dvc.lock: nothing to run ({time.perf_counter() - t0:.0f} s)")
        return 0
    print(describe(steps, args.jobs, args.mode), flush=True)
    if args.dry:
        return 0
    backend = make_backend(args.backend, args.jobs, args.retries)
    print(f"backend: {backend.describe()}", flush=True)
    runner = Runner(steps, args.jobs, force=args.mode != "repro", backend=backend)
    try:
        failed = runner.run()
    except (KeyboardInterrupt, Interrupted):
        runner.stop()
        runner.bar.close()
        backend.close()
        canonical_lock(order)
        print(f"\ninterrupted: {runner.done_runs} of {runner.total_runs} runs finished and recorded; "
              f"run `make {args.mode}` again to go on (trainings resume from their last resume point)", file=sys.stderr)
        return 130
    runner.bar.close()
    backend.close()
    canonical_lock(order)
    if failed:
        logs = ", ".join(str(LOG_DIR / f"{a.replace('@', '_')}.log") for a in failed)
        print(f"stopping: {len(failed)} run(s) failed; see {logs}", file=sys.stderr)
        return 1
    print(f"{args.mode}: {runner.total_runs} run(s) done in {_fmt(time.perf_counter() - t0)}")
    if args.mode == "verify":
        changed = compared(_tracked_changes())
        if changed:
            print(f"verify: {len(changed)} output(s) differ from the commit: {_some(changed, 10)} "
                  "(`git diff` shows how)", file=sys.stderr)
            drift = float_drift(changed)
            for path, d in drift.items():
                print(f"  {path}: " + ("differs in substance (keys, shapes, integers or text)" if d is None else
                                       f"only floats differ, by at most {d[0]:.1e} of their array's magnitude "
                                       f"({d[1]:.1e} absolute)"), file=sys.stderr)
            outputs = [c for c in changed if c != "dvc.lock"]
            if drift and set(drift) == set(outputs) and None not in drift.values():
                print("verify: every differing number is a float that moved, no count or shape: the "
                      "float kernels of another kind of CPU than the one that made them (docs/architecture.md, "
                      "Determinism)", file=sys.stderr)
            return 1
        print(f"verify: dvc.lock and the tracked outputs of {runner.total_runs} re-derived run(s) are "
              "byte-identical to the commit" + (f"; {len(unshipped)} stage(s) left out (above)" if unshipped else ""))
        if unshipped:
            return 1
    elif not args.no_push:
        _push()
    return 0


if __name__ == "__main__":
    sys.exit(main())
