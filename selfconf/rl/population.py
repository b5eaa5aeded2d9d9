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
import hashlib
import json
import shutil
from contextlib import contextmanager
from pathlib import Path

from selfconf.config import Ch9Cfg
from selfconf.rl.training import Member, ReachingStats, RunPaths, config_key, make_gym, make_naf, train_population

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


def population_key(cfg: Ch9Cfg, case: str, seeds: list[int]) -> str:
    """Hash of the members' configurations, in population order."""
    return hashlib.sha256("|".join(config_key(cfg, case, s) for s in seeds).encode()).hexdigest()[:16]


def _copy_tree(src: Path, dst: Path) -> None:
    shutil.rmtree(dst, ignore_errors=True)
    shutil.copytree(src, dst)


def train_ch9_member(cfg: Ch9Cfg, case: str, seed: int, data_dir, *, save_checkpoints: bool = False,
                     progress: bool = True) -> RunPaths:
    """Chapter 9's run (``case``, ``seed``), trained in the population of ``case`` over
    ``cfg.seeds`` (a population of one is the single agent of :func:`selfconf.rl.training.train`);
    its artifacts are written to its :class:`RunPaths` as a single run's."""
    if case not in cfg.cases:
        raise KeyError(f"unknown case {case!r}; params.yaml ch9.cases has {sorted(cfg.cases)}")
    seeds = list(cfg.seeds)
    if seed not in seeds:
        raise KeyError(f"seed {seed} is not one of ch9.seeds {seeds}")
    cache = Path(data_dir) / "ch9" / ".population" / case
    key = population_key(cfg, case, seeds)

    def member_dir(s: int) -> Path:
        return cache / "runs" / f"{case}_s{s}"

    with _locked(cache):
        done = cache / COMPLETE
        if not (done.exists() and json.loads(done.read_text()).get("key") == key):
            done.unlink(missing_ok=True)
            shutil.rmtree(cache / "runs", ignore_errors=True)
            members = [Member(make_gym(cfg, cfg.cases[case], s), s, member_dir(s) / "train", member_dir(s) / "models",
                              {"case": case, "seed": s}, ReachingStats(), save_checkpoints,
                              RunPaths(Path(data_dir), case, s).timings) for s in seeds]
            train_population(members, lambda vec: make_naf(cfg.naf, vec, seeds[0],
                                                           member_seeds=seeds if len(seeds) > 1 else None),
                             key, episodes=cfg.episodes, n_steps=cfg.env.n_steps, work_dir=cache / ".resume",
                             checkpoint_every=cfg.eval.checkpoint_every, resume_every=cfg.resume_every,
                             progress=progress, desc=f"{case} seeds {seeds}")
            done.write_text(json.dumps({"key": key, "seeds": seeds}))
        paths = RunPaths(Path(data_dir), case, seed)
        _copy_tree(member_dir(seed) / "train", paths.train)
        _copy_tree(member_dir(seed) / "models", paths.models)
    return paths
