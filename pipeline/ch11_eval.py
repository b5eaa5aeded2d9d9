"""DVC stage: one shard of the evaluation protocol of Sec 11.4 for one scenario and strategy.

    python pipeline/ch11_eval.py --scenario A --strategy hybrid --shard 0 [--params params.yaml]

``ch11.protocol``: the target grid (500 points) x ``n_reps`` (30) episodes, end-to-end (``e2e``)
or Algorithm 3 (``hybrid``), the repetitions split into ``shards`` contiguous blocks. Writes
``<data_dir>/ch11/eval/<scenario>_<strategy>/shard<k>.npz``; finished repetitions are kept in
``<data_dir>/ch11/.resume/`` until the shard completes.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from selfconf.config import load_params
from selfconf.errors import run_main
from selfconf.planning.protocol import STRATEGIES, eval_dir, evaluate, shard_reps
from selfconf.planning.scenarios import scenario


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--strategy", required=True, choices=STRATEGIES)
    ap.add_argument("--shard", required=True, type=int)
    args = ap.parse_args(argv)
    p = load_params(args.params)
    scenario(p, args.scenario)  # a clear error for an unknown scenario
    reps = shard_reps(p, args.shard)  # and for a shard not in ch11.protocol.shards
    name = f"{args.scenario}_{args.strategy}"
    out = eval_dir(p, args.scenario, args.strategy)
    means = evaluate(p, args.scenario, args.strategy, out, Path(p.data_dir) / "ch11" / ".resume" / name, args.shard)
    print(f"{name} shard {args.shard} (repetitions {reps.start}-{reps.stop - 1})",
          " ".join(f"{k}={v:.4g}" for k, v in sorted(means.items())))


if __name__ == "__main__":
    run_main(main)
