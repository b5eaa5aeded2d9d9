"""DVC stage: Chapter 10 results (Table 10.1, Figures 10.2-10.4).

    python pipeline/ch10_summary.py [--params params.yaml]

Reads the transfer runs' ``<data_dir>/ch10/train/<run>/episodes.json`` and the ex-novo runs of
Chapter 9, writes ``<metrics_dir>/ch10.json`` and Figures 10.2-10.4.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from selfconf.config import load_params
from selfconf.io import write_json
from selfconf.report import figures_ch10 as F
from selfconf.report.plotting import figure_path
from selfconf.report.summary_ch10 import summary


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    p = load_params(ap.parse_args(argv).params)
    metrics, runs = summary(p)
    write_json(Path(p.metrics_dir) / "ch10.json", metrics)
    t = p.ch10.table_10_1
    for mode in t.modes:
        F.fig_transfer(runs, mode, p.ch10.window, figure_path(p.figures_dir, F.MODE_FIGURES[mode]),
                       f"Fig {F.MODE_FIGURES[mode]}: {t.target} from {t.source}, {F.LABELS[mode]} vs ex novo")


if __name__ == "__main__":
    main()
