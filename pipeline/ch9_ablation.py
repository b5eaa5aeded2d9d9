"""DVC stage: one run of the Chapter 9 ablation (``ch9_ablation`` in params.yaml).

    python pipeline/ch9_ablation.py --variant bound --case case1 --seed 0 [--params params.yaml]

Trains NAF on ``case`` with ch9's settings and the variant's keys replaced (the same training and
test code as ``ch9_train`` / ``ch9_eval``), logging the learner's diagnostics per episode, then runs
the ``ch9.eval.n_sims`` tests of the final policy. Writes ``<data_dir>/ch9_ablation/<variant>/``
``train/<case>_s<seed>/`` (weights.npz, episodes.json), ``models/<case>_s<seed>/`` and
``eval/<case>_s<seed>.json``; resumes as ``ch9_train`` does.
"""

from __future__ import annotations

import argparse

from selfconf.config import load_params
from selfconf.rl.ablation import variant_run


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    ap.add_argument("--variant", required=True)
    ap.add_argument("--case", required=True)
    ap.add_argument("--seed", type=int, required=True)
    args = ap.parse_args(argv)
    variant_run(load_params(args.params), args.variant, args.case, args.seed)


if __name__ == "__main__":
    main()
