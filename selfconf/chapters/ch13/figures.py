"""Figures 13.7-13.9: the VT6's training, and the virtual against the real side of the replay."""

from __future__ import annotations

import numpy as np

from selfconf.io import save_figure
from selfconf.report.plotting import MEAS_COLOR, REF_COLOR, fig_learning, subplots

REAL_COLOR = "tab:cyan"


def fig_training(rows: list[dict], path, title: str):
    """Figure 13.7: the reward per episode of the VT6's training (Chapter 12's learning-curve plot)."""
    fig_learning([rows], path, title)


def fig_paths(tr: dict, delay_s: float, path, title: str):
    """Figure 13.8: x, y, z of the end effector, virtual (blue) and real (cyan), and the reference
    (red: the current weld point)."""
    fig, axes = subplots(3, 1, width=7.0, height=6.0, sharex=True)
    for i, ax in enumerate(axes):
        ax.step(tr["t_v"], tr["target"][:, i], where="post", color=REF_COLOR, lw=1.0, label="reference")
        ax.plot(tr["t_v"], tr["p_v"][:, i], color=MEAS_COLOR, lw=1.0, label="virtual")
        ax.plot(tr["t_r"], tr["p_r"][:, i], color=REAL_COLOR, lw=1.0, ls="--", label="real")
        ax.set_ylabel(f"{'xyz'[i]} (m)")
    axes[0].legend(loc="upper right", ncol=3)
    axes[0].set_title(f"{title} (measured delay {delay_s:.2f} s)")
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    save_figure(fig, path)


def fig_distances(tr: dict, path, title: str):
    """Figure 13.9: distance end effector - target (black) and robot - obstacle (red), virtual
    (solid) and real (dashed)."""
    fig, ax = subplots(1, 1, width=7.0, height=3.6)
    ax.plot(tr["t_v"], tr["d_target_v"], color="k", lw=1.0, label="target, virtual")
    ax.plot(tr["t_r"], tr["d_target_r"], color="k", lw=0.9, ls="--", label="target, real")
    ax.plot(tr["t_v"], tr["d_obstacle_v"], color=REF_COLOR, lw=1.0, label="obstacle, virtual")
    ax.plot(tr["t_r"], tr["d_obstacle_r"], color=REF_COLOR, lw=0.9, ls="--", label="obstacle, real")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("distance (m)")
    ax.legend(loc="upper right", ncol=2)
    ax.set_title(title)
    fig.tight_layout()
    save_figure(fig, path)
