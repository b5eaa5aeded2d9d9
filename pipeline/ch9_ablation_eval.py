"""DVC stage: the tests of one variant of the Chapter 9 ablation (``ch9_ablation`` in params.yaml).

    python pipeline/ch9_ablation_eval.py --variant bound [--params params.yaml]

Runs the ``ch9.eval.n_sims`` test simulations of Chapter 9 (Sec 9.4.1) on the final policy of every
case x seed the variant trained (``train/<case>_s<seed>/weights.npz``, made by ``ch9_ablation``), with
the variant's settings, and writes ``<data_dir>/ch9_ablation/<variant>/eval/<case>_s<seed>.json``.
"""

from __future__ import annotations

import argparse

from selfconf.chapters.ch09.ablation import run_paths, runs, variant_cfg
from selfconf.chapters.ch09.evaluation import evaluate_run
from selfconf.config import load_params
from selfconf.errors import run_main


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    ap.add_argument("--variant", required=True)
    args = ap.parse_args(argv)
    p = load_params(args.params)
    cfg = variant_cfg(p, args.variant)
    for case, seed in runs(p):
        evaluate_run(cfg, run_paths(p, args.variant, case, seed), stage="ch9_ablation")


if __name__ == "__main__":
    run_main(main)
