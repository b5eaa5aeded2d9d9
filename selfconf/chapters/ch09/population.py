"""Chapter 9's runs trained as populations: each (case, seed) is trained as part of its case's
population over ``ch9.seeds`` (:mod:`selfconf.rl.population`: the cache
``<data_dir>/ch9/.population/<case>/``, trained once whichever member's stage runs first)."""

from __future__ import annotations

from pathlib import Path

from selfconf.chapters.ch09.specs import run_spec
from selfconf.config import Ch9Cfg
from selfconf.rl.population import train_member
from selfconf.rl.training import RunPaths


def train_ch9_member(cfg: Ch9Cfg, case: str, seed: int, data_dir, *, save_checkpoints: bool = False,
                     progress: bool = True) -> RunPaths:
    """Chapter 9's run (``case``, ``seed``), trained in the population of ``case`` over
    ``cfg.seeds``; its artifacts are written to its :class:`RunPaths` as a single run's."""
    if case not in cfg.cases:
        raise KeyError(f"unknown case {case!r}; params.yaml ch9.cases has {sorted(cfg.cases)}")
    specs = [run_spec(cfg, RunPaths(Path(data_dir), case, s)) for s in cfg.seeds]
    return train_member(specs, seed, seeds_param="ch9.seeds", save_checkpoints=save_checkpoints, progress=progress)
