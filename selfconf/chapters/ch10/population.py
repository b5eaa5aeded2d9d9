"""Chapter 10's new cases trained ex novo as populations: each (case, seed) of ``ch10.table_10_2``
is trained as part of its case's population over ``ch10.table_10_2_seeds``
(:mod:`selfconf.rl.population`: the cache ``<data_dir>/ch10/.population/<case>_ex_novo/``, trained
once whichever member's stage runs first), as Chapter 9's case's seeds are.

The transfer runs are not grouped yet: ``RunSpec.start`` can already start each member from its own
source (:func:`selfconf.chapters.ch10.transfer.transfer_start`), but their re-run needs Chapter 9's
replay buffers from the DVC cache."""

from __future__ import annotations

from selfconf.chapters.ch10.transfer import run_spec
from selfconf.config import Params
from selfconf.rl.population import train_member
from selfconf.rl.training import RunPaths


def train_ex_novo_member(p: Params, case: str, seed: int, *, progress: bool = True) -> RunPaths:
    """Run ``<case>_ex_novo_s<seed>`` of Table 10.2, trained in the population of ``case`` over
    ``ch10.table_10_2_seeds``; its artifacts are written to its :class:`RunPaths` as a single run's."""
    seeds = list(p.ch10.table_10_2_seeds)
    return train_member([run_spec(p, case, None, "ex_novo", s) for s in seeds], seed,
                        seeds_param="ch10.table_10_2_seeds", progress=progress,
                        desc=f"{case} ex novo seeds {seeds}")
