"""The runs of a training matrix trained as populations: each matrix member (one configuration and
seed, one DVC stage) is trained as part of its configuration's population (every seed of the
matrix in one ``NAF(n_members=K)``, :func:`selfconf.rl.runs.train_together`).

The population's artifacts live in a cache folder, ``<data_dir>/<chapter>/.population/<name>/``
(not a DVC output; ``name`` is the runs' name without the seed): the first member whose stage runs
trains the whole population there, every member copies its own artifacts out. So ``dvc repro``,
``dvc repro -f`` and ``make repro``'s parallel members give the same bytes whichever member runs
first, and a population is trained once. A cache whose population key (the hash of every member's
configuration) differs is trained again; an interrupted population resumes from the cache's
``.resume``. A file lock keeps two members from training the same population at once.
Chapter 9 (a case's seeds) and Chapter 6 (a cost's seeds) use it.
"""

from __future__ import annotations

import fcntl
import json
import shutil
from contextlib import contextmanager
from pathlib import Path

from selfconf.rl.runs import RunSpec, population_key, train_together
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


def cache_dir(paths: RunPaths) -> Path:
    """The population cache of the run at ``paths``: ``<data_dir>/<chapter>/.population/<case>``."""
    return Path(paths.data_dir) / paths.chapter / ".population" / paths.case


def train_member(specs: list[RunSpec], seed: int, *, seeds_param: str, save_checkpoints: bool = False,
                 progress: bool = True, desc: str = "") -> RunPaths:
    """The run of ``specs`` with ``seed``, trained in the population of all ``specs`` (one
    configuration, one seed each, the seeds of params key ``seeds_param``, which a wrong seed's
    error names; a population of one is the single agent of :func:`selfconf.rl.runs.train`); its
    artifacts are written to its :class:`RunPaths` as a single run's."""
    seeds = [s.seed for s in specs]
    if seed not in seeds:
        raise KeyError(f"seed {seed} is not one of {seeds_param} {seeds}")
    if len(set(seeds)) != len(seeds) or len({(s.paths.chapter, s.paths.case) for s in specs}) != 1:
        raise ValueError(f"a population is one configuration's runs with distinct seeds: {[s.paths.name for s in specs]}")
    cache = cache_dir(specs[0].paths)
    key = population_key(specs)

    def member_dir(spec: RunSpec) -> Path:
        return cache / "runs" / spec.paths.name

    with _locked(cache):
        done = cache / COMPLETE
        if not (done.exists() and json.loads(done.read_text()).get("key") == key):
            done.unlink(missing_ok=True)
            shutil.rmtree(cache / "runs", ignore_errors=True)
            members = [spec.member(member_dir(spec) / "train", member_dir(spec) / "models",
                                   save_checkpoints=save_checkpoints) for spec in specs]
            train_together(specs, cache / ".resume", members, progress=progress,
                           desc=desc or f"{specs[0].paths.case} seeds {seeds}")
            done.write_text(json.dumps({"key": key, "seeds": seeds}))
        spec = specs[seeds.index(seed)]
        _copy_tree(member_dir(spec) / "train", spec.paths.train)
        _copy_tree(member_dir(spec) / "models", spec.paths.models)
    return spec.paths
