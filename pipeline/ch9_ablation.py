"""DVC stage: one variant of the Chapter 9 ablation (``ch9_ablation`` in params.yaml).

    python pipeline/ch9_ablation.py --variant bound [--params params.yaml]

Trains every case x seed of ``ch9_ablation`` with ch9's settings and the variant's keys replaced as
one population of NAF agents (Chapter 9's training loop; the learner's diagnostics logged per
episode). Writes ``<data_dir>/ch9_ablation/<variant>/train/<case>_s<seed>/`` (weights.npz,
episodes.json) and ``models/<case>_s<seed>/`` (untracked); an interrupted population resumes from
``.resume/``. The tests of the trained policies are ``pipeline/ch9_ablation_eval.py``.
"""

from __future__ import annotations

import argparse

from selfconf.chapters.ch09.ablation import train_variant
from selfconf.config import load_params
from selfconf.errors import run_main


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    ap.add_argument("--variant", required=True)
    args = ap.parse_args(argv)
    train_variant(load_params(args.params), args.variant)


if __name__ == "__main__":
    run_main(main)
