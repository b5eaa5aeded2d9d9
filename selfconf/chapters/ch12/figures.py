"""Figures 12.3-12.7: the learning curve, and the joint speed references and the tracking of one
run of each experiment set (DRL and MPC on the same reference)."""

from __future__ import annotations

import numpy as np

from selfconf.io import save_figure
from selfconf.report.plotting import MEAS_COLOR, REF_COLOR, subplots
from selfconf.robots import ur5

COLORS = {"drl": MEAS_COLOR, "mpc": "tab:green"}
LABELS = {"drl": "DRL", "mpc": "MPC"}


def fig_joint_speeds(traces: dict, dt: float, path, title: str):
    """qdot* of the six joints over the run, DRL and MPC (Figures 12.4, 12.6)."""
    fig, axes = subplots(3, 2, width=7.5, height=6.0, sharex=True)
    for j, ax in enumerate(axes.T.ravel()):
        for c in ("drl", "mpc"):
            u = traces[f"{c}_action"]
            ax.plot(np.arange(len(u)) * dt, u[:, j], color=COLORS[c], lw=0.8, label=LABELS[c])
        ax.set_ylabel(f"{ur5.JOINT_NAMES[j]} (rad/s)")
    axes[0, 0].legend(loc="upper right")
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    save_figure(fig, path)


def fig_tracking(traces: dict, dt: float, path, title: str):
    """x, y, z of p* and p_e over the run, DRL and MPC (Figures 12.5, 12.7)."""
    fig, axes = subplots(3, 1, width=7.0, height=6.0, sharex=True)
    ref = traces["drl_p_target"]
    t = np.arange(len(ref)) * dt
    for i, ax in enumerate(axes):
        ax.plot(t, ref[:, i], color=REF_COLOR, lw=1.0, label="p*")
        for c in ("drl", "mpc"):
            ax.plot(t, traces[f"{c}_p_e"][:, i], color=COLORS[c], lw=0.8, label=f"p_e {LABELS[c]}")
        ax.set_ylabel(f"{'xyz'[i]} (m)")
    axes[0].legend(loc="upper right", ncol=3)
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title(title)
    fig.tight_layout()
    save_figure(fig, path)
