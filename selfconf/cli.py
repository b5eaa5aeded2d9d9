"""``selfconf`` command line: look inside cached artifacts and roll trained policies out.

    selfconf inspect data/ch9/models/case4_s0/model.zip       # an SB3 NAF model
    selfconf inspect data/ch9/models/case4_s0/replay_buffer.pkl
    selfconf inspect data/ch9/train/case4_s0/weights.npz      # deterministic weights
    selfconf inspect data/ch9/train/case4_s0/episodes.json    # training log
    selfconf inspect data/ch6/train/cost50_s0/episodes.json    # Chapter 6 training log
    selfconf rollout --case case4 --weights data/ch9/train/case4_s0/weights.npz --sims 5

Everything loads through the library (``NAF.load``, SB3's replay-buffer loader, ``load_weights``).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from selfconf.artifacts import read_replay_buffer, reading


def _stats(x) -> str:
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    if not x.size:
        return "no finite values"
    return f"mean {x.mean():.4g}, std {x.std():.4g}, min {x.min():.4g}, max {x.max():.4g}"


def _space(space) -> str:
    lo, hi = np.asarray(space.low).ravel(), np.asarray(space.high).ravel()
    return f"{type(space).__name__}{tuple(space.shape)} [{lo.min():.4g}, {hi.max():.4g}]"


def inspect_model(path: Path) -> list[str]:
    from selfconf.rl import NAF

    model = NAF.load(path, device="cpu")
    net = model.policy.q_net
    n_params = sum(p.numel() for p in net.parameters())
    return [
        f"NAF model {path}",
        f"  observation space: {_space(model.observation_space)}",
        f"  action space:      {_space(model.action_space)}",
        f"  network: {net.__class__.__name__}, {n_params} parameters (online; the target has as many)",
        f"  trained steps: {model.num_timesteps}, gradient updates: {model._n_updates}",
        f"  gamma {model.gamma}, tau {model.tau}, learning rate {model.learning_rate}, batch {model.batch_size}, "
        f"reward scale {getattr(model, 'reward_scale', '?')}, input normalisation {getattr(model, 'normalize_input', '?')}",
        f"  exploration noise: {model.action_noise!r}",
    ]


def inspect_buffer(path: Path) -> list[str]:
    buf = read_replay_buffer(path)
    n = buf.buffer_size if buf.full else buf.pos
    r = buf.rewards[:n].ravel()
    return [
        f"replay buffer {path}",
        f"  transitions: {n} of capacity {buf.buffer_size} ({buf.n_envs} env(s))",
        f"  observation {tuple(buf.obs_shape)}, action dim {buf.action_dim}",
        f"  rewards: {_stats(r)}",
        f"  episode ends: {int((buf.dones[:n] * (1 - buf.timeouts[:n])).sum())} terminal, "
        f"{int(buf.timeouts[:n].sum())} time-limit (bootstrapped)",
        f"  actions (scaled): {_stats(buf.actions[:n])}",
    ]


def inspect_weights(path: Path) -> list[str]:
    from selfconf.io import load_npz

    arrays = load_npz(path)
    total = sum(a.size for k, a in arrays.items() if k.startswith("q_net."))
    lines = [f"weights {path}: {len(arrays)} tensors, {total} values in the online network"]
    lines += [f"  {k}: {tuple(a.shape)}" for k, a in arrays.items()]
    return lines


def inspect_episodes(path: Path) -> list[str]:
    from selfconf.io import read_json

    data = read_json(path)
    rows = data.get("episodes")
    if not isinstance(rows, list) or not rows:
        raise ValueError(f"{path}: no 'episodes' rows (not a training log?)")
    last = rows[len(rows) // 2:]
    key = next((k for k in ("case", "cost", "run") if k in data), None)
    run = f"{key} {data[key]}" if key else "run ?"
    out = [
        f"training log {path}: {run}, seed {data.get('seed')}, {len(rows)} episodes",
        f"  reward, all episodes:   {_stats([r['reward'] for r in rows])}",
        f"  reward, second half:    {_stats([r['reward'] for r in last])}",
    ]
    if "rms_dt" in rows[0]:  # Chapter 9
        out += [f"  RMS(d_t), second half:  {_stats([r['rms_dt'] for r in last])} m",
                f"  collisions, second half: {sum(r['collisions'] for r in last)} steps"]
    if "fraction_centralized" in rows[0]:  # Chapter 6
        out += [f"  centralized decisions, second half: {_stats([r['fraction_centralized'] for r in last])}",
                f"  switches per episode, second half:  {_stats([r['switches'] for r in last])}"]
    return out


def inspect(path: str) -> list[str]:
    """A summary of a model (.zip), replay buffer (.pkl), weights (.npz) or training log (.json)."""
    p = Path(path)
    if not p.exists():
        raise FileNotFoundError(f"{p}: no such file")
    handlers = {".zip": (inspect_model, "NAF model"), ".pkl": (inspect_buffer, "replay buffer"),
                ".npz": (inspect_weights, "weights file"), ".json": (inspect_episodes, "training log")}
    if p.suffix not in handlers:
        raise ValueError(f"{p}: unknown artifact type {p.suffix!r} (expected one of {sorted(handlers)})")
    handler, kind = handlers[p.suffix]
    with reading(p, kind):
        return handler(p)


def rollout(case: str, weights: str, params: str, sims: int, seed: int | None) -> list[str]:
    """Roll the policy in ``weights`` out in ``case`` and print the test indices per simulation."""
    from selfconf.chapters.ch09.evaluation import rollouts, scene_seeds
    from selfconf.chapters.ch09.specs import run_spec
    from selfconf.config import load_params
    from selfconf.rl.runs import greedy
    from selfconf.rl.training import RunPaths

    p = load_params(params)
    cfg = p.ch9
    spec = run_spec(cfg, RunPaths(p.data_dir, case, 0))
    seeds = scene_seeds(sims, cfg.eval.seed_offset if seed is None else seed)
    res = rollouts(greedy(spec.load(weights)), spec.make_env, seeds)
    lines = [f"{case}: {sims} simulations of {cfg.env.n_steps} steps with {weights}",
             f"{'scene':>8} {'reward':>12} {'RMS(d_t) m':>11} {'collisions':>10} {'min d_O m':>10}"]
    for i, s in enumerate(seeds):
        lines.append(f"{s:>8} {res['reward'][i]:>12.5g} {res['rms_dt'][i]:>11.4f} "
                     f"{int(res['collisions'][i]):>10} {res['min_d_obstacle'][i]:>10.4f}")
    lines.append(f"{'mean':>8} {res['reward'].mean():>12.5g} {res['rms_dt'].mean():>11.4f} "
                 f"{res['collisions'].mean():>10.3g} {res['min_d_obstacle'].min():>10.4f}")
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="selfconf", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    a = sub.add_parser("inspect", help="summarise a cached model, replay buffer, weights file or training log")
    a.add_argument("path")
    b = sub.add_parser("rollout", help="roll a trained policy out in its task and print its indices")
    b.add_argument("--case", required=True)
    b.add_argument("--weights", required=True)
    b.add_argument("--params", default="params.yaml")
    b.add_argument("--sims", type=int, default=5)
    b.add_argument("--seed", type=int, default=None, help="first scene seed (default: the test scenes)")
    args = ap.parse_args(argv)
    try:
        lines = inspect(args.path) if args.cmd == "inspect" else rollout(args.case, args.weights, args.params, args.sims, args.seed)
    except (FileNotFoundError, ValueError, KeyError) as exc:  # ArtifactError is a ValueError
        print(f"selfconf: {exc}", file=sys.stderr)
        return 2
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
