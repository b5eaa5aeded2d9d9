"""DVC stage: Chapter 11's single-episode studies in Case C's scene (Figures 11.5, 11.7, 11.8).

    python pipeline/ch11_cases.py [--params params.yaml]

Writes ``<data_dir>/ch11/cases/traces.npz`` (Figure 11.5), ``weld.npz`` (spot welding, C11.weld)
and ``apf.npz`` (APF against DRL, C11.apf).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from selfconf.chapters.ch11 import cases
from selfconf.chapters.ch11.scenarios import load_policy
from selfconf.config import load_params
from selfconf.errors import run_main
from selfconf.io import save_npz


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    args = ap.parse_args(argv)
    p = load_params(args.params)
    predict = load_policy(p, cases.two_obstacle_scenario(p))
    out = Path(p.data_dir) / "ch11" / "cases"
    for name, study in (("traces", cases.example_traces), ("weld", cases.weld_runs), ("apf", cases.apf_runs)):
        save_npz(out / f"{name}.npz", **study(p, predict))
        print(f"ch11_cases: {name} done")


if __name__ == "__main__":
    run_main(main)
