"""The Chapter 9 ablation's results: metrics, its figure and its table in thesis_tables.md.

Per variant and case, over the seeds (95% intervals from :func:`selfconf.report.stats.summarise`,
tests nested in seeds):

- test collisions: the share of the ``n_sims`` test simulations with a collision, and collision
  steps per test (d_O <= 0), of the final policy;
- RMS(d_t) of the tests and the converged R (mean training reward after ``converged_after``),
  as Table 9.2;
- late - best: the last value of the ``window``-episode moving average of the training reward
  minus its maximum (0: the curve ends at its best; strongly negative: it collapsed);
- the learner's diagnostics (``NAF.log_diagnostics``) over the last ``window`` episodes against
  the ``window`` episodes around the best: V, the share of mu at the action bound, the share of
  L's diagonal at its upper clamp, trace(P), the gradient norm, the loss.

The rule that names the variant the ablation supports (:func:`supported_variant`): the fewest test
simulations with a collision, over the ablation's cases; ties go to the lower mean RMS(d_t).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from selfconf.config import Params
from selfconf.io import read_json, save_figure
from selfconf.report.markdown import table
from selfconf.report.stats import summarise
from selfconf.rl.training import EPISODES

#: The diagnostics shown in the table (keys of the episode rows) and their labels.
DIAGNOSTICS = {"v_mean": "V", "mu_saturated": "mu at bound", "l_diag_at_max": "L diag at clamp",
               "p_trace": "tr P", "grad_norm": "grad norm", "loss": "loss"}


def _col(rows: list[dict], key: str) -> np.ndarray:
    return np.array([np.nan if r.get(key) is None else r[key] for r in rows], dtype=float)


def moving_average(x: np.ndarray, window: int) -> np.ndarray:
    w = min(window, x.size)
    return np.convolve(x, np.ones(w) / w, mode="valid")


def late_minus_best(rewards: np.ndarray, window: int) -> tuple[float, int]:
    """(last - max of the moving average, episode at which the moving average peaks)."""
    ma = moving_average(rewards, window)
    best = int(np.argmax(ma))
    return float(ma[-1] - ma[best]), best + min(window, rewards.size)


def _window_mean(x: np.ndarray, lo: int, hi: int) -> float:
    part = x[max(0, lo):hi]
    part = part[np.isfinite(part)]
    return float(part.mean()) if part.size else float("nan")


def run_metrics(episodes: list[dict], tests: dict, converged_after: int, window: int) -> dict:
    """One run's numbers (the per-seed inputs of :func:`cell_metrics`)."""
    rewards = _col(episodes, "reward")
    lmb, best_at = late_minus_best(rewards, window)
    n = rewards.size
    diag = {}
    for key in DIAGNOSTICS:
        x = _col(episodes, key)
        diag[key] = {"at_best": _window_mean(x, best_at - window, best_at), "late": _window_mean(x, n - window, n)}
    coll = np.asarray(tests["collisions"], dtype=float)
    return {"reward_converged": rewards[converged_after:] if n > converged_after else rewards,
            "late_minus_best": lmb, "best_episode": best_at, "rms_dt": np.asarray(tests["rms_dt"], dtype=float),
            "collision_steps": coll, "collided": (coll > 0).astype(float), "diagnostics": diag,
            "train_collisions_late": _window_mean(_col(episodes, "collisions"), n - window, n)}


def cell_metrics(runs: list[dict]) -> dict:
    """One (variant, case) over its seeds."""
    out = {
        "seeds": len(runs),
        "test_sims": int(sum(r["collided"].size for r in runs)),
        "test_sims_with_collision": int(sum(r["collided"].sum() for r in runs)),
        "collided_share": summarise([r["collided"] for r in runs]),
        "collision_steps_per_test": summarise([r["collision_steps"] for r in runs]),
        "rms_dt_m": summarise([r["rms_dt"] for r in runs]),
        "reward_converged": summarise([r["reward_converged"] for r in runs]),
        "late_minus_best": summarise([[r["late_minus_best"]] for r in runs]),
        "best_episode": [r["best_episode"] for r in runs],
        "train_collisions_late": float(np.mean([r["train_collisions_late"] for r in runs])),
        "diagnostics": {k: {w: float(np.nanmean([r["diagnostics"][k][w] for r in runs]))
                            for w in ("at_best", "late")} for k in DIAGNOSTICS},
    }
    return out


