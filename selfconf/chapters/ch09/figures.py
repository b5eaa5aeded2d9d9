"""Figures of Chapter 9: reward surfaces (9.1, 9.2), training and test results (9.4-9.9), frames (9.10)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import seaborn as sns

from selfconf.config import RewardCfg
from selfconf.envs.reward import obstacle_term, reward_terms
from selfconf.io import save_figure
from selfconf.report.plotting import MEAS_COLOR, REF_COLOR, subplots

#: Thesis figure number of each case's results figure.
CASE_FIGURES = {"case1": "9.4", "case2": "9.5", "case3": "9.6", "case4": "9.7"}


def fig_reward_section(cfg: RewardCfg, path, target=(0.5, 0.5), obstacle=(0.1, 0.0),
                       obstacle_radius: float = 0.25, half_width: float = 1.0, n: int = 161):
    """Figure 9.1: -(c1 R_T + c3 R_O) with R_O of (9.9) for a point robot on the planar section
    (target at (0.5, 0.5), obstacle centred at (0.1, 0), as in Sec 9.2.3)."""
    x = np.linspace(-half_width, half_width, n)
    X, Y = np.meshgrid(x, x)
    d_t = np.hypot(X - target[0], Y - target[1])
    d_o = np.hypot(X - obstacle[0], Y - obstacle[1]) - obstacle_radius
    r_t, _, _ = reward_terms(d_t, np.zeros(X.shape + (1,)), d_o, cfg)
    R = -(cfg.c1 * r_t + cfg.c3 * obstacle_term(d_o, cfg.d_ref, cfg.p))
    fig = _surface(X, Y, [(R, "viridis", 1.0)], "x (m)", "y (m)", "r",
                   "Fig 9.1: reward on the planar section (point robot, R_T and R_O terms)")
    save_figure(fig, path)


def fig_reward_components(cfg: RewardCfg, path, half_width: float = 1.0, n: int = 121):
    """Figure 9.2: R_T (grey), k_r R_T (cyan) and R_O of (9.10) at contact (blue), target at (0, 0),
    with c3 = 1 as in the caption."""
    x = np.linspace(-half_width, half_width, n)
    X, Y = np.meshgrid(x, x)
    d_t = np.hypot(X, Y)
    unit = cfg.model_copy(update={"c3": 1.0})
    r_t, _, r_o = reward_terms(d_t, np.zeros(X.shape + (1,)), np.zeros_like(X), unit)
    fig = _surface(X, Y, [(r_t, "Greys", 0.6), (cfg.k_r * r_t, "GnBu", 0.5), (r_o, "Blues", 0.35)],
                   "x (m)", "y (m)", "value",
                   f"Fig 9.2: R_T, k_r R_T (k_r={cfg.k_r:g}) and R_O at contact (c3 = 1)")
    save_figure(fig, path)


def _surface(X, Y, layers, xl, yl, zl, title):
    from selfconf.report.plotting import setup
    import matplotlib.pyplot as plt

    setup()
    fig = plt.figure(figsize=(6.0, 4.6))
    ax = fig.add_subplot(projection="3d")
    for Z, cmap, alpha in layers:
        ax.plot_surface(X, Y, Z, cmap=cmap, alpha=alpha, linewidth=0, antialiased=False, rstride=2, cstride=2)
    ax.set_xlabel(xl)
    ax.set_ylabel(yl)
    ax.set_zlabel(zl)
    ax.set_title(title)
    return fig


def _episodes_frame(runs, key: str) -> pd.DataFrame:
    return pd.DataFrame([{"episode": r["episode"], "seed": run["seed"], key: r[key]}
                         for run in runs for r in run["episodes"]])


def fig_case(runs: list[dict], traces: dict, path, title: str, converged_after: int):
    """Figures 9.4-9.7: reward and mean loss per training episode (mean and 95% band over seeds,
    thin lines per seed), and the distances over one test episode of the trained policy."""
    fig, ax = subplots(2, 2, width=8.0, height=5.6)
    for key, a, label in (("reward", ax[0, 0], "total reward"), ("loss", ax[0, 1], "mean loss")):
        df = _episodes_frame(runs, key).dropna()
        sns.lineplot(df, x="episode", y=key, ax=a, errorbar=("ci", 95), color=MEAS_COLOR, n_boot=200, seed=0)
        sns.lineplot(df, x="episode", y=key, units="seed", estimator=None, ax=a, lw=0.4, alpha=0.35, color="grey")
        a.set_ylabel(label)
        if key == "loss" and (df[key] > 0).all():
            a.set_yscale("log")
    ax[0, 0].axvline(converged_after, color="k", lw=0.6, ls=":")
    t = np.arange(traces["d_target"].shape[1]) * traces["dt"]
    ax[1, 0].plot(t, traces["d_target"][0], color=MEAS_COLOR)
    ax[1, 0].set_ylabel("tip-target distance d_t (m)")
    ax[1, 1].plot(t, traces["d_obstacle"][0], color=REF_COLOR)
    ax[1, 1].axhline(0.0, color="k", lw=0.6)
    ax[1, 1].set_ylabel("robot-obstacle distance d_O (m)")
    for a in ax[1]:
        a.set_xlabel(f"time (s), test episode of seed {runs[0]['seed']}")
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, path)


def fig_checkpoints(ck: dict, path, n_sims: int):
    """Figure 9.8: RMS(d_t) (top) and collision count (bottom) of the checkpoints, each averaged
    over the test simulations; mean over seeds with the per-seed curves."""
    fig, ax = subplots(2, 1, width=6.5, height=5.0, sharex=True)
    ep = np.asarray(ck["episode"])
    for a, key, label in ((ax[0], "rms_dt_m", "RMS(d_t) (m)"), (ax[1], "collisions", "collision count")):
        for row in ck[f"{key}_per_seed"]:
            a.plot(ep, row, color="grey", lw=0.5, alpha=0.5)
        a.plot(ep, ck[key], color=MEAS_COLOR, marker="o", ms=2.5)
        a.set_ylabel(label)
    ax[1].set_xlabel("training episode")
    ax[0].set_title(f"Fig 9.8: checkpoints every {int(ep[1] - ep[0]) if ep.size > 1 else 0} episodes, "
                    f"{n_sims} test simulations each")
    fig.tight_layout()
    save_figure(fig, path)


def fig_random_init(pairs: dict, path):
    """Figure 9.9: training reward per episode, fixed home configuration vs random initial one."""
    fig, ax = subplots(1, len(pairs), width=4.0 * len(pairs), height=3.4, squeeze=False)
    for a, (case, (fixed, rand)) in zip(ax[0], pairs.items()):
        for runs, colour, label in ((fixed, MEAS_COLOR, "home configuration"), (rand, REF_COLOR, "random configuration")):
            df = _episodes_frame(runs, "reward")
            sns.lineplot(df, x="episode", y="reward", ax=a, errorbar=("ci", 95), color=colour, label=label,
                         n_boot=200, seed=0)
        a.set_title(case)
    fig.suptitle("Fig 9.9: reward per episode, fixed vs random initial configuration")
    fig.tight_layout()
    save_figure(fig, path)


def fig_frames(frames: list[np.ndarray], times: list[float], path, title: str):
    """Figure 9.10: rendered frames of a trained policy's test episode."""
    fig, ax = subplots(1, len(frames), width=2.6 * len(frames), height=2.4, squeeze=False)
    for a, img, t in zip(ax[0], frames, times):
        a.imshow(img)
        a.set_axis_off()
        a.set_title(f"t = {t:.1f} s")
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, path)


def fig_unavailable(path, message: str):
    """A figure that states why it could not be produced here."""
    fig, ax = subplots(1, 1, width=6.0, height=1.2)
    ax.set_axis_off()
    ax.text(0.5, 0.5, message, ha="center", va="center", wrap=True)
    save_figure(fig, path)
