"""DVC stage: Chapter 12 results (Figures 12.3-12.7, Tables 12.2-12.3, the test of Sec 12.3.1).

    python pipeline/ch12_summary.py [--params params.yaml]

Reads the trainings' episodes.json, the test results and the experiment sets; writes
``<metrics_dir>/ch12.json`` and Figures 12.3-12.7.
"""

from __future__ import annotations

from pathlib import Path

from _ch12 import parse

from selfconf.chapters.ch12 import figures as F
from selfconf.chapters.ch12.summary import summary
from selfconf.errors import run_main
from selfconf.io import write_json
from selfconf.report.plotting import fig_learning, figure_path


def main(argv=None):
    p, _ = parse(__doc__, argv, seed=False)
    metrics, rows, traces = summary(p)
    write_json(Path(p.metrics_dir) / "ch12.json", metrics)
    dt = p.ch12.env.control_dt
    fig_learning(rows, figure_path(p.figures_dir, "12.3"), "Fig 12.3: UR5 teleoperation, reward per training episode")
    for name, (fs, ft), what in (("set1", ("12.4", "12.5"), "Set 1 (DRL live, MPC on the recording)"),
                                 ("set2", ("12.6", "12.7"), "Set 2 (MPC live, faster reference, DRL on the recording)")):
        F.fig_joint_speeds(traces[name], dt, figure_path(p.figures_dir, fs), f"Fig {fs}: joint speed references, {what}")
        F.fig_tracking(traces[name], dt, figure_path(p.figures_dir, ft), f"Fig {ft}: reference tracking, {what}")


if __name__ == "__main__":
    run_main(main)
