"""DVC stage: test one trained Chapter 9 policy (Sec 9.4.1; Figure 9.8 for the checkpoint case).

    python pipeline/ch9_eval.py --case case4 --seed 0 [--params params.yaml]

Runs ``ch9.eval.n_sims`` test simulations of the final policy (and of every checkpoint of
``ch9.checkpoint_case``) and writes ``<data_dir>/ch9/eval/<case>_s<seed>.json`` plus the
per-step distances of the final policy's tests in ``.npz``.
"""

from __future__ import annotations

from _run_args import parse_run

from selfconf.chapters.ch09.evaluation import evaluate_run
from selfconf.errors import run_main
from selfconf.rl.training import RunPaths


def main(argv=None):
    p, case, seed = parse_run(__doc__, argv)
    evaluate_run(p.ch9, RunPaths(p.data_dir, case, seed), progress=True)


if __name__ == "__main__":
    run_main(main)
