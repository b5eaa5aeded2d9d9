"""Chapter 12 results from the stage outputs: the learning curve (Fig 12.3, C12.train), the test of
Sec 12.3.1 (C12.test), Tables 12.2-12.3 (C12.2, C12.3).

Spread: the thesis gives mean and standard deviation over runs (test trajectories or
experiments); so do we (``std``, ddof 1), per training seed for the test, plus the bootstrap 95%
interval of :func:`selfconf.report.stats.summarise` over seeds and trajectories.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from selfconf.chapters.ch12.experiments import CONTROLLERS, experiments_dir
from selfconf.chapters.ch12.specs import run_paths
from selfconf.config import Params
from selfconf.io import read_json
from selfconf.report.stats import summarise
from selfconf.rl.training import EPISODES

#: C12.train: 'converges to' is read as the mean reward of the last this many training episodes.
FINAL_EPISODES = 50
#: Indices of Tables 12.2-12.3 (Eqs 12.2 and 12.6).
INDICES = ("R_n", "Rhat_n")


def mean_std(x) -> dict:
    x = np.asarray(x, dtype=float)
    return {"mean": float(x.mean()), "std": float(x.std(ddof=1)) if x.size > 1 else 0.0, "n": int(x.size)}


def training_rows(p: Params) -> list[list[dict]]:
    return [read_json(run_paths(p.data_dir, s).train / EPISODES)["episodes"] for s in p.ch12.seeds]


def train_metrics(rows: list[list[dict]]) -> dict:
    finals = [[r["reward"] for r in seed_rows[-FINAL_EPISODES:]] for seed_rows in rows]
    return {"episodes": len(rows[0]), "final_episodes": FINAL_EPISODES, "final_reward": summarise(finals),
            "final_collisions": summarise([[r["collisions"] for r in seed_rows[-FINAL_EPISODES:]] for seed_rows in rows])}


def test_metrics(p: Params) -> dict:
    evals = [read_json(run_paths(p.data_dir, s).eval) for s in p.ch12.seeds]
    out = {"n": evals[0]["n"], "steps": evals[0]["steps"], "first_steps": evals[0]["first_steps"],
           "per_seed": {}}
    for s, e in zip(p.ch12.seeds, evals):
        runs = e["runs"]
        out["per_seed"][str(s)] = {"R_n": mean_std(runs["R_n"]), "R_n_first": mean_std(runs["R_n_first"]),
                                   "Rhat_n": mean_std(runs["Rhat_n"]), "collision_steps": int(np.sum(runs["collisions"])),
                                   "runs_with_collision": int(np.sum(np.asarray(runs["collisions"]) > 0)),
                                   "min_d_obstacle": float(np.min(runs["min_d_obstacle"])),
                                   "rms_dt": mean_std(runs["rms_dt"])}
    for key in ("R_n", "R_n_first", "Rhat_n", "rms_dt"):
        out[key] = summarise([e["runs"][key] for e in evals])
    out["collision_steps"] = int(sum(v["collision_steps"] for v in out["per_seed"].values()))
    return out


def set_metrics(result: dict) -> dict:
    """Mean and std over the runs of one experiment set, per controller and index."""
    out = {"live": result["live"], "runs": result["runs"], "mpc_qp_failures": result["mpc_qp_failures"]}
    for c in CONTROLLERS:
        r = result["controllers"][c]
        out[c] = {**{k: mean_std(r[k]) for k in INDICES},
                  "collision_steps": int(np.sum(r["collisions"])), "min_d_obstacle": float(np.min(r["min_d_obstacle"])),
                  "rms_dt": mean_std(r["rms_dt"])}
    return out


def summary(p: Params) -> tuple[dict, list[list[dict]], dict]:
    """(metrics for ``ch12.json``, the training rows per seed, the traces of each set)."""
    rows = training_rows(p)
    exp = experiments_dir(p.data_dir)
    sets = {name: set_metrics(read_json(exp / f"{name}.json")) for name in ("set1", "set2")}
    traces = {name: dict(np.load(exp / f"{name}_traces.npz")) for name in sets}
    metrics = {"seeds": list(p.ch12.seeds), "experiment_seed": p.ch12.eval.experiment_seed,
               "train": train_metrics(rows), "test": test_metrics(p),
               "table_12_2": sets["set1"], "table_12_3": sets}
    return metrics, rows, traces
