"""Chapter 12's trainings as one population: every seed of ``ch12.seeds`` is trained in one
``NAF(n_members=K)`` (:mod:`selfconf.rl.population`: the cache ``<data_dir>/ch12/.population/drl/``,
trained once whichever seed's stage runs first), as Chapter 9's case's seeds are."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from selfconf.chapters.ch12.specs import run_paths, run_spec
from selfconf.config import Params
from selfconf.rl.population import train_member
from selfconf.rl.training import RunPaths


def train_ch12_member(p: Params, recordings: Sequence[np.ndarray], seed: int, *, progress: bool = True) -> RunPaths:
    """Training ``drl_s<seed>`` on ``recordings``, trained in the population over ``ch12.seeds``;
    its artifacts are written to its :class:`RunPaths` as a single run's."""
    specs = [run_spec(p.ch12, recordings, s, run_paths(p.data_dir, s)) for s in p.ch12.seeds]
    return train_member(specs, seed, seeds_param="ch12.seeds", progress=progress,
                        desc=f"ch12 seeds {list(p.ch12.seeds)}")
