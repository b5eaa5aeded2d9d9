"""Chapter 9 results from the training and test artifacts: Table 9.2, Figures 9.8-9.9, C9.* inputs.

Definitions (Sec 9.4.1):
- R (Table 9.2): mean total episode reward of the training episodes after ``converged_after``
  (300), per seed; the interval is over seeds with episodes nested inside.
- RMS(d_t): root mean square of the end-effector to target distance over each test episode, mean
  over the ``n_sims`` (30) test simulations of the trained policy, per seed.
- Collisions: test-episode steps with d_O <= 0.
We also report the test-episode reward, which the thesis does not separate from R.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.stats import spearmanr

from selfconf.config import Ch9Cfg
from selfconf.io import read_json
from selfconf.report.stats import summarise
from selfconf.rl.training import EPISODES, RunPaths

#: Episodes at each end of training compared for "reward rises" (C9.learn).
EDGE = 50


def load_runs(cfg: Ch9Cfg, data_dir) -> dict[str, list[dict]]:
    """Every case's runs: training rows and test results, in seed order."""
    runs = {}
    for case in cfg.cases:
        runs[case] = []
        for seed in cfg.seeds:
            p = RunPaths(Path(data_dir), case, seed)
            runs[case].append({
                "seed": seed,
                "episodes": read_json(p.train / EPISODES)["episodes"],
                "eval": read_json(p.eval),
            })
    return runs


def _col(rows, key) -> np.ndarray:
    return np.array([np.nan if r[key] is None else r[key] for r in rows], dtype=float)


def _smooth_max(x: np.ndarray, w: int = 10) -> float:
    x = x[np.isfinite(x)]
    if x.size < w:
        return float(np.max(x)) if x.size else float("nan")
    return float(np.max(np.convolve(x, np.ones(w) / w, mode="valid")))


def case_metrics(runs: list[dict], cfg: Ch9Cfg) -> dict:
    """Table 9.2 row and the convergence indicators of one case over its seeds."""
    after = cfg.eval.converged_after
    rewards = [_col(r["episodes"], "reward") for r in runs]
    losses = [_col(r["episodes"], "loss") for r in runs]
    late = [x[after:] if x.size > after else x[-max(1, x.size // 2):] for x in rewards]
    edge = max(1, min(EDGE, rewards[0].size // 3))
    tests = [r["eval"]["final"] for r in runs]
    first = [float(np.mean(x[:edge])) for x in rewards]
    last = [float(np.mean(x[-edge:])) for x in rewards]
    loss_peak = [_smooth_max(x) for x in losses]
    loss_last = [float(np.nanmean(x[-edge:])) if np.isfinite(x[-edge:]).any() else float("nan") for x in losses]
    return {
        "reward_converged": summarise(late),
        "rms_dt_m": summarise([t["rms_dt"] for t in tests]),
        "test_reward": summarise([t["reward"] for t in tests]),
        "test_collisions": int(sum(np.sum(t["collisions"]) for t in tests)),
        "test_sims_with_collision": int(sum(np.sum(np.asarray(t["collisions"]) > 0) for t in tests)),
        "test_sims": int(sum(len(t["collisions"]) for t in tests)),
        "test_reward_terms": {  # what the test episodes' reward is made of: c_i x episode sum of R_i
            name: float(np.mean([c * np.mean(t[f"sum_{term}"]) for t in tests]))
            for name, term, c in (("tracking_c1_RT", "R_T", cfg.reward.c1), ("action_c2_RA", "R_A", cfg.reward.c2),
                                  ("obstacle_c3_RO", "R_O", cfg.reward.c3))},
        "train_collisions_late": float(np.mean([np.sum(_col(r["episodes"], "collisions")[after:]) for r in runs])),
        "learn": {
            "edge_episodes": edge,
            "reward_first": first,
            "reward_last": last,
            "loss_peak": loss_peak,
            "loss_last": loss_last,
            "late_reward_std": [float(np.std(x)) for x in late],
        },
    }


def checkpoint_metrics(runs: list[dict]) -> dict:
    """Figure 9.8: RMS(d_t) and collision count of the checkpoints, mean over seeds and tests."""
    ck = [r["eval"]["checkpoints"] for r in runs if "checkpoints" in r["eval"]]
    if not ck:
        return {}
    episodes = ck[0]["episode"]
    rms = np.array([[np.mean(v) for v in c["rms_dt"]] for c in ck])  # (seeds, checkpoints)
    coll = np.array([[np.mean(v) for v in c["collisions"]] for c in ck])
    out = {"episode": episodes, "rms_dt_m": rms.mean(0).tolist(), "collisions": coll.mean(0).tolist(),
           "rms_dt_m_per_seed": rms.tolist(), "collisions_per_seed": coll.tolist()}
    if len(episodes) > 2:
        out["spearman_rms_dt"] = float(spearmanr(episodes, rms.mean(0)).statistic)
        out["spearman_collisions"] = float(spearmanr(episodes, coll.mean(0)).statistic)
    third = max(1, len(episodes) // 3)
    out["first_third"] = {"rms_dt_m": float(rms.mean(0)[:third].mean()), "collisions": float(coll.mean(0)[:third].mean())}
    out["last_third"] = {"rms_dt_m": float(rms.mean(0)[-third:].mean()), "collisions": float(coll.mean(0)[-third:].mean())}
    return out


def naf_properties_summary(runs: dict[str, list[dict]]) -> dict:
    """The worst case of each Eq (3.18)-(3.22) check over every trained network (C3.naf)."""
    props = [r["eval"]["naf_properties"] for rs in runs.values() for r in rs]
    return {"networks": len(props), "observations": props[0]["observations"] if props else 0,
            "min_eig_P": min(p["min_eig_P"] for p in props), "max_A": max(p["max_A"] for p in props),
            "max_grad_at_mu": max(p["max_grad_at_mu"] for p in props),
            "max_q_minus_v_at_mu": max(p["max_q_minus_v_at_mu"] for p in props)}


def summary(cfg: Ch9Cfg, data_dir) -> tuple[dict, dict]:
    """(metrics for ``metrics/ch9.json``, the loaded runs for the figures)."""
    runs = load_runs(cfg, data_dir)
    metrics = {
        "seeds": list(cfg.seeds),
        "episodes": cfg.episodes,
        "n_sims": cfg.eval.n_sims,
        "cases": {case: case_metrics(r, cfg) for case, r in runs.items()},
        "checkpoints": checkpoint_metrics(runs[cfg.checkpoint_case]),
        "naf_properties": naf_properties_summary(runs),
    }
    return metrics, runs
