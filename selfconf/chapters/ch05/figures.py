"""Figures 5.4-5.14: one function per thesis figure, each taking logged arrays and a path.

Logs are the dictionaries of :meth:`selfconf.control.switched.SimResult.arrays` (or the same keys
read back from the stage's ``.npz``).
"""

from __future__ import annotations

import numpy as np

from selfconf.io import save_figure
from selfconf.report.plotting import MEAS_COLOR, REF_COLOR, subplots


def _joints(log) -> int:
    return log["q"].shape[1]


def fig_tracking(log, path, title: str, derivative: str = "q"):
    """Position and velocity (``derivative="q"``) or velocity and acceleration (``"qd"``) of every
    joint with their references (Figs 5.4, 5.10)."""
    n = _joints(log)
    pairs = [("q", "qr", "q [rad]"), ("qd", "qdr", "qd [rad/s]")] if derivative == "q" else \
        [("qd", "qdr", "qd [rad/s]"), ("qdd", "qddr", "qdd [rad/s^2]")]
    fig, axes = subplots(2, n, width=3.0 * n, height=4.5, sharex=True, squeeze=False)
    for j in range(n):
        for r, (meas, ref, label) in enumerate(pairs):
            ax = axes[r, j]
            ax.plot(log["t"], log[ref][:, j], color=REF_COLOR, label="reference")
            ax.plot(log["t"], log[meas][:, j], color=MEAS_COLOR, ls="--", label="measured")
            ax.set_ylabel(label)
            ax.set_title(f"joint {j + 1}")
        axes[1, j].set_xlabel("t [s]")
    axes[0, 0].legend()
    fig.suptitle(title, fontsize=9)
    return save_figure(fig, path)


def fig_references(log, path, title: str):
    """Joint position references q* (Figs 5.7, 5.11)."""
    n = _joints(log)
    fig, ax = subplots(1, 1, width=6, height=3)
    for j in range(n):
        ax.plot(log["t"], log["qr"][:, j], label=f"q*_{j + 1}")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("rad")
    ax.legend()
    ax.set_title(title)
    return save_figure(fig, path)


def fig_sliding(log, path, title: str, parts: bool = False):
    """Sigma_j (Figs 5.8, 5.13); with ``parts`` also s_j and phi_j (Fig 5.6)."""
    n = _joints(log)
    rows = ("Sigma", "s", "phi") if parts else ("Sigma",)
    fig, axes = subplots(len(rows), n, width=3.0 * n, height=2.0 * len(rows) + 0.6, sharex=True, squeeze=False)
    for r, key in enumerate(rows):
        for j in range(n):
            ax = axes[r, j]
            ax.plot(log["t"], log[key][:, j], color=MEAS_COLOR)
            ax.set_title(f"{key}_{j + 1}")
        axes[r, 0].set_ylabel(key)
    for j in range(n):
        axes[-1, j].set_xlabel("t [s]")
    fig.suptitle(title, fontsize=9)
    return save_figure(fig, path)


def fig_vga_switching(log, path, P_up: float, P_down: float):
    """Fig 5.5: reduction ratio k_r(t), metric J with threshold P, switching signal sigma."""
    fig, axes = subplots(3, 1, width=6, height=6, sharex=True)
    axes[0].plot(log["t"], log["k_r"][:, 0], color=MEAS_COLOR)
    axes[0].set_ylabel("k_r")
    axes[1].plot(log["t"], log["J"], color=MEAS_COLOR, label="J(eta_hat_sigma)")
    axes[1].axhline(P_up, color=REF_COLOR, ls="--", label=f"P = {P_up:g}")
    if P_down != P_up:
        axes[1].axhline(P_down, color="tab:green", ls="--", label=f"P_down = {P_down:g}")
    axes[1].set_ylim(0, 4 * P_up)
    axes[1].set_ylabel("J")
    axes[1].legend()
    axes[2].step(log["t"], log["sigma"], where="post", color=MEAS_COLOR)
    axes[2].set_yticks([1, 2])
    axes[2].set_ylabel("sigma")
    axes[2].set_xlabel("t [s]")
    return save_figure(fig, path)


def fig_comau_panel(log, path, pe, pe_ref, P_tau: float, P_qd: float, title: str):
    """Figs 5.9 / 5.12: operative-space tracking, metric J with both thresholds (log scale),
    torques, switching signal."""
    fig, axes = subplots(2, 2, width=9, height=6)
    ax = axes[0, 0]
    ax.plot(pe_ref[:, 0], pe_ref[:, 1], color=REF_COLOR, label="p_e*")
    ax.plot(pe[:, 0], pe[:, 1], color=MEAS_COLOR, ls="--", label="p_e")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend()
    ax = axes[0, 1]
    ax.semilogy(log["t"], np.maximum(log["J"], 1e-6), color=MEAS_COLOR, label="J")
    ax.axhline(P_tau, color=REF_COLOR, ls="--", label=f"P_tau = {P_tau:g}")
    ax.axhline(P_qd, color="tab:green", ls="--", label=f"P_qdot = {P_qd:g}")
    ax.set_xlabel("t [s]")
    ax.legend()
    ax = axes[1, 0]
    for j in range(_joints(log)):
        ax.plot(log["t"], log["tau"][:, j], label=f"tau_{j + 1}")
    ax.set_ylabel("N m")
    ax.set_xlabel("t [s]")
    lim = np.percentile(np.abs(log["tau"]), 99.5) * 1.3
    ax.set_ylim(-lim, lim)
    ax.legend()
    ax = axes[1, 1]
    ax.step(log["t"], log["sigma"], where="post", color=MEAS_COLOR)
    ax.set_yticks([1, 2])
    ax.set_ylim(0.8, 2.2)
    ax.set_ylabel("sigma")
    ax.set_xlabel("t [s]")
    fig.suptitle(title, fontsize=9)
    return save_figure(fig, path)


def fig_profiles(rows, path):
    """Fig 5.14: Table 5.5 as bars, dec.-only vs switched (eta_1) and cen.-only vs switched (eta_2)."""
    import pandas as pd
    import seaborn as sns

    df = pd.DataFrame(rows)
    labels = [f"{x:g}" for x in df["qdd_max"]]
    fig, axes = subplots(1, 2, width=10, height=3.6)
    for ax, (a, b, unit) in zip(axes, (("eta1_dec", "eta1_sw", "eta_1 RMS [N m]"),
                                        ("eta2_cen", "eta2_sw", "eta_2 RMS [rad/s^2]"))):
        long = pd.DataFrame({"qdd_max": labels * 2,
                             "value": list(df[a]) + list(df[b]),
                             "scheme": [a.split("_")[1]] * len(df) + ["sw"] * len(df)})
        sns.barplot(long, x="qdd_max", y="value", hue="scheme", ax=ax)
        ax.set_xlabel("qdd_max [rad/s^2]")
        ax.set_ylabel(unit)
        ax.tick_params(axis="x", rotation=45)
    return save_figure(fig, path)
