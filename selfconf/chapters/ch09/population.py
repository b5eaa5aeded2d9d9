"""Per-run DVC stages trained as populations: each matrix member (one case and seed) is trained as
part of its case's population (every seed of ``ch9.seeds`` in one ``NAF(n_members=K)``).

The population's artifacts live in a cache folder (``<data_dir>/ch9/.population/<case>/``, not a
DVC output): the first member whose stage runs trains the whole population there, every member
copies its own artifacts out. So ``dvc repro``, ``dvc repro -f`` and ``make repro``'s parallel
members give the same bytes whichever member runs first, and a population is trained once. A
cache whose population key (the hash of every member's configuration) differs is trained again;
an interrupted population resumes from the cache's ``.resume``. A file lock keeps two members
from training the same population at once.
"""

from __future__ import annotations

import fcntl
import json
import shutil
from contextlib import contextmanager
from pathlib import Path

from selfconf.chapters.ch09.specs import run_spec
from selfconf.config import Ch9Cfg
from selfconf.rl.runs import population_key, train_together
from selfconf.rl.training import RunPaths

#: The cache's marker of a finished population (its key).
COMPLETE = "complete.json"


@contextmanager
def _locked(folder: Path):
    folder.mkdir(parents=True, exist_ok=True)
    with open(folder / ".lock", "w") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def _copy_tree(src: Path, dst: Path) -> None:
    shutil.rmtree(dst, ignore_errors=True)
    shutil.copytree(src, dst)


def train_ch9_member(cfg: Ch9Cfg, case: str, seed: int, data_dir, *, save_checkpoints: bool = False,
                     progress: bool = True) -> RunPaths:
    """Chapter 9's run (``case``, ``seed``), trained in the population of ``case`` over
    ``cfg.seeds`` (a population of one is the single agent of :func:`selfconf.rl.runs.train`);
    its artifacts are written to its :class:`RunPaths` as a single run's."""
    if case not in cfg.cases:
        raise KeyError(f"unknown case {case!r}; params.yaml ch9.cases has {sorted(cfg.cases)}")
    seeds = list(cfg.seeds)
    if seed not in seeds:
        raise KeyError(f"seed {seed} is not one of ch9.seeds {seeds}")
    cache = Path(data_dir) / "ch9" / ".population" / case
    specs = [run_spec(cfg, RunPaths(Path(data_dir), case, s)) for s in seeds]
    key = population_key(specs)

    def member_dir(s: int) -> Path:
        return cache / "runs" / f"{case}_s{s}"

    with _locked(cache):
        done = cache / COMPLETE
        if not (done.exists() and json.loads(done.read_text()).get("key") == key):
            done.unlink(missing_ok=True)
            shutil.rmtree(cache / "runs", ignore_errors=True)
            members = [spec.member(member_dir(spec.seed) / "train", member_dir(spec.seed) / "models",
                                   save_checkpoints=save_checkpoints) for spec in specs]
            train_together(specs, cache / ".resume", members, progress=progress, desc=f"{case} seeds {seeds}")
            done.write_text(json.dumps({"key": key, "seeds": seeds}))
        paths = RunPaths(Path(data_dir), case, seed)
        _copy_tree(member_dir(seed) / "train", paths.train)
        _copy_tree(member_dir(seed) / "models", paths.models)
    return paths
