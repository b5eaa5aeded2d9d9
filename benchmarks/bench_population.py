"""Population NAF throughput: aggregate env-steps/s of K members trained in one process
(``NAF(n_members=K)``) against one agent alone, on Chapter 9's Case 4 with the project's network
and batch, on the VecEnv the pipeline's trainings use, on one core. Every population is built and
warmed up first; then each of ``--rounds`` rounds times a block of ``--steps`` locksteps of every K
in turn, and the figures are medians over the rounds, each ratio to K = 1 taken within its round
(the hosts here are shared: one agent alone ran at 220 and 312 steps/s in two runs minutes apart).

    python benchmarks/bench_population.py [--k 1 4 8] [--steps 1000] [--rounds 5]

Prints, per K, steps/s per member and aggregate, the ratio of the aggregate to K = 1, and a
lockstep's (one step of every member) milliseconds split into the batched update (``NAF.train``)
and the rest (acting, K environment steps, replay-buffer writes, SB3's bookkeeping), with the
update's own ratio ``K * update(K = 1) / update(K)``: the aggregate ratio cannot pass it by more
than the rest allows. Writes ``benchmarks/results/population.json`` (``population_member_streams.json``
with ``--member-streams``: every population a ``NAF(member_seeds=...)``; timings: never hashed by DVC).
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from statistics import median
from pathlib import Path

import torch
from tqdm import tqdm

from selfconf.chapters.ch09.specs import make_gym
from selfconf.config import load_params
from selfconf.rl.training import MemberVecEnv, make_naf


def cpu_name() -> str:
    """The CPU's model name, family and model (``/proc/cpuinfo``; the machine type elsewhere): the
    figures differ by machine up to 3x, so the file says which one made them."""
    try:
        pairs = (line.split(":", 1) for line in Path("/proc/cpuinfo").read_text().splitlines()[:30] if ":" in line)
        fields = {key.strip(): value for key, value in pairs}
    except OSError:
        return platform.machine()
    return ", ".join(f"{key} {fields.get(key, '?').strip()}" for key in ("model name", "cpu family", "model"))


class Population:
    """A warm population of ``k`` on Case 4 (past the uniform warm-up, into steady learning) whose
    ``block(steps)`` times ``steps`` locksteps: the total and the part in the batched update."""

    def __init__(self, cfg, k: int, member_streams: bool = False):
        seeds = list(range(k))
        vec = MemberVecEnv([(lambda s=s: make_gym(cfg, cfg.cases["case4"], s)) for s in seeds])
        self.k = k
        self.model = make_naf(cfg.naf, vec, 0, member_seeds=seeds if k > 1 else None,
                              member_streams=member_streams and k > 1)
        self.model.learn((cfg.naf.learning_starts + 200) * k)
        self.in_train = 0.0
        train = self.model.train

        def timed_train(*args, **kwargs):  # SB3's learn calls self.train: the instance's attribute
            t = time.perf_counter()
            train(*args, **kwargs)
            self.in_train += time.perf_counter() - t

        self.model.train = timed_train

    def block(self, steps: int) -> dict[str, float]:
        self.in_train = 0.0
        t0 = time.perf_counter()
        self.model.learn(steps * self.k, reset_num_timesteps=False)
        total = time.perf_counter() - t0
        return {"aggregate": self.k * steps / total, "update_ms": 1e3 * self.in_train / steps,
                "rest_ms": 1e3 * (total - self.in_train) / steps}


def measure(cfg, ks: list[int], steps: int, rounds: int, member_streams: bool = False) -> dict[int, dict[str, float]]:
    """Per K, medians over ``rounds`` rounds, each timing one block of every K in turn (K = 1
    first): the ratios to K = 1 are each round's own, so a host that slows down between rounds
    moves both sides of a ratio alike."""
    pops = {k: Population(cfg, k, member_streams) for k in ks}
    per_round = []
    for _ in tqdm(range(rounds), desc="rounds", leave=False):
        per_round.append({k: pop.block(steps) for k, pop in pops.items()})
    rows = {}
    for k in ks:
        r = {key: median(rnd[k][key] for rnd in per_round) for key in ("aggregate", "update_ms", "rest_ms")}
        r["ratio"] = median(rnd[k]["aggregate"] / rnd[1]["aggregate"] for rnd in per_round)
        r["update_ratio"] = median(k * rnd[1]["update_ms"] / rnd[k]["update_ms"] for rnd in per_round)
        rows[k] = r
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--k", type=int, nargs="+", default=[1, 4, 8])
    ap.add_argument("--steps", type=int, default=1000, help="locksteps per block")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--params", default="params.yaml")
    ap.add_argument("--member-streams", action="store_true",
                    help="populations with NAF(member_seeds=...): each member independent of its companions")
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    cfg = load_params(args.params).ch9
    rows = measure(cfg, sorted(set([1, *args.k])), args.steps, args.rounds, args.member_streams)
    print(f"medians of {args.rounds} rounds of {args.steps} locksteps per K"
          + (", populations with member streams" if args.member_streams else ""))
    print(f"{'K':>3} {'steps/s per member':>20} {'aggregate':>10} {'x K=1':>6} {'update ms':>10} "
          f"{'rest ms':>8} {'update x K=1':>13}")
    for k, r in rows.items():
        agg = r["aggregate"]
        print(f"{k:>3} {agg / k:>20.0f} {agg:>10.0f} {r['ratio']:>6.2f} {r['update_ms']:>10.2f} "
              f"{r['rest_ms']:>8.2f} {r['update_ratio']:>13.2f}")
    out = Path("benchmarks/results/population" + ("_member_streams" if args.member_streams else "") + ".json")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps({"case": "case4", "steps_per_block": args.steps, "rounds": args.rounds,
                               "net_arch": list(cfg.naf.net_arch), "batch_size": cfg.naf.batch_size,
                               "cpu": cpu_name(),
                               "aggregate_steps_per_s": {str(k): r["aggregate"] for k, r in rows.items()},
                               "ratio_to_k1": {str(k): r["ratio"] for k, r in rows.items()},
                               "lockstep_update_ms": {str(k): r["update_ms"] for k, r in rows.items()},
                               "lockstep_rest_ms": {str(k): r["rest_ms"] for k, r in rows.items()},
                               "update_ratio_to_k1": {str(k): r["update_ratio"] for k, r in rows.items()}},
                              indent=1, sort_keys=True))


if __name__ == "__main__":
    main()
