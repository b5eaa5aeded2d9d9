"""One plotting style for every reproduced figure (matplotlib Agg backend + seaborn theme).

Figures are named after their thesis number (``figures/fig_5_4.png``) and saved through
:func:`selfconf.io.save_figure`, which strips the PNG metadata that would change between runs.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import seaborn as sns  # noqa: E402

from selfconf.io import save_figure  # noqa: E402

#: Colours used throughout: reference signals red, measured signals blue (as in the thesis).
REF_COLOR = "tab:red"
MEAS_COLOR = "tab:blue"


def setup() -> None:
    """Apply the project style; idempotent."""
    sns.set_theme(context="paper", style="whitegrid", font="DejaVu Sans")
    plt.rcParams.update({"figure.dpi": 110, "axes.titlesize": 9, "axes.labelsize": 8,
                         "legend.fontsize": 7, "lines.linewidth": 1.1})


def figure_path(fig_dir, number: str):
    """``figures/fig_5_4.png`` for thesis figure number ``"5.4"``."""
    from pathlib import Path

    return Path(fig_dir) / f"fig_{number.replace('.', '_')}.png"


def subplots(nrows: int = 1, ncols: int = 1, width: float = 7.0, height: float = 4.0, **kw):
    setup()
    return plt.subplots(nrows, ncols, figsize=(width, height), **kw)


def smooth(y: np.ndarray, w: int = 10) -> np.ndarray:
    """The ``w``-point moving average of ``y`` (``y`` itself when shorter than ``w``)."""
    if y.size < w:
        return y
    return np.convolve(y, np.ones(w) / w, mode="valid")


def seed_lines(ax, seed_rows: list[list[dict]], key: str, color, label: str) -> None:
    """One thin smoothed line per seed and their smoothed mean, of the rows' ``key``."""
    Y = np.array([[r[key] for r in rows] for rows in seed_rows], float)
    for y in Y:
        s = smooth(y)
        ax.plot(np.arange(1, s.size + 1) + (y.size - s.size), s, color=color, lw=0.5, alpha=0.35)
    m = smooth(Y.mean(axis=0))
    ax.plot(np.arange(1, m.size + 1) + (Y.shape[1] - m.size), m, color=color, lw=1.3,
            label=f"{label} ({len(Y)} seeds)")


def fig_learning(rows: list[list[dict]], path, title: str):
    """The reward per training episode, one thin line per seed and their mean (Figures 12.3, 13.7)."""
    fig, ax = subplots(1, 1, width=6.5, height=3.4)
    seed_lines(ax, rows, "reward", MEAS_COLOR, "NAF")
    ax.set_xlabel("episode")
    ax.set_ylabel("total reward (9.6)")
    ax.legend(loc="lower right")
    ax.set_title(title)
    fig.tight_layout()
    save_figure(fig, path)
