"""Population NAF throughput: aggregate env-steps/s of K members trained in one process
(``NAF(n_members=K)``) against one agent alone, on Chapter 9's Case 4 with the project's network
and batch, measured in the same run on one core (``--steps`` steps per member after warm-up), on the VecEnv
the pipeline's trainings use.

    python benchmarks/bench_population.py [--k 1 4 8] [--steps 2000]

Prints, per K, steps/s per member and aggregate, and the ratio of the aggregate to K = 1; writes
``benchmarks/results/population.json`` (timings: never hashed by DVC).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import torch

from selfconf.chapters.ch09.specs import make_gym
from selfconf.config import load_params
from selfconf.rl.training import MemberVecEnv, make_naf


def steps_per_second(cfg, k: int, steps: int) -> float:
    seeds = list(range(k))
    vec = MemberVecEnv([(lambda s=s: make_gym(cfg, cfg.cases["case4"], s)) for s in seeds])
    model = make_naf(cfg.naf, vec, 0, member_seeds=seeds if k > 1 else None)
    warm = cfg.naf.learning_starts + 200
    model.learn(warm * k)  # past the uniform warm-up, into steady learning
    t0 = time.perf_counter()
    model.learn(steps * k, reset_num_timesteps=False)
    return k * steps / (time.perf_counter() - t0)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--k", type=int, nargs="+", default=[1, 4, 8])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--params", default="params.yaml")
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    cfg = load_params(args.params).ch9
    rows = {}
    for k in sorted(set([1, *args.k])):
        agg = steps_per_second(cfg, k, args.steps)
        rows[k] = agg
    base = rows[1]
    print(f"{'K':>3} {'steps/s per member':>20} {'aggregate':>10} {'x K=1':>6}")
    for k, agg in rows.items():
        print(f"{k:>3} {agg / k:>20.0f} {agg:>10.0f} {agg / base:>6.2f}")
    out = Path("benchmarks/results/population.json")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps({"case": "case4", "steps_per_member": args.steps, "net_arch": list(cfg.naf.net_arch),
                               "batch_size": cfg.naf.batch_size,
                               "aggregate_steps_per_s": {str(k): v for k, v in rows.items()},
                               "ratio_to_k1": {str(k): v / base for k, v in rows.items()}}, indent=1, sort_keys=True))


if __name__ == "__main__":
    main()
