"""DVC stage: Chapter 6 results over costs and seeds (Figures 6.3-6.6, claims C6.*).

    python pipeline/ch6_summary.py [--params params.yaml]

Reads every run's ``<data_dir>/ch6/train/<run>/episodes.json`` and ``<data_dir>/ch6/eval/<run>``
files, runs the fixed-structure baselines on the validation set, and writes
``<metrics_dir>/ch6.json``, Figures 6.3-6.6 (the thesis' costs) and ``fig_6_sweep.png`` (every cost
trained: the centralized fraction and the switches against the cost).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from selfconf.chapters.ch06 import figures as F
from selfconf.chapters.ch06.specs import cost_text, run_paths
from selfconf.chapters.ch06.summary import summary
from selfconf.config import load_params
from selfconf.errors import run_main
from selfconf.io import load_npz, write_json
from selfconf.report.plotting import figure_path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    p = load_params(ap.parse_args(argv).params)
    cfg = p.ch6
    metrics, runs, _ = summary(p)
    metrics["hyperparameters"] = {"reward": cfg.reward.model_dump(), "episode": cfg.episode.model_dump(),
                                  "naf": cfg.naf.model_dump(), "episodes": cfg.episodes}
    write_json(Path(p.metrics_dir) / "ch6.json", metrics)
    thesis = [cost_text(c) for c in cfg.thesis_costs]
    traces = {c: [load_npz(run_paths(p.data_dir, c, s).trace) for s in cfg.seeds] for c in thesis}
    first, last = thesis[0], thesis[-1]
    traj = cfg.validation.trajectories[cfg.validation.figure_trajectory]
    F.fig_trajectory(traces[first][0], figure_path(p.figures_dir, "6.3"),
                     f"Fig 6.3: q0* = {traj.q0_ref_deg}, q_tm* = {traj.q_tm_deg} deg, t_m = {traj.t_m:g} s, "
                     f"q0 = {traj.q0_deg} deg (policy of cost {first}, seed {cfg.seeds[0]})")
    F.fig_rewards({c: runs[c] for c in thesis}, figure_path(p.figures_dir, "6.4"), cfg.trend_degree)
    F.fig_policies(traces, metrics, figure_path(p.figures_dir, "6.5"), cfg.episode.decision_dt)
    F.fig_torques(traces[last][0], figure_path(p.figures_dir, "6.6"),
                  f"Fig 6.6: joint torques on the validation trajectory, policy of cost {last} "
                  f"(seed {cfg.seeds[0]}); dotted: switches")
    F.fig_cost_sweep(metrics, figure_path(p.figures_dir, "6.sweep"))


if __name__ == "__main__":
    run_main(main)
