"""NAF (selfconf.rl) against stable-baselines3's TD3 on gymnasium's Pendulum-v1, and NAF's update cost.

Both algorithms get the same hidden layers, minibatch, learning rate, tau, warm-up and one gradient
step per environment step; each keeps its own default exploration (NAF: decaying OU noise; TD3:
Gaussian noise of std 0.1 in the scaled action space, as SB3's zoo uses for Pendulum).
Reported per algorithm and seed: the mean return of 10 deterministic evaluation episodes after
training, the mean of the last 10 training episodes, and environment steps per second.

    .venv/bin/python benchmarks/bench_naf_pendulum.py                 # 3 seeds x 15k steps
    .venv/bin/python benchmarks/bench_naf_pendulum.py --seeds 0 --steps 5000
    .venv/bin/python benchmarks/bench_naf_pendulum.py --train-cost-only

Timings go to stdout only (they are machine-dependent and never part of a DVC-tracked output).
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3 import TD3
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.noise import NormalActionNoise

from selfconf.rl import NAF


def run(algo: str, seed: int, steps: int, net_arch: list[int], batch_size: int) -> dict[str, float]:
    """Train one agent on Pendulum-v1 and evaluate it; returns rewards and steps/s."""
    common = dict(seed=seed, batch_size=batch_size, learning_rate=1e-3, tau=0.005, learning_starts=100,
                  gradient_steps=1, train_freq=1, policy_kwargs=dict(net_arch=list(net_arch)), device="cpu")
    if algo == "NAF":
        model = NAF("MlpPolicy", "Pendulum-v1", **common)
    else:
        noise = NormalActionNoise(np.zeros(1), 0.1 * np.ones(1))
        model = TD3("MlpPolicy", "Pendulum-v1", action_noise=noise, **common)
    t0 = time.perf_counter()
    model.learn(steps)
    elapsed = time.perf_counter() - t0
    train_last10 = float(np.mean([ep["r"] for ep in list(model.ep_info_buffer)[-10:]]))
    eval_env = Monitor(gym.make("Pendulum-v1"))
    eval_env.reset(seed=10_000 + seed)
    eval_mean, _ = evaluate_policy(model, eval_env, n_eval_episodes=10, deterministic=True)
    return dict(eval=float(eval_mean), train_last10=train_last10, steps_per_s=steps / elapsed)


class _Synthetic(gym.Env):
    """Random observations of the thesis task's size (22-dim state, 6-dim joint velocity action)."""

    observation_space = spaces.Box(-np.inf, np.inf, (22,), np.float32)
    action_space = spaces.Box(-1.0, 1.0, (6,), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return self.np_random.standard_normal(22).astype(np.float32), {}

    def step(self, action):
        obs = self.np_random.standard_normal(22).astype(np.float32)
        return obs, -float(np.sum(action**2)), False, False, {}


def train_cost(net_arch: list[int], batch_size: int, n_steps: int = 2000) -> float:
    """Seconds per NAF gradient step (train() only) for a 22-dim observation and a 6-dim action."""
    model = NAF("MlpPolicy", _Synthetic(), seed=0, batch_size=batch_size, learning_starts=1000,
                policy_kwargs=dict(net_arch=list(net_arch)))
    model.learn(1001)  # fills the buffer, one update
    model.train(200, batch_size)  # warm up
    t0 = time.perf_counter()
    model.train(n_steps, batch_size)
    return (time.perf_counter() - t0) / n_steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--steps", type=int, default=15_000)
    parser.add_argument("--net-arch", type=int, nargs="+", default=[256, 256])
    parser.add_argument("--batch-size", type=int, default=128)
    parser.add_argument("--algos", nargs="+", default=["NAF", "TD3"], choices=["NAF", "TD3"])
    parser.add_argument("--train-cost-only", action="store_true")
    args = parser.parse_args()
    th.set_num_threads(1)

    cost = train_cost(args.net_arch, args.batch_size)
    print(f"NAF train() per gradient step, net {args.net_arch}, batch {args.batch_size}, obs 22, action 6: "
          f"{cost * 1e3:.2f} ms")
    if args.train_cost_only:
        return

    results: dict[str, list[dict[str, float]]] = {a: [] for a in args.algos}
    for seed in args.seeds:
        for algo in args.algos:
            res = run(algo, seed, args.steps, args.net_arch, args.batch_size)
            results[algo].append(res)
            print(f"{algo} seed {seed}: eval {res['eval']:8.1f}  train last 10 {res['train_last10']:8.1f}  "
                  f"{res['steps_per_s']:6.0f} steps/s", flush=True)

    print(f"\nPendulum-v1, {args.steps} steps, seeds {args.seeds}, net {args.net_arch}, batch {args.batch_size}")
    print(f"{'':22s}" + "".join(f"{a:>12s}" for a in args.algos) + ("       ratio" if len(args.algos) == 2 else ""))
    for key, label in (("eval", "eval return (10 ep)"), ("train_last10", "last 10 train ep"), ("steps_per_s", "env steps / s")):
        means = [float(np.mean([r[key] for r in results[a]])) for a in args.algos]
        line = f"{label:22s}" + "".join(f"{m:12.1f}" for m in means)
        if len(means) == 2:
            line += f"{means[0] / means[1]:12.2f}"
        print(line)


if __name__ == "__main__":
    main()
