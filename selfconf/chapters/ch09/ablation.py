"""The Chapter 9 ablation: which of the thesis' open choices make the collision-avoidance agent
collide (``ch9_ablation`` in params.yaml; the table in thesis_tables.md).

A variant is Chapter 9's configuration with some keys replaced (:func:`selfconf.config.ch9_variant`).
Its runs (every case x seed of ``ch9_ablation``) train as one population (``NAF(n_members=K)``,
Chapter 9's training loop, the learner's diagnostics logged per episode; stage ``ch9_ablation``);
each member is written as a Chapter 9 run under ``<data_dir>/ch9_ablation/<variant>/`` and tested
from its ``weights.npz`` by a stage of its own (``ch9_ablation_eval``, which calls
:func:`selfconf.chapters.ch09.evaluation.evaluate_run` on :func:`run_paths`), so that a change in the
tests re-tests the variants without retraining them. This module does not import the tests.
"""

from __future__ import annotations

from pathlib import Path

from selfconf.chapters.ch09.specs import run_spec
from selfconf.config import Ch9Cfg, Params, ch9_variant
from selfconf.rl.runs import train_together
from selfconf.rl.training import RunPaths


def variant_cfg(p: Params, variant: str) -> Ch9Cfg:
    """Chapter 9's configuration with the variant's keys replaced."""
    ab = p.ch9_ablation
    if ab is None:
        raise KeyError("params.yaml has no ch9_ablation section")
    if variant not in ab.variants:
        raise KeyError(f"unknown variant {variant!r}; ch9_ablation.variants has {sorted(ab.variants)}")
    return ch9_variant(p.ch9, ab.variants[variant], f"ch9_ablation.variants.{variant}")


def run_paths(p: Params, variant: str, case: str, seed: int) -> RunPaths:
    return RunPaths(p.data_dir, case, seed, chapter=f"ch9_ablation/{variant}")


def runs(p: Params) -> list[tuple[str, int]]:
    """The (case, seed) members of every variant's population, in population order."""
    return [(case, seed) for case in p.ch9_ablation.cases for seed in p.ch9_ablation.seeds]


def train_variant(p: Params, variant: str, progress: bool = True, stop_after: int | None = None) -> list[list[dict]]:
    """Train every (case, seed) of ``variant`` as one population; returns the rows per member."""
    cfg = variant_cfg(p, variant)
    specs = [run_spec(cfg, run_paths(p, variant, case, seed), stage="ch9_ablation") for case, seed in runs(p)]
    work = Path(p.data_dir) / "ch9_ablation" / variant / ".resume" / "population"
    return train_together(specs, work, progress=progress, stop_after=stop_after, desc=variant, diagnostics=True)

