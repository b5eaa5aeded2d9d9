"""DVC stage: Case C's policy (Sec 11.4.2), NAF trained ex novo on the two-obstacle state.

    python pipeline/ch11_train.py --seed 0 [--params params.yaml]

Writes ``<data_dir>/ch11/train/case_c_s<seed>/`` (weights.npz, episodes.json) and
``models/case_c_s<seed>/`` as a Chapter 9 training; resumes from ``.resume/``.
"""

from __future__ import annotations

import argparse

from selfconf.chapters.ch11.scenarios import case_c_spec
from selfconf.config import load_params
from selfconf.errors import run_main
from selfconf.rl import runs


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    ap.add_argument("--seed", type=int, required=True)
    args = ap.parse_args(argv)
    runs.train(case_c_spec(load_params(args.params), args.seed))


if __name__ == "__main__":
    run_main(main)
