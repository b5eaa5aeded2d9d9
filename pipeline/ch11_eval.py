"""DVC stage: the evaluation protocol of Sec 11.4 for one scenario and strategy.

    python pipeline/ch11_eval.py --scenario A --strategy hybrid [--params params.yaml]

``ch11.protocol``: the target grid (500 points) x ``n_reps`` (30) episodes, end-to-end (``e2e``)
or Algorithm 3 (``hybrid``). Writes ``<data_dir>/ch11/eval/<scenario>_<strategy>/results.npz``;
finished repetitions are kept in ``<data_dir>/ch11/.resume/`` until the run completes.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from selfconf.config import load_params
from selfconf.errors import run_main
from selfconf.planning.protocol import STRATEGIES, evaluate
from selfconf.planning.scenarios import scenario


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--strategy", required=True, choices=STRATEGIES)
    args = ap.parse_args(argv)
    p = load_params(args.params)
    scenario(p, args.scenario)  # a clear error for an unknown scenario
    name = f"{args.scenario}_{args.strategy}"
    root = Path(p.data_dir) / "ch11"
    means = evaluate(p, args.scenario, args.strategy, root / "eval" / name, root / ".resume" / name)
    print(name, " ".join(f"{k}={v:.4g}" for k, v in sorted(means.items())))


if __name__ == "__main__":
    run_main(main)
