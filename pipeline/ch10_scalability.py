"""DVC stage: one Table 10.2 transfer training (Sec 10.2): a new case transferred from its source.

    python pipeline/ch10_scalability.py --case case5 --mode experience --seed 0 [--params params.yaml]

``model`` / ``experience`` start from run ``<source>_s<seed>`` of Chapter 9, ``source`` being the
case's entry of ``ch10.table_10_2``; the ex-novo runs are ``pipeline/ch10_ex_novo.py``'s. Writes
``<data_dir>/ch10/train/<run>/`` and ``models/<run>/`` as a Chapter 9 training.
"""

from __future__ import annotations

import argparse

from selfconf.chapters.ch10.transfer import run_spec, source_of
from selfconf.config import load_params
from selfconf.errors import run_main
from selfconf.rl import runs


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    ap.add_argument("--case", required=True)
    ap.add_argument("--mode", required=True)
    ap.add_argument("--seed", type=int, required=True)
    args = ap.parse_args(argv)
    p = load_params(args.params)
    source = source_of(p, args.case)
    if args.mode not in p.ch10.table_10_2_modes:
        hint = " (ex-novo runs: pipeline/ch10_ex_novo.py)" if args.mode == "ex_novo" else ""
        raise SystemExit(f"--mode {args.mode!r} is not one of ch10.table_10_2_modes {list(p.ch10.table_10_2_modes)}{hint}")
    runs.train(run_spec(p, args.case, source, args.mode, args.seed))


if __name__ == "__main__":
    run_main(main)
