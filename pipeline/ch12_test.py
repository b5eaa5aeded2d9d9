"""DVC stage: test a trained Chapter 12 agent on the 500 test trajectories (Sec 12.3.1).

    python pipeline/ch12_test.py --seed 0 [--params params.yaml]

Runs the deterministic policy on every bag of ``<data_dir>/ch12/operator/test/`` (40 s, 800 steps
each), ``ch12.eval.batch`` side by side, and writes ``<data_dir>/ch12/eval/drl_s<seed>.json``: per
trajectory R_n (12.2) over the whole run and over the first 18 s, R̂_n (12.6), collisions, minimum
robot-obstacle distance and RMS tracking error.
"""

from __future__ import annotations

from _ch12 import parse

from selfconf.chapters.ch12.bags import read_set
from selfconf.chapters.ch12.specs import load_policy, operator_dir, run_paths, test_policy
from selfconf.errors import run_main
from selfconf.io import write_json
from selfconf.rl.runs import greedy
from selfconf.rl.training import WEIGHTS


def main(argv=None):
    p, seed = parse(__doc__, argv)
    paths = run_paths(p.data_dir, seed)
    references = read_set(operator_dir(p.data_dir, "test"), p.ch12.operator)[:p.ch12.eval.n_test]
    act = greedy(load_policy(p.ch12, paths.train / WEIGHTS, seed))
    write_json(paths.eval, {"seed": seed, **test_policy(act, references, p.ch12, desc=f"ch12 test seed {seed}")})


if __name__ == "__main__":
    run_main(main)
