"""Chapter 10's trainings as populations: each run of a Chapter 10 matrix (one case, mode and
seed, one DVC stage) is trained as part of its (case, mode)'s population over the matrix's seeds
(:mod:`selfconf.rl.population`: the cache ``<data_dir>/ch10/.population/<run name>/``, trained
once whichever member's stage runs first), as Chapter 9's case's seeds are.

* Table 10.1 (``ch10.table_10_1``, Case 3 -> Case 4 by model, experience or both): a mode's
  ``ch10.seeds``, member k starting from Chapter 9's run ``<source>_s<k's seed>``.
* Table 10.2 (``ch10.table_10_2``): a new case's ex-novo runs, and its model / experience
  transfers, over ``ch10.table_10_2_seeds``.

Member k's start (:func:`selfconf.chapters.ch10.transfer.transfer_start`) fills its own network and
replay-buffer column; its results depend on its own source only (the members never mix), so each
stage may depend on its own source, and the population key holds every member's source md5s
(``RunSpec.inputs``): a population made from another source is trained again. The pipeline trains
Table 10.1's transfers and the ex-novo runs this way; its scalability transfers (Table 10.2's model
and experience runs) still train one by one (docs/architecture.md says what their switch takes)."""

from __future__ import annotations

from selfconf.chapters.ch10.transfer import run_spec
from selfconf.config import Params
from selfconf.rl.population import train_member
from selfconf.rl.training import RunPaths


def population_seeds(p: Params, case: str) -> tuple[list[int], str]:
    """The seeds a run of ``case`` trains with, and the params key that holds them: Table 10.2's
    for its new cases (``ch10.cases``), Table 10.1's otherwise."""
    if case in p.ch10.cases:
        return list(p.ch10.table_10_2_seeds), "ch10.table_10_2_seeds"
    return list(p.ch10.seeds), "ch10.seeds"


def train_run(p: Params, case: str, source: str | None, mode: str, seed: int, *, progress: bool = True) -> RunPaths:
    """Run ``(case, source, mode, seed)`` of Chapter 10 (:func:`selfconf.chapters.ch10.transfer.run_spec`),
    trained in the population of its case and mode over :func:`population_seeds`; its artifacts
    are written to its :class:`RunPaths` as a single run's."""
    seeds, param = population_seeds(p, case)
    specs = [run_spec(p, case, source, mode, s) for s in seeds]
    what = "ex novo" if source is None else f"from {source} ({mode})"
    return train_member(specs, seed, seeds_param=param, progress=progress, desc=f"{case} {what} seeds {seeds}")


def train_ex_novo_member(p: Params, case: str, seed: int, *, progress: bool = True) -> RunPaths:
    """Run ``<case>_ex_novo_s<seed>`` of Table 10.2 (:func:`train_run` with mode ``ex_novo``)."""
    return train_run(p, case, None, "ex_novo", seed, progress=progress)
