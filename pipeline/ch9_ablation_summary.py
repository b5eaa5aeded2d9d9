"""DVC stage: the Chapter 9 ablation's results over variants, cases and seeds.

    python pipeline/ch9_ablation_summary.py [--params params.yaml]

Reads ``<data_dir>/ch9_ablation/<variant>/{train,eval}/`` and writes
``<metrics_dir>/ch9_ablation.json`` and ``<figures_dir>/fig_9_ablation.png``.
"""

from __future__ import annotations

import argparse

from selfconf.chapters.ch09.ablation_report import write_metrics
from selfconf.config import load_params
from selfconf.errors import run_main


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    print(f"wrote {write_metrics(load_params(ap.parse_args(argv).params))}")


if __name__ == "__main__":
    run_main(main)
