"""Figures 11.1-11.5, 11.7 and 11.8."""

from __future__ import annotations

import numpy as np

from selfconf.io import save_figure
from selfconf.planning.hybrid import DRL
from selfconf.report.plotting import MEAS_COLOR, REF_COLOR, subplots

STRATEGY_LABEL = {"e2e": "end-to-end", "hybrid": "hybrid (Algorithm 3)"}


def fig_planning_times(bench: dict, path, title: str):
    """Figure 11.1: SBL query time with and without the obstacle in the validity checker."""
    fig, ax = subplots(1, 1, width=5.5, height=3.4)
    data = [np.asarray(bench["with_s"]), np.asarray(bench["without_s"])]
    labels = [f"with obstacle\nmean {bench['with_mean_s']:.4f} s", f"without obstacle\nmean {bench['without_mean_s']:.4f} s"]
    ax.boxplot(data, tick_labels=labels, showfliers=True)
    ax.bar([1, 2], [d.mean() for d in data], width=0.5, alpha=0.3, color=[REF_COLOR, MEAS_COLOR])
    ax.set_yscale("log")
    ax.set_ylabel("planning time (s)")
    ax.set_title(title)
    fig.tight_layout()
    save_figure(fig, path)


def fig_indices_map(runs: dict, line: tuple[float, float, float], grid: tuple[int, int], path, title: str):
    """Figures 11.2-11.4: i_f and i_t per target, averaged over the repetitions, on the target grid;
    (a) end-to-end, (b) hybrid."""
    nx, ny = grid
    fig, axes = subplots(2, 2, width=8.0, height=5.6)
    x_lo, x_hi, half_w = line
    for row, s in enumerate(("e2e", "hybrid")):
        r = runs[s]
        for col, (key, label, cmap) in enumerate((("i_f", "i_f (%)", "Reds"), ("i_t", "i_t (m)", "Blues"))):
            ax = axes[row, col]
            vals = r[key].mean(axis=0).reshape(nx, ny)
            vmax = max(float(np.max(runs["e2e"][key].mean(axis=0))), float(np.max(runs["hybrid"][key].mean(axis=0))))
            im = ax.imshow(vals, origin="lower", aspect="auto", cmap=cmap, vmin=0.0, vmax=vmax,
                           extent=(-half_w, half_w, x_lo, x_hi))
            fig.colorbar(im, ax=ax, label=label)
            ax.set_title(f"({'ab'[row]}) {STRATEGY_LABEL[s]}: mean {label} = {float(np.mean(r[key])):.3g}")
            ax.set_xlabel("target y (m)")
            ax.set_ylabel("target x (m)")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    save_figure(fig, path)


def _drl_spans(ax, mode: np.ndarray, dt: float, label: str) -> None:
    on = np.flatnonzero(np.diff(np.concatenate([[0], (mode == DRL).astype(int), [0]])))
    for k, (a, b) in enumerate(zip(on[::2], on[1::2])):
        ax.axvspan(a * dt, b * dt, color="0.85", lw=0, label=label if k == 0 else None)


def fig_distances(tr: dict, dt: float, epsilon: float, path, title: str, labels=("e2e", "hybrid"),
                  names=None, modes: bool = True):
    """Figures 11.5 / 11.8: d_t, d_o1, d_o2 over an episode for two strategies (the threshold
    epsilon; the steps where DRL drives shaded)."""
    names = names or STRATEGY_LABEL
    fig, axes = subplots(2, 1, width=7.0, height=5.2, sharex=True)
    for ax, s, letter in zip(axes, labels, "ab"):
        t = np.arange(len(tr[f"{s}_d_target"])) * dt
        if modes and f"{s}_mode" in tr and np.any(tr[f"{s}_mode"] != DRL):
            _drl_spans(ax, tr[f"{s}_mode"], dt, "DRL drives")
        ax.plot(t, tr[f"{s}_d_target"], color="k", label="d (target)")
        ax.plot(t, tr[f"{s}_d_obstacle1"], color=REF_COLOR, label="d_o1 (sphere)")
        ax.plot(t, tr[f"{s}_d_obstacle2"], color=MEAS_COLOR, label="d_o2 (box)")
        if epsilon is not None:
            ax.axhline(epsilon, color="0.4", ls="--", lw=0.9, label="epsilon")
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.set_ylabel("distance (m)")
        ax.set_title(f"({letter}) {names[s]}")
        ax.legend(loc="upper right", ncol=3)
    axes[-1].set_xlabel("t (s)")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    save_figure(fig, path)


def fig_weld(w: dict, dt: float, path, title: str):
    """Figure 11.7: the end-effector's path (black) over the weld points, the obstacles' paths
    (red: sphere, blue: box), top view and height; the hybrid's first run."""
    fig, axes = subplots(1, 2, width=9.0, height=4.0)
    pe, o1, o2, pts = w["hybrid_p_e"], w["hybrid_p_obstacle"], w["hybrid_p_obstacle2"], w["weld_points"]
    ax = axes[0]
    ax.plot(o1[:, 1], o1[:, 0], color=REF_COLOR, lw=0.8, label="sphere")
    ax.plot(o2[:, 1], o2[:, 0], color=MEAS_COLOR, lw=0.8, label="box")
    ax.plot(pe[:, 1], pe[:, 0], color="k", lw=1.0, label="end effector")
    ax.scatter(pts[:, 1], pts[:, 0], marker="x", color="tab:green", zorder=3, label="weld points")
    ax.set_xlabel("y (m)")
    ax.set_ylabel("x (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"top view: {int(w['hybrid_welds'][0])} of {len(pts)} points welded")
    ax.legend(loc="best")
    ax = axes[1]
    t = np.arange(len(pe)) * dt
    _drl_spans(ax, w["hybrid_mode"], dt, "DRL drives")
    ax.plot(t, w["hybrid_d_target"], color="k", label="d (target)")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("distance to the current weld point (m)")
    ax.legend(loc="upper right")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    save_figure(fig, path)
