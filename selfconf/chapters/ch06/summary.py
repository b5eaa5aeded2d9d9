"""Chapter 6 results from the training and validation artifacts: Figure 6.4's trends, C6.* inputs.

Definitions:
- Training reward (Fig 6.4): the cumulative reward of each training episode (99 decisions); its
  trend is a least-squares polynomial of degree ``ch6.trend_degree`` in the episode index, per seed.
  "Grows" (C6.learn) is read three ways per seed: the trend ends above where it starts, the mean of
  the last ``EDGE`` episodes is above that of the first ``EDGE``, and the Spearman rank correlation
  of reward with episode is positive.
- Validation (Fig 6.5, C6.cost): the greedy policy on the validation set (the figure trajectory
  plus ``n_random`` random TVPs, the same for every run): fraction of the 99 decisions that chose
  the centralized structure, number of switches (``switches``: decisions whose structure differs
  from the previous interval's, the random first interval included; ``policy_switches``: changes
  between the agent's own decisions, what C6.cost judges), cumulative reward. Intervals are over
  seeds with trajectories nested inside (stratified bootstrap).
- Fixed structures: always decentralized and always centralized on the same validation set.
  ``break_even_cost`` is their reward difference per decision without the cost term: below it,
  always-centralized beats always-decentralized on average. ``scale_sensitivity`` gives it with one
  normalisation scale of (6.17) at a time divided or multiplied by 3 (the scales are ours).
"""

from __future__ import annotations

import numpy as np
from scipy.stats import spearmanr

from selfconf.chapters.ch06.specs import FIXED, cost_text, fixed_structure, run_paths
from selfconf.config import Params
from selfconf.io import read_json
from selfconf.report.stats import summarise
from selfconf.rl.training import EPISODES

#: Episodes at each end of training compared for "reward grows" (C6.learn).
EDGE = 50


def load_runs(p: Params) -> dict[str, list[dict]]:
    """Every cost's runs (by cost text), in seed order: training rows and validation results."""
    runs = {}
    for cost in p.ch6.costs:
        text = cost_text(cost)
        runs[text] = []
        for seed in p.ch6.seeds:
            paths = run_paths(p.data_dir, text, seed)
            runs[text].append({"seed": seed, "episodes": read_json(paths.train / EPISODES)["episodes"],
                               "eval": read_json(paths.eval)})
    return runs


def trend(y: np.ndarray, degree: int) -> np.ndarray:
    """Least-squares polynomial of ``degree`` through y over the episode index 1..len(y) (Fig 6.4)."""
    x = np.arange(1, y.size + 1, dtype=float)
    deg = min(degree, max(0, y.size - 1))
    return np.polynomial.Polynomial.fit(x, y, deg)(x)


