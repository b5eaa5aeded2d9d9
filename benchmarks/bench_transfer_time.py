"""Training time with experience transfer against ex-novo training, in one run (claim C10.time).

The thesis (Sec 10.1): "Training time doubles due to the increased size of the Replay Buffer".
Here the same Case 4 training runs for ``--episodes`` episodes per seed, ex novo (empty buffer of
``ch9.naf.buffer_size``) and with experience transfer (the buffer of ``ch10.experience_buffer_size``
prefilled with a source run's transitions), alternating the two so that machine load hits both
alike; both do one gradient step per environment step from the first one (no uniform warm-up, which
would leave a short ex-novo run without updates), so the ratio of their wall times isolates what
the larger, prefilled buffer costs: the claim's quantity. The source is the Chapter 9 run
``<source>_s<seed>`` when it exists under ``data/ch9/models``, else a buffer filled here with
``--fill`` random transitions of the source case (what matters for the cost is its size).

    .venv/bin/python benchmarks/bench_transfer_time.py [--episodes 10] [--seeds 0 1] [--fill 198000]

Writes ``benchmarks/results/transfer_time.json`` (read by the report for C10.time). Wall times
depend on the machine and its load: only the ratio is meant to travel. About 3 minutes.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from selfconf.chapters.ch09.specs import make_gym  # noqa: E402
from selfconf.chapters.ch10 import transfer as T  # noqa: E402
from selfconf.config import load_params  # noqa: E402
from selfconf.rl.training import EpisodeSeeding, make_naf  # noqa: E402

RESULTS = ROOT / "benchmarks" / "results" / "transfer_time.json"


def _random_fill(model, n: int, seed: int) -> None:
    """Store ``n`` transitions of random observations/actions (only the buffer's size matters)."""
    buf = model.replay_buffer
    rng = np.random.default_rng(seed)
    obs_dim, act_dim = buf.obs_shape[0], buf.action_dim
    buf.observations[:n, 0] = rng.standard_normal((n, obs_dim)).astype(np.float32)
    buf.next_observations[:n, 0] = rng.standard_normal((n, obs_dim)).astype(np.float32)
    buf.actions[:n, 0] = rng.uniform(-1, 1, (n, act_dim)).astype(np.float32)
    buf.rewards[:n, 0] = -rng.uniform(0, 1e4, n).astype(np.float32)
    buf.pos, buf.full = n, False


def run(p, mode: str, seed: int, episodes: int, fill: int) -> dict:
    cfg = T.transfer_config(p, mode)
    env = EpisodeSeeding(make_gym(cfg, cfg.cases[p.ch10.table_10_1.target], seed), seed)
    model = make_naf(cfg.naf, env, seed)
    source = ROOT / p.data_dir / "ch9" / "models" / f"{p.ch10.table_10_1.source}_s{seed}" / "replay_buffer.pkl"
    transferred = 0
    t_load = time.perf_counter()
    if mode == "experience":
        if source.exists():
            transferred = T.transfer_experience(model, source)
        else:
            _random_fill(model, fill, seed)
            transferred = fill
    # both learn from the first step (the ex-novo warm-up would otherwise skip updates in a short
    # run): what differs is the buffer, empty of ch9's capacity vs prefilled in the larger one
    load_seconds = time.perf_counter() - t_load
    model.learning_starts = 0
    steps = episodes * cfg.env.n_steps
    t0 = time.perf_counter()
    model.learn(steps, log_interval=None)
    seconds = time.perf_counter() - t0
    return {"seconds": seconds, "transfer_seconds": load_seconds, "steps": steps, "buffer_size": model.replay_buffer.buffer_size,
            "transferred": transferred, "source": str(source.relative_to(ROOT)) if source.exists() else "random fill"}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default=str(ROOT / "params.yaml"))
    ap.add_argument("--episodes", type=int, default=10)
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    ap.add_argument("--fill", type=int, default=198_000)
    ap.add_argument("--out", default=str(RESULTS))
    args = ap.parse_args(argv)
    import torch

    torch.set_num_threads(1)
    p = load_params(args.params)
    rows = {"ex_novo": [], "experience": []}
    for seed in args.seeds:
        for mode in ("ex_novo", "experience"):
            r = run(p, mode, seed, args.episodes, args.fill)
            rows[mode].append(r)
            print(f"seed {seed} {mode:10s}: {r['steps']} steps in {r['seconds']:.1f} s "
                  f"({r['steps'] / r['seconds']:.0f} steps/s; buffer {r['buffer_size']}, {r['transferred']} transferred "
                  f"in {r['transfer_seconds']:.2f} s, not counted)")
    secs = {m: float(np.sum([r["seconds"] for r in v])) for m, v in rows.items()}
    ratio = secs["experience"] / secs["ex_novo"]
    print(f"time ratio experience / ex novo: {ratio:.3f}")
    out = {"case": p.ch10.table_10_1.target, "episodes_per_run": args.episodes, "seeds": args.seeds,
           "seconds": secs, "ratio_experience_to_ex_novo": ratio, "runs": rows}
    Path(args.out).write_text(json.dumps(out, indent=2) + "\n")


if __name__ == "__main__":
    main()
