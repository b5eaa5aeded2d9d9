"""DVC stage: Chapter 10 results (Tables 10.1-10.2, Figures 10.2-10.7).

    python pipeline/ch10_summary.py [--params params.yaml]

Reads the transfer runs' ``<data_dir>/ch10/train/<run>/episodes.json`` and the ex-novo runs of
Chapter 9, writes ``<metrics_dir>/ch10.json`` and Figures 10.2-10.7 (a Table 10.2 case whose runs
are missing gets a figure saying so).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from selfconf.chapters.ch10 import figures as F
from selfconf.chapters.ch10.summary import summary
from selfconf.config import load_params
from selfconf.errors import run_main
from selfconf.io import write_json
from selfconf.report.plotting import figure_path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    p = load_params(ap.parse_args(argv).params)
    metrics, runs, scal = summary(p)
    write_json(Path(p.metrics_dir) / "ch10.json", metrics)
    t = p.ch10.table_10_1
    for mode in t.modes:
        F.fig_transfer(runs, mode, p.ch10.window, figure_path(p.figures_dir, F.MODE_FIGURES[mode]),
                       f"Fig {F.MODE_FIGURES[mode]}: {t.target} from {t.source}, {F.LABELS[mode]} vs ex novo")
    for run in p.ch10.table_10_2:
        number = F.CASE_FIGURES[run.case]
        F.fig_scalability(scal.get(run.case), p.ch10.window, figure_path(p.figures_dir, number),
                          f"Fig {number}: {run.case} (from {run.source}), reward per training episode")


if __name__ == "__main__":
    run_main(main)
