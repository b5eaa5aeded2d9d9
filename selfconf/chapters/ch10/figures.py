"""Figures 10.2-10.4: reward, reaching performance RMS(d_t) and collision count per training
episode of a transfer mode against the ex-novo training (mean over seeds, 10-episode moving
average; the thin lines are the seeds)."""

from __future__ import annotations

from selfconf.io import save_figure
from selfconf.report.plotting import MEAS_COLOR, REF_COLOR, seed_lines, subplots

#: Thesis figure of each Table 10.2 case.
CASE_FIGURES = {"case5": "10.5", "case6": "10.6", "case7": "10.7"}
MODE_COLORS = {"ex_novo": REF_COLOR, "model": "tab:green", "experience": MEAS_COLOR, "both": "tab:purple"}
#: Thesis figure of each transfer mode.
MODE_FIGURES = {"model": "10.2", "experience": "10.3", "both": "10.4"}
LABELS = {"ex_novo": "ex novo", "model": "model transfer", "experience": "experience transfer",
          "both": "model + experience transfer"}


def fig_transfer(runs: dict, mode: str, window: tuple[int, int], path, title: str):
    fig, axes = subplots(3, 1, width=6.5, height=6.0, sharex=True)
    for key, ax, label in (("reward", axes[0], "reward"), ("rms_dt", axes[1], "RMS(d_t) (m)"),
                           ("collisions", axes[2], "collision steps")):
        for name, color in (("ex_novo", REF_COLOR), (mode, MEAS_COLOR)):
            seed_lines(ax, runs[name], key, color, LABELS[name])
        ax.axvspan(*window, color="0.92", lw=0)
        ax.set_ylabel(label)
    axes[0].legend(loc="lower right")
    axes[-1].set_xlabel("episode (shaded: the window of Eqs 10.1-10.2)")
    axes[0].set_title(title)
    fig.tight_layout()
    save_figure(fig, path)


def fig_scalability(runs: dict | None, window: tuple[int, int], path, title: str):
    """Figures 10.5-10.7: reward per training episode of each mode (10-episode moving average,
    mean over seeds; thin lines: the seeds)."""
    fig, ax = subplots(1, 1, width=6.5, height=3.6)
    if runs is None:
        ax.text(0.5, 0.5, "not yet run", ha="center", va="center", transform=ax.transAxes)
        ax.set_axis_off()
    else:
        for name, seed_rows in runs.items():
            seed_lines(ax, seed_rows, "reward", MODE_COLORS.get(name, "0.3"), LABELS[name])
        ax.axvspan(*window, color="0.92", lw=0)
        ax.set_xlabel("episode (shaded: the window of Eq 10.1)")
        ax.set_ylabel("reward")
        ax.legend(loc="lower right")
    ax.set_title(title)
    fig.tight_layout()
    save_figure(fig, path)
