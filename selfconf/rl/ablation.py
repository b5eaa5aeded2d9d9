"""The Chapter 9 ablation: which of the thesis' open choices make the collision-avoidance agent
collide (``ch9_ablation`` in params.yaml; the table in thesis_tables.md).

A variant is Chapter 9's configuration with some keys replaced (:func:`selfconf.config.ch9_variant`);
its runs use Chapter 9's own training (:func:`selfconf.rl.training.train`, with the learner's
diagnostics logged per episode) and tests (:func:`selfconf.rl.evaluation.evaluate_run`), under
``<data_dir>/ch9_ablation/<variant>/``.
"""

from __future__ import annotations

from selfconf.config import Ch9Cfg, Params, ch9_variant
from selfconf.rl.training import RunPaths, train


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


def variant_run(p: Params, variant: str, case: str, seed: int, progress: bool = True) -> dict:
    """Train and test one (variant, case, seed); returns the test results."""
    from selfconf.rl.evaluation import evaluate_run

    cfg = variant_cfg(p, variant)
    if case not in p.ch9_ablation.cases:
        raise KeyError(f"case {case!r} is not one of ch9_ablation.cases {list(p.ch9_ablation.cases)}")
    paths = run_paths(p, variant, case, seed)
    train(cfg, case, seed, paths.train, paths.models, paths.work, progress=progress,
          timings_path=paths.timings, diagnostics=True)
    return evaluate_run(cfg, paths, progress=progress)
