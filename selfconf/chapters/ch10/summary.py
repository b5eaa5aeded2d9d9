"""Chapter 10 results: Table 10.1 from the training logs of the transfer runs and of Chapter 9's
ex-novo runs of the same target case and seeds; Table 10.2 from the new cases' ex-novo and
transfer runs.

Definitions (Sec 10.1): R and RMS(d_t) are the means over training episodes ``window`` (250-550)
of the episode reward and of each episode's RMS(d_t), per seed. Eqs (10.1)-(10.2):
Delta% = 100 (x_ex-novo - x_transfer) / x_ex-novo, so that a positive value is an improvement for
R (negative rewards) and for RMS(d_t). We give it from the seed means (as the thesis, which has one
seed) and per seed, paired by seed (transfer seed s starts from source seed s), with a 95%
bootstrap interval of the paired values.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from selfconf.chapters.ch10.transfer import run_paths
from selfconf.config import Params
from selfconf.io import read_json
from selfconf.report.stats import summarise
from selfconf.rl.training import EPISODES, RunPaths


def delta_pct(ex_novo: float, transfer: float) -> float:
    """Eqs (10.1)-(10.2): 100 (x_ex-novo - x_transfer) / x_ex-novo."""
    return 100.0 * (ex_novo - transfer) / ex_novo


def window_means(rows: list[dict], window: tuple[int, int]) -> dict[str, float]:
    """Means of reward, RMS(d_t) and collisions over episodes window[0]..window[1] (1-based)."""
    sel = rows[window[0] - 1:window[1]]
    if not sel:
        raise ValueError(f"no training episode in window {window} (the run has {len(rows)})")
    return {k: float(np.mean([r[k] for r in sel])) for k in ("reward", "rms_dt", "collisions")}


def load_table_10_1(p: Params) -> dict[str, list[list[dict]]]:
    """Training rows per mode (``ex_novo`` from Chapter 9), in seed order."""
    t = p.ch10.table_10_1
    runs = {"ex_novo": [read_json(RunPaths(Path(p.data_dir), t.target, s).train / EPISODES)["episodes"]
                        for s in p.ch10.seeds]}
    for mode in t.modes:
        runs[mode] = [read_json(run_paths(p.data_dir, t.target, t.source, mode, s).train / EPISODES)["episodes"]
                      for s in p.ch10.seeds]
    return runs


def table_10_1_metrics(runs: dict[str, list[list[dict]]], window: tuple[int, int]) -> dict:
    """Per mode: R and RMS(d_t) over the window (mean, CI over seeds) and Delta% against ex novo."""
    w = {mode: [window_means(rows, window) for rows in seed_rows] for mode, seed_rows in runs.items()}
    out = {}
    for mode, per_seed in w.items():
        m = {"reward": summarise([[x["reward"]] for x in per_seed]),
             "rms_dt_m": summarise([[x["rms_dt"]] for x in per_seed]),
             "collisions_per_episode": summarise([[x["collisions"]] for x in per_seed])}
        if mode != "ex_novo":
            ex = w["ex_novo"]
            for key, src in (("d_reward_pct", "reward"), ("d_rms_dt_pct", "rms_dt")):
                paired = [delta_pct(e[src], t[src]) for e, t in zip(ex, per_seed)]
                m[key] = {"of_means": delta_pct(float(np.mean([e[src] for e in ex])), float(np.mean([t[src] for t in per_seed]))),
                          **summarise([[d] for d in paired])}
        out[mode] = m
    return out


def load_table_10_2(p: Params) -> dict[str, dict[str, list[list[dict]]]]:
    """Training rows per new case and mode (``ex_novo`` included), in seed order; a case whose runs
    are not all there yet is left out (its rows of Table 10.2 read 'not yet run')."""
    out = {}
    for run in p.ch10.table_10_2:
        modes = {"ex_novo": None, **dict.fromkeys(p.ch10.table_10_2_modes)}
        paths = {mode: [run_paths(p.data_dir, run.case, run.source, mode, s).train / EPISODES
                        for s in p.ch10.table_10_2_seeds]
                 for mode in modes}
        if all(f.exists() for fs in paths.values() for f in fs):
            out[run.case] = {mode: [read_json(f)["episodes"] for f in fs] for mode, fs in paths.items()}
    return out


def summary(p: Params) -> tuple[dict, dict, dict]:
    """(metrics for ``ch10.json``, Table 10.1's runs, Table 10.2's runs by case)."""
    runs = load_table_10_1(p)
    t = p.ch10.table_10_1
    t2 = load_table_10_2(p)
    sources = {r.case: r.source for r in p.ch10.table_10_2}
    metrics = {"table_10_1": {"source": t.source, "target": t.target, "window": list(p.ch10.window),
                              "seeds": list(p.ch10.seeds), "modes": table_10_1_metrics(runs, p.ch10.window)},
               "table_10_2": {"window": list(p.ch10.window), "seeds": list(p.ch10.table_10_2_seeds),
                              "cases": {case: {"source": sources[case], "modes": table_10_1_metrics(r, p.ch10.window)}
                                        for case, r in t2.items()},
                              "not_run": [c for c in sources if c not in t2]}}
    return metrics, runs, t2
