"""Interval estimates over seeds for the Part III results.

The thesis reports single runs. We train several seeds and report the mean with a 95% confidence
interval from a stratified (two-level) bootstrap: resample the runs (seeds) with replacement and,
inside each resampled run, its test simulations with replacement, so that both seed-to-seed and
episode-to-episode spread enter the interval (the approach of rliable's stratified bootstrap,
written here for nested samples).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np


def stratified_bootstrap_ci(
    groups: Sequence[Sequence[float]], ci: float = 0.95, n_boot: int = 2000, seed: int = 0
) -> tuple[float, float, float]:
    """(mean, low, high) of the grand mean of ``groups`` (one sequence of samples per run).

    With one sample per run this is the ordinary percentile bootstrap over runs; with one run it
    bootstraps that run's samples only (and the interval ignores seed-to-seed spread).
    Deterministic for a given ``seed``.
    """
    arrs = [np.asarray(g, dtype=float).ravel() for g in groups]
    arrs = [a[np.isfinite(a)] for a in arrs]
    arrs = [a for a in arrs if a.size]
    if not arrs:
        return (float("nan"),) * 3
    mean = float(np.mean([a.mean() for a in arrs]))
    rng = np.random.default_rng(seed)
    n_runs = len(arrs)
    stats = np.empty(n_boot)
    for b in range(n_boot):
        runs = rng.integers(0, n_runs, n_runs)
        stats[b] = np.mean([arrs[r][rng.integers(0, arrs[r].size, arrs[r].size)].mean() for r in runs])
    lo, hi = np.quantile(stats, [(1 - ci) / 2, 1 - (1 - ci) / 2])
    return mean, float(lo), float(hi)


def summarise(groups: Sequence[Sequence[float]], seed: int = 0) -> dict:
    """Mean, 95% CI, the per-run means and their spread, ready for a metrics file."""
    per_run = [float(np.mean(g)) if len(g) else float("nan") for g in groups]
    mean, lo, hi = stratified_bootstrap_ci(groups, seed=seed)
    return {
        "mean": mean,
        "ci95": [lo, hi],
        "per_seed": per_run,
        "seed_std": float(np.std(per_run, ddof=1)) if len(per_run) > 1 else 0.0,
    }
