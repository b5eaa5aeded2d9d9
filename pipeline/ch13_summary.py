"""DVC stage: Chapter 13 results (Figures 13.7-13.9 and the C13.* metrics).

    python pipeline/ch13_summary.py [--params params.yaml]

Reads the VT6 training (``ch13_train``) and the replay's bags (``ch13_replay``, or the user's
recording named by ``ch13.replay.real_bag``); writes ``<metrics_dir>/ch13.json`` and the figures.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from selfconf.chapters.ch13 import figures as F
from selfconf.chapters.ch13.summary import summary
from selfconf.config import load_params
from selfconf.errors import run_main
from selfconf.io import write_json
from selfconf.report.plotting import figure_path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    args = ap.parse_args(argv)
    p = load_params(args.params)
    metrics, rows, traces = summary(p)
    write_json(Path(p.metrics_dir) / "ch13.json", metrics)
    fig = lambda n: figure_path(p.figures_dir, n)  # noqa: E731
    F.fig_training(rows, fig("13.7"), "Fig 13.7: Epson VT6, cumulative reward per training episode")
    F.fig_paths(traces, metrics["replay"]["delay_s"], fig("13.8"),
                "Fig 13.8: end-effector position, virtual and real VT6, and the reference")
    F.fig_distances(traces, fig("13.9"), "Fig 13.9: distances to the target and to the obstacle")
    r = metrics["replay"]
    print(f"ch13: delay {r['delay_s']:.3f} s; aligned RMS error {1e3 * r['aligned']['rms']:.1f} mm "
          f"(raw {1e3 * r['raw']['rms']:.1f} mm)")


if __name__ == "__main__":
    run_main(main)
