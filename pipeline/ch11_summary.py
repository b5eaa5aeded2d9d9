"""DVC stage: Chapter 11 results (Figures 11.1-11.5, 11.7, 11.8 and the C11.* metrics).

    python pipeline/ch11_summary.py [--params params.yaml]

Reads the protocol runs (``ch11_eval``), the single-episode studies (``ch11_cases``) and the timing
benchmark ``benchmarks/results/ch11_time.json`` (Figure 11.1; timings are never hashed, so they come
from ``benchmarks/bench_hybrid.py``); writes ``<metrics_dir>/ch11.json`` and the figures.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from selfconf.chapters.ch11 import figures as F
from selfconf.chapters.ch11.summary import summary
from selfconf.config import load_params
from selfconf.errors import run_main
from selfconf.io import write_json
from selfconf.report.plotting import figure_path

BENCH = Path("benchmarks/results/ch11_time.json")
SCENARIO_FIGURES = {"A": ("11.2", "single obstacle, planar"), "B": ("11.3", "single obstacle, spatial"),
                    "C": ("11.4", "two obstacles of different shape, planar")}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    args = ap.parse_args(argv)
    p = load_params(args.params)
    if not BENCH.exists():
        raise SystemExit(f"{BENCH} not found: run `python benchmarks/bench_hybrid.py` (Figure 11.1's timings)")
    metrics, runs, cases = summary(p)
    write_json(Path(p.metrics_dir) / "ch11.json", metrics)
    fig = lambda n: figure_path(p.figures_dir, n)  # noqa: E731
    bench = json.loads(BENCH.read_text())
    F.fig_planning_times(bench, fig("11.1"), f"Fig 11.1: SBL planning time, {len(bench['with_s'])} random problems")
    s = p.ch9.scene
    line = (s.line_x - s.line_depth / 2, s.line_x + s.line_depth / 2, s.line_width / 2)
    for sc, r in runs.items():
        number, what = SCENARIO_FIGURES.get(sc, (f"11.{sc}", sc))
        F.fig_indices_map(r, line, p.ch11.protocol.grid, fig(number),
                          f"Fig {number}: Case {sc} ({what}): i_f and i_t per target, mean of "
                          f"{p.ch11.protocol.n_reps} repetitions")
    dt = p.ch9.env.control_dt
    F.fig_distances(cases["traces"], dt, p.ch11.epsilon, fig("11.5"),
                    "Fig 11.5: Case C, one episode: distances to the target and the obstacles")
    F.fig_weld(cases["weld"], dt, fig("11.7"), "Fig 11.7: the hybrid algorithm on the spot-welding task")
    F.fig_distances(cases["apf"], dt, None, fig("11.8"), "Fig 11.8: Case C, the same episode under APF and DRL",
                    labels=("apf", "drl"), names={"apf": "model-based (Artificial Potential Fields)",
                                                  "drl": "DRL (end-to-end)"}, modes=False)


if __name__ == "__main__":
    run_main(main)
