"""One plotting style for every reproduced figure (matplotlib Agg backend + seaborn theme).

Figures are named after their thesis number (``figures/fig_5_4.png``) and saved through
:func:`selfconf.io.save_figure`, which strips the PNG metadata that would change between runs.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import seaborn as sns  # noqa: E402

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
