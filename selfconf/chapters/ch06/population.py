"""Chapter 6's runs trained as populations: each (cost, seed) is trained as part of its cost's
population over ``ch6.seeds`` (:mod:`selfconf.rl.population`: the cache
``<data_dir>/ch6/.population/cost<cost>/``, trained once whichever member's stage runs first), as
Chapter 9's case's seeds are."""

from __future__ import annotations

from selfconf.chapters.ch06.specs import run_spec
from selfconf.config import Params
from selfconf.rl.population import train_member
from selfconf.rl.training import RunPaths


def train_ch6_member(p: Params, cost_text: str, seed: int, *, progress: bool = True) -> RunPaths:
    """Run (``cost_text`` as dvc.yaml spells it, ``seed``), trained in the population of its cost
    over ``ch6.seeds``; its artifacts are written to its :class:`RunPaths` as a single run's."""
    return train_member([run_spec(p, cost_text, s) for s in p.ch6.seeds], seed, seeds_param="ch6.seeds",
                        progress=progress, desc=f"cost {cost_text} seeds {list(p.ch6.seeds)}")
