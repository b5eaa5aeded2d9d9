"""DVC stage: test one trained Chapter 9 policy (Sec 9.4.1; Figure 9.8 for the checkpoint case).

    python pipeline/ch9_eval.py --case case4 --seed 0 [--params params.yaml]

Runs ``ch9.eval.n_sims`` test simulations of the final policy (and of every checkpoint of
``ch9.checkpoint_case``) and writes ``<data_dir>/ch9/eval/<case>_s<seed>.json`` plus the
per-step distances of the final policy's tests in ``.npz``.
"""

from __future__ import annotations

import argparse

from selfconf.config import load_params
from selfconf.rl.evaluation import evaluate_run
from selfconf.rl.training import RunPaths


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    ap.add_argument("--case", required=True)
    ap.add_argument("--seed", type=int, required=True)
    args = ap.parse_args(argv)
    cfg = load_params(args.params)
    evaluate_run(cfg.ch9, RunPaths(cfg.data_dir, args.case, args.seed), progress=True)


if __name__ == "__main__":
    main()
