"""DVC stage: the Epson VT6's collision-avoidance policy (Sec 13.2, Figure 13.7).

    python pipeline/ch13_train.py [--params params.yaml]

Writes ``<data_dir>/ch13/train/vt6_s<seed>/`` (weights.npz, episodes.json) and ``models/vt6_s<seed>/``
as a Chapter 9 training; resumes from ``.resume/``.
"""

from __future__ import annotations

import argparse

from selfconf.chapters.ch13 import specs as vt6
from selfconf.config import load_params
from selfconf.errors import run_main
from selfconf.rl import runs


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    args = ap.parse_args(argv)
    runs.train(vt6.run_spec(load_params(args.params)))


if __name__ == "__main__":
    run_main(main)