def ablation_metrics(p: Params) -> tuple[dict, dict]:
    """(metrics for ``metrics/ch9_ablation.json``, every run's training rows for the figure).

    A (variant, case) with a missing run is listed under ``not_run`` and left out."""
    from selfconf.chapters.ch09.ablation import run_paths, variant_cfg

    ab = p.ch9_ablation
    cells, curves, not_run = {}, {}, []
    for variant in ab.variants:
        cfg = variant_cfg(p, variant)
        for case in ab.cases:
            runs, rows = [], []
            for seed in ab.seeds:
                paths = run_paths(p, variant, case, seed)
                if not (paths.train / EPISODES).exists() or not paths.eval.exists():
                    break
                episodes = read_json(paths.train / EPISODES)["episodes"]
                runs.append(run_metrics(episodes, read_json(paths.eval)["final"], cfg.eval.converged_after, ab.window))
                rows.append(episodes)
            if len(runs) < len(ab.seeds):
                not_run.append(f"{variant}/{case}")
                continue
            cells.setdefault(variant, {})[case] = cell_metrics(runs)
            curves.setdefault(variant, {})[case] = rows
    chosen = variant_cfg(p, ab.chosen)
    metrics = {"cases": list(ab.cases), "seeds": list(ab.seeds), "window": ab.window, "chosen": ab.chosen,
               "order": list(ab.variants),
               "chosen_setup": {"env": chosen.env.model_dump(), "naf": chosen.naf.model_dump(),
                                "scene": chosen.scene.model_dump()},
               "episodes": p.ch9.episodes, "n_sims": p.ch9.eval.n_sims, "variants": cells,
               "overrides": {v: ab.variants[v] for v in ab.variants}, "not_run": not_run,
               "supported": supported_variant(cells, list(ab.cases))}
    return metrics, curves


def supported_variant(cells: dict, cases: list[str]) -> str | None:
    """The variant with the fewest test simulations with a collision over ``cases`` (ties: lower
    mean RMS(d_t)); None until some variant has every case."""
    full = {v: c for v, c in cells.items() if all(case in c for case in cases)}
    if not full:
        return None

    def key(v: str):
        c = full[v]
        return (sum(c[k]["test_sims_with_collision"] for k in cases), float(np.mean([c[k]["rms_dt_m"]["mean"] for k in cases])))

    return min(sorted(full), key=key)


def fig_ablation(curves: dict, window: int, path) -> None:
    """Training reward (moving average, mean over seeds) and training collisions per episode, per
    variant and case."""
    from selfconf.report.plotting import subplots

    cases = sorted({c for v in curves.values() for c in v})
    fig, axes = subplots(2, len(cases), width=4.0 * len(cases), height=5.5, squeeze=False, sharex=True)
    for variant, per_case in curves.items():
        for j, case in enumerate(cases):
            if case not in per_case:
                continue
            for i, key in enumerate(("reward", "collisions")):
                series = [moving_average(_col(rows, key), window) for rows in per_case[case]]
                m = min(s.size for s in series)
                y = np.mean([s[:m] for s in series], axis=0)
                axes[i, j].plot(np.arange(m) + window, y, label=variant)
    for j, case in enumerate(cases):
        axes[0, j].set_title(f"{case}: training reward ({window}-episode mean over seeds)")
        axes[1, j].set_title(f"{case}: collision steps per training episode")
        axes[1, j].set_xlabel("episode")
        axes[0, j].set_yscale("symlog", linthresh=1e4)
    axes[0, 0].legend()
    fig.tight_layout()
    save_figure(fig, path)


def _ci(d: dict, digits: str = ".3g", scale: float = 1.0) -> str:
    lo, hi = d["ci95"]
    return f"{scale * d['mean']:{digits}} [{scale * lo:{digits}}, {scale * hi:{digits}}]"


