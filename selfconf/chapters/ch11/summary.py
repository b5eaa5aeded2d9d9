"""Chapter 11 results from the protocol runs and the single-episode studies.

Per scenario and strategy (``<data_dir>/ch11/eval/<scenario>_<strategy>/shard<k>.npz``, stacked
into arrays (n_reps, n_targets)): the means of i_f (11.1), i_t (11.2), the end-effector spread over the last
2 s (jitter), the share of steps under DRL, switches and plans per episode. Hybrid against
end-to-end: the paired difference per target (both strategies meet the same scenes), with a 95%
bootstrap interval over the targets. Welding and APF from ``<data_dir>/ch11/cases/``; the
end-to-end policy from home against the random start from ``<data_dir>/ch11/start_probe/``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from selfconf.chapters.ch11.protocol import RESULT_KEYS, STARTS, STRATEGIES, load_results, start_probe_path
from selfconf.config import Params
from selfconf.report.stats import stratified_bootstrap_ci

#: Indices compared between the strategies (paired per target).
PAIRED = ("i_f", "i_t", "jitter")


def _interval(values: np.ndarray) -> dict:
    mean, lo, hi = stratified_bootstrap_ci([values], seed=0)
    return {"mean": mean, "ci95": [lo, hi]}


def scenario_metrics(runs: dict[str, dict[str, np.ndarray]]) -> dict:
    """Means per strategy and the paired hybrid - e2e differences per target."""
    out = {}
    for s in STRATEGIES:
        r = runs[s]
        out[s] = {k: float(np.mean(r[k])) for k in RESULT_KEYS}
        out[s]["episodes"] = int(r["i_f"].size)
        out[s]["collision_free_episodes"] = int(np.sum(r["i_f"] == 0.0))
    out["diff"] = {k: _interval(runs["hybrid"][k].mean(axis=0) - runs["e2e"][k].mean(axis=0)) for k in PAIRED}
    return out


def weld_metrics(w: dict[str, np.ndarray]) -> dict:
    n_points = int(len(w["weld_points"]))
    out = {"n_points": n_points, "n_runs": int(len(w["hybrid_welds"]))}
    for s in STRATEGIES:
        welds, coll = w[f"{s}_welds"], w[f"{s}_collision_steps"]
        out[s] = {"welds_mean": float(np.mean(welds)), "all_reached_runs": int(np.sum(welds == n_points)),
                  "collision_runs": int(np.sum(coll > 0)), "collision_steps": int(np.sum(coll)),
                  "min_d_obstacle": float(np.min(w[f"{s}_min_d_obstacle"]))}
    return out


def apf_metrics(a: dict[str, np.ndarray]) -> dict:
    out = {"n_runs": int(len(a["apf_i_f"]))}
    for s in ("apf", "drl"):
        out[s] = {"i_f": float(np.mean(a[f"{s}_i_f"])), "i_t": float(np.mean(a[f"{s}_i_t"])),
                  "collision_runs": int(np.sum(a[f"{s}_i_f"] > 0)),
                  "min_d_obstacle": float(np.min(a[f"{s}_min_d_obstacle"]))}
    return out


def start_metrics(r: dict[str, np.ndarray]) -> dict:
    """Means of i_f and i_t per start and the paired home - random difference per target (D11.4)."""
    out = {"targets": int(len(r["targets"]))}
    for s in STARTS:
        out[s] = {k: float(np.mean(r[f"{s}_{k}"])) for k in ("i_f", "i_t")}
    out["diff"] = {k: _interval(r[f"home_{k}"] - r[f"random_{k}"]) for k in ("i_f", "i_t")}
    return out


def load_start_probe(p: Params, scenario: str) -> dict[str, np.ndarray]:
    path = start_probe_path(p, scenario)
    if not path.exists():
        raise FileNotFoundError(f"{path} not found (made by ch11_start_probe@{scenario})")
    with np.load(path) as z:
        return {k: z[k] for k in z.files}


def load_cases(p: Params) -> dict[str, dict[str, np.ndarray]]:
    root = Path(p.data_dir) / "ch11" / "cases"
    out = {}
    for name in ("traces", "weld", "apf"):
        path = root / f"{name}.npz"
        if not path.exists():
            raise FileNotFoundError(f"{path} not found (made by the ch11_cases stage)")
        with np.load(path) as z:
            out[name] = {k: z[k] for k in z.files}
    return out


def summary(p: Params) -> tuple[dict, dict, dict]:
    """(metrics for ``ch11.json``, the protocol runs, the single-episode studies)."""
    runs = {sc: {s: load_results(p, sc, s) for s in STRATEGIES} for sc in p.ch11.scenarios}
    cases = load_cases(p)
    c = p.ch11
    metrics = {
        "protocol": {"targets": int(len(runs[next(iter(runs))]["e2e"]["targets"])), "n_reps": c.protocol.n_reps,
                     "steps": p.ch9.env.n_steps, "epsilon": c.epsilon, "hold_steps": c.hold_steps,
                     "random_init": c.protocol.random_init},
        "scenarios": {sc: {"policy": c.scenarios[sc].policy, **scenario_metrics(r)} for sc, r in runs.items()},
        "start_probe": {sc: start_metrics(load_start_probe(p, sc)) for sc in c.scenarios},
        "weld": weld_metrics(cases["weld"]),
        "apf": apf_metrics(cases["apf"]),
    }
    return metrics, runs, cases
