"""DVC stage: Chapter 9 results over cases and seeds (Table 9.2, Figures 9.4-9.9).

    python pipeline/ch9_summary.py [--params params.yaml]

Reads every run's ``<data_dir>/ch9/train/<run>/episodes.json`` and ``<data_dir>/ch9/eval/<run>``
files and writes ``<metrics_dir>/ch9.json`` and Figures 9.4-9.9.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from selfconf.chapters.ch09 import figures as F
from selfconf.chapters.ch09.summary import summary
from selfconf.config import load_params
from selfconf.errors import run_main
from selfconf.io import load_npz, write_json
from selfconf.report.plotting import figure_path
from selfconf.rl.training import RunPaths


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    p = load_params(ap.parse_args(argv).params)
    cfg = p.ch9
    metrics, runs = summary(cfg, p.data_dir)
    metrics["hyperparameters"] = {"env": cfg.env.model_dump(), "reward": cfg.reward.model_dump(),
                                  "naf": cfg.naf.model_dump(), "episodes": cfg.episodes}
    write_json(Path(p.metrics_dir) / "ch9.json", metrics)
    for case, number in F.CASE_FIGURES.items():
        if case not in runs:
            continue
        trace = load_npz(RunPaths(Path(p.data_dir), case, cfg.seeds[0]).trace)
        trace["dt"] = cfg.env.control_dt
        F.fig_case(runs[case], trace, figure_path(p.figures_dir, number),
                   f"Fig {number}: results for {case.replace('case', 'Case ')}", cfg.eval.converged_after)
    if metrics["checkpoints"]:
        F.fig_checkpoints(metrics["checkpoints"], figure_path(p.figures_dir, "9.8"), cfg.eval.n_sims)
    pairs = {c: (runs[c], runs[f"{c}_random_init"]) for c in ("case2", "case4")
             if c in runs and f"{c}_random_init" in runs}
    if pairs:
        F.fig_random_init(pairs, figure_path(p.figures_dir, "9.9"))


if __name__ == "__main__":
    run_main(main)