def learn_metrics(rows_per_seed: list[list[dict]], degree: int) -> dict:
    """C6.learn inputs: trend start/end, first/last-edge means, Spearman rho, per seed."""
    out = {k: [] for k in ("trend_start", "trend_end", "reward_first", "reward_last", "spearman")}
    rewards = [np.array([r["reward"] for r in rows], float) for rows in rows_per_seed]
    edge = max(1, min(EDGE, rewards[0].size // 3))
    for y in rewards:
        tr = trend(y, degree)
        out["trend_start"].append(float(tr[0]))
        out["trend_end"].append(float(tr[-1]))
        out["reward_first"].append(float(y[:edge].mean()))
        out["reward_last"].append(float(y[-edge:].mean()))
        rho = spearmanr(np.arange(y.size), y).statistic if y.size > 2 and np.ptp(y) > 0 else float("nan")
        out["spearman"].append(float(rho) if np.isfinite(rho) else None)
    out["edge_episodes"] = edge
    # what the last episodes of training chose (exploration noise included)
    out["fraction_centralized_last"] = [float(np.mean([r["fraction_centralized"] for r in rows[-edge:]]))
                                        for rows in rows_per_seed]
    out["switches_last"] = [float(np.mean([r["switches"] for r in rows[-edge:]])) for rows in rows_per_seed]
    return out


def _per_traj(run: dict, key: str) -> list[float]:
    return [float(t[key]) for t in run["eval"]["trajectories"].values()]


def cost_metrics(runs: list[dict], fixed: dict[str, dict], figure_trajectory: str, degree: int) -> dict:
    """Validation and learning indicators of one cost over its seeds."""
    keys = ("fraction_centralized", "switches", "policy_switches", "reward")
    val = {key: summarise([_per_traj(r, key) for r in runs]) for key in keys}
    fig = {key: [float(r["eval"]["trajectories"][figure_trajectory][key]) for r in runs] for key in keys}
    fixed_reward = {name: f["mean"]["reward"] for name, f in fixed.items()}
    best = max(fixed_reward, key=fixed_reward.get)
    gain = [float(np.mean(np.array(_per_traj(r, "reward")) -
                          np.array([t["reward"] for t in fixed[best]["trajectories"].values()]))) for r in runs]
    return {"validation": val, "figure_trajectory": fig, "fixed_reward": fixed_reward, "best_fixed": best,
            "reward_minus_best_fixed": summarise([[g] for g in gain]),
            "learn": learn_metrics([r["episodes"] for r in runs], degree)}


def fixed_runs(p: Params) -> dict[str, dict[str, dict]]:
    """Fixed-structure baselines per cost text and structure (summaries of :func:`fixed_structure`)."""
    return {cost_text(c): {name: fixed_structure(p, float(c), name)[0] for name in FIXED} for c in p.ch6.costs}


#: Multipliers of one normalisation scale at a time for the break-even sensitivity (ours).
SCALE_MULTIPLIERS = (1 / 3, 1.0, 3.0)
#: (6.17)'s term, its weight and the scale that normalises it.
TERMS = (("r_tau", "c1", "tau_scale"), ("r_e", "c2", "e_scale"), ("r_ed", "c3", "ed_scale"), ("r_edd", "c4", "edd_scale"))


def break_even_costs(fixed_terms: dict[str, dict[str, float]], reward) -> dict:
    """The cost per decision below which always-centralized beats always-decentralized:
    sum_x c_x (r_x,dec - r_x,cen) over the terms of (6.17), from the fixed structures' mean terms;
    and the same with one scale at a time multiplied by each of ``SCALE_MULTIPLIERS`` (each term is
    a norm of values divided by its scale, so it scales exactly by 1 / multiplier)."""
    dec, cen = fixed_terms["decentralized"], fixed_terms["centralized"]
    gap = {term: getattr(reward, c) * (dec[term] - cen[term]) for term, c, _ in TERMS}
    base = sum(gap.values())
    sens = {scale: {f"{m:.3g}": base - gap[term] + gap[term] / m for m in SCALE_MULTIPLIERS} for term, _, scale in TERMS}
    return {"break_even_cost": float(base), "by_term": gap, "scale_sensitivity": sens}


def summary(p: Params) -> tuple[dict, dict, dict]:
    """(metrics for ``ch6.json``, the runs by cost, the fixed-structure baselines by cost)."""
    runs = load_runs(p)
    fixed = fixed_runs(p)
    costs = {text: {"cost": float(text), **cost_metrics(runs[text], fixed[text], p.ch6.validation.figure_trajectory,
                                                       p.ch6.trend_degree)}
             for text in runs}
    first = fixed[next(iter(fixed))]
    terms = {name: {k: v for k, v in first[name]["mean"].items() if k.startswith("r_")} for name in FIXED}
    metrics = {"costs": costs, "thesis_costs": [cost_text(c) for c in p.ch6.thesis_costs],
               "decisions_per_episode": p.ch6.episode.n_decisions - 1, "fixed_terms": terms,
               **break_even_costs(terms, p.ch6.reward)}
    return metrics, runs, fixed