def trained_with(m: dict, ch9_metrics: dict | None) -> str | None:
    """None when ``metrics/ch9.json`` was trained with the chosen setup (its recorded env and NAF
    settings equal the chosen variant's), else a sentence saying they predate it."""
    if ch9_metrics is None:
        return None
    import json

    rec = ch9_metrics.get("hyperparameters", {})
    want = {k: json.loads(json.dumps(m["chosen_setup"][k])) for k in ("env", "naf")}
    differ = []
    for part in ("env", "naf"):
        got = rec.get(part, {})
        differ += [f"{part}.{key}" for key in sorted(set(want[part]) | set(got)) if want[part].get(key) != got.get(key)]
    if not differ:
        return None
    return ("The committed Chapter 9-13 results (metrics/ch9.json onwards) were trained before this setup: "
            f"their recorded settings differ in {', '.join(differ)}; their re-run with it is pending.")


def overrides_text(over: dict) -> str:
    """A variant's overrides as ``key.path = value`` pairs ('ch9' when it has none)."""
    def walk(d: dict, prefix: str = ""):
        for k, v in d.items():
            if isinstance(v, dict):
                yield from walk(v, f"{prefix}{k}.")
            else:
                yield f"{prefix}{k} = {'null' if v is None else v}"

    return ", ".join(walk(over)) or "ch9"


def ablation_section(m: dict, thesis: dict, ch9_metrics: dict | None = None) -> list[str]:
    """The thesis_tables.md section: one row per variant and case, then the choice and its reason;
    ``ch9_metrics`` (``metrics/ch9.json``) tells whether the committed chapters used the choice."""

    out = ["## Chapter 9 ablation: why the agent collides", "",
           f"Each variant is `ch9` of params.yaml with the keys shown replaced, trained on "
           f"{', '.join(m['cases'])} at the thesis' {m['episodes']} episodes with seeds {m['seeds']} and tested "
           f"on the {m['n_sims']} test scenes of Chapter 9 (final policy). Intervals: 95% over seeds, tests "
           f"nested. late - best: last minus best {m['window']}-episode moving average of the training "
           "reward. Diagnostics: at the best / over the last episodes (V and tr P in scaled reward units).", ""]
    header = ["variant", "case", "tests with a collision", "collision steps per test", "RMS(d_t) m (thesis)",
              "converged R (thesis)", "late - best", "V", "mu at bound", "L diag at clamp", "loss"]
    rows = []
    for variant in m["order"]:
        for case in m["cases"]:
            c = m["variants"].get(variant, {}).get(case)
            if c is None:
                continue
            d = c["diagnostics"]
            rows.append([
                f"{variant} ({overrides_text(m['overrides'][variant])})", case,
                f"{c['test_sims_with_collision']} / {c['test_sims']}: {_ci(c['collided_share'], '.0f', 100)}%",
                _ci(c["collision_steps_per_test"], ".1f"),
                f"{_ci(c['rms_dt_m'])} ({thesis['rms_dt_m'][case]})",
                f"{_ci(c['reward_converged'])} ({thesis['reward'][case]})",
                _ci(c["late_minus_best"]),
                *(f"{d[k]['at_best']:.3g} / {d[k]['late']:.3g}" for k in ("v_mean", "mu_saturated", "l_diag_at_max", "loss")),
            ])
    out += table(header, rows) + [""]
    if m["not_run"]:
        out += [f"Not yet run (a seed missing): {', '.join(m['not_run'])}.", ""]
    sup, chosen = m["supported"], m["chosen"]
    rule = (f"(fewest test simulations with a collision over {', '.join(m['cases'])}; ties: lower mean "
            "RMS(d_t))")
    if sup is None:
        out.append(f"No variant has all its runs yet. Chapters 9-13 train with `ch9` of params.yaml, variant `{chosen}`.")
    elif sup == chosen:
        out.append(f"The ablation supports `{sup}` {rule}: `ch9` of params.yaml is that variant, and Chapters 9-13 "
                   "train with it.")
    else:
        out.append(f"The ablation supports `{sup}` {rule}, but `ch9` of params.yaml, which Chapters 9-13 train "
                   f"with, is `{chosen}`.")
    stale = trained_with(m, ch9_metrics)
    if stale:
        out += ["", stale]
    return out + [""]


def write_metrics(p: Params) -> Path:
    """The stage's work: metrics/ch9_ablation.json and the figure."""
    from selfconf.io import write_json
    from selfconf.report.plotting import figure_path

    metrics, curves = ablation_metrics(p)
    out = Path(p.metrics_dir) / "ch9_ablation.json"
    write_json(out, metrics)
    if curves:
        fig_ablation(curves, p.ch9_ablation.window, figure_path(p.figures_dir, "9.ablation"))
    return out
