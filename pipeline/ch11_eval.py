"""DVC stage: one shard of the evaluation protocol of Sec 11.4 for one scenario and strategy.

    python pipeline/ch11_eval.py --scenario A --strategy hybrid --shard 0 [--params params.yaml]

``ch11.protocol``: the target grid (500 points) x ``n_reps`` (30) episodes, end-to-end (``e2e``)
or Algorithm 3 (``hybrid``), the repetitions split into ``shards`` contiguous blocks. Writes
``<data_dir>/ch11/eval/<scenario>_<strategy>/shard<k>.npz``; finished repetitions are kept in
``<data_dir>/ch11/.resume/`` until the shard completes.
"""

from __future__ import annotations

import argparse

from selfconf.chapters.ch11.protocol import STRATEGIES, evaluate, shard_reps
from selfconf.chapters.ch11.scenarios import scenario
from selfconf.config import load_params
from selfconf.errors import run_main


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--strategy", required=True, choices=STRATEGIES)
    ap.add_argument("--shard", required=True, type=int)
    args = ap.parse_args(argv)
    p = load_params(args.params)
    scenario(p, args.scenario)  # a clear error for an unknown scenario
    if args.shard not in p.ch11.protocol.shards:
        ap.error(f"--shard {args.shard} is not one of ch11.protocol.shards {list(p.ch11.protocol.shards)}")
    reps = shard_reps(p, args.shard)
    means = evaluate(p, args.scenario, args.strategy, args.shard)
    print(f"{args.scenario}_{args.strategy} shard {args.shard} (repetitions {reps.start}-{reps.stop - 1})",
          " ".join(f"{k}={v:.4g}" for k, v in sorted(means.items())))


if __name__ == "__main__":
    run_main(main)
