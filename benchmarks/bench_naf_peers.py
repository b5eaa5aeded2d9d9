"""NAF (selfconf.rl) side by side with SB3's DDPG and TD3 and pfrl's NAF, on Pendulum-v1 and on Case 4.

One run trains every algorithm on every seed of both tasks with the same settings and prints, per
task, a table of the final reward and the environment steps per second, each peer as a ratio to
NAF; the numbers go to ``benchmarks/results/naf_peers.json`` (claim C3.vs_ddpg of the report reads
``case4.NAF.final_reward``, ``case4.DDPG.final_reward`` and their ``seconds``).

    .venv/bin/python benchmarks/bench_naf_peers.py                       # defaults, ~20-30 min, one core
    .venv/bin/python benchmarks/bench_naf_peers.py --only pendulum NAF pfrl_NAF --pendulum-steps 3000 --seeds 0

The peers
    NAF       selfconf.rl.NAF (SB3 OffPolicyAlgorithm; input normaliser, reward_scale in the target)
    DDPG      stable_baselines3.DDPG (TD3 with one critic, policy_delay=1, no target smoothing)
    TD3       stable_baselines3.TD3 (twin critics, policy_delay=2, target smoothing 0.2)
    pfrl_NAF  pfrl 0.4.0: ``q_functions.FCQuadraticStateQFunction`` trained by ``agents.DQN``
              (pfrl's own NAF recipe; needs the optional ``bench`` extra: pfrl, gym 0.26.2)

What is held equal: hidden layers (width and depth), minibatch, replay capacity, gamma, Adam's
learning rate, soft target update with tau after every gradient step, one gradient step per
environment step, the warm-up of uniformly random actions, and the exploration noise: every
algorithm adds the same decaying Ornstein-Uhlenbeck noise (``selfconf.rl.noise.DecayingOUNoise``,
the task's NAF settings) to its greedy action in the [-1, 1]-scaled action space. Both NAFs use
the MSE loss and gradient-norm clipping at 10; DDPG/TD3 keep SB3's (no clipping).
Rewards: on Case 4 (O(1e3-1e4) per step) every peer learns from rewards times ch9.naf.reward_scale
(ours scales inside its target, the others through a gymnasium ``TransformReward``); on Pendulum
both NAFs get NAF's default 0.01 (without it NAF's mu saturates, see selfconf.rl.naf), DDPG and
TD3 the raw reward, as they are usually run. Rewards are always reported in the task's own units.

Measured per algorithm and seed: the mean return of deterministic evaluation episodes after
training (``--eval-episodes``, fixed evaluation seeds, unscaled reward), training wall seconds and
environment steps per second of training (environment plus updates; machine-dependent, so read
the ratios). The Case 4 budget is far below the thesis' 550 episodes per training: its rewards say
how far each learner gets in a short run, not what the thesis' trainings reach.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import random
import sys
import time
from pathlib import Path
from typing import Callable

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3 import DDPG, TD3

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from selfconf.chapters.ch09.specs import make_gym  # noqa: E402
from selfconf.config import load_params  # noqa: E402
from selfconf.rl import NAF  # noqa: E402
from selfconf.rl.noise import DecayingOUNoise  # noqa: E402
from selfconf.rl.training import EpisodeSeeding, make_naf  # noqa: E402

ALGOS = ("NAF", "DDPG", "TD3", "pfrl_NAF")
TASKS = ("pendulum", "case4")
RESULTS = ROOT / "benchmarks" / "results" / "naf_peers.json"
EVAL_SEED0 = 10_000  # evaluation episodes never share a seed with training


def seed_all(seed: int) -> None:
    random.seed(seed)
    np.random.seed(seed)
    th.manual_seed(seed)


# ---------------------------------------------------------------- task settings


def pendulum_setup(steps: int) -> dict:
    """Pendulum-v1 with bench_naf_pendulum.py's settings (NAF's defaults)."""
    return dict(
        name="Pendulum-v1", make_env=lambda seed: gym.make("Pendulum-v1"), steps=steps,
        net_arch=[256, 256], batch_size=128, buffer_size=1_000_000, learning_rate=1e-3, gamma=0.99,
        tau=0.005, learning_starts=100, max_grad_norm=10.0, reward_scale=0.01, peer_reward_scale=1.0,
        noise=dict(sigma=0.2, theta=0.15, scale=1.0, decay=0.01),
    )


def case4_setup(episodes: int, params: str) -> dict:
    """Case 4 of Chapter 9 with params.yaml's ch9.naf (Table 9.1 + ours)."""
    cfg = load_params(params).ch9
    n, task = cfg.naf, cfg.cases["case4"]
    return dict(
        name="case4", cfg=cfg, make_env=lambda seed: make_gym(cfg, task, seed),
        steps=episodes * cfg.env.n_steps, episodes=episodes, episode_steps=cfg.env.n_steps,
        net_arch=list(n.net_arch), batch_size=n.batch_size, buffer_size=n.buffer_size,
        learning_rate=n.learning_rate, gamma=n.gamma, tau=n.tau, learning_starts=n.learning_starts,
        max_grad_norm=n.max_grad_norm, reward_scale=n.reward_scale, peer_reward_scale=n.reward_scale,
        noise=dict(sigma=n.noise_sigma, theta=n.noise_theta, scale=n.noise_scale, decay=n.noise_decay),
    )


def make_noise(setup: dict, action_dim: int, seed: int) -> DecayingOUNoise:
    return DecayingOUNoise.for_action_dim(action_dim, **setup["noise"], seed=np.random.SeedSequence([seed, 0x0A0]))


def scaled(env: gym.Env, factor: float) -> gym.Env:
    return env if factor == 1.0 else gym.wrappers.TransformReward(env, lambda r: factor * r)


# ---------------------------------------------------------------- evaluation


def evaluate(act: Callable[[np.ndarray], np.ndarray], env: gym.Env, seed: int, n_episodes: int) -> float:
    """Mean undiscounted return of ``n_episodes`` episodes of the deterministic policy ``act``."""
    returns = []
    for k in range(n_episodes):
        obs, _ = env.reset(seed=EVAL_SEED0 + 1000 * seed + k)
        total, done = 0.0, False
        while not done:
            obs, r, terminated, truncated, _ = env.step(act(obs))
            total += float(r)
            done = terminated or truncated
        returns.append(total)
    return float(np.mean(returns))


# ---------------------------------------------------------------- SB3 agents (ours, DDPG, TD3)


def run_sb3(algo: str, setup: dict, seed: int, eval_episodes: int) -> dict:
    seed_all(seed)
    env = EpisodeSeeding(setup["make_env"](seed), seed)
    action_dim = int(np.prod(env.action_space.shape))
    if algo == "NAF" and "cfg" in setup:
        model = make_naf(setup["cfg"].naf, env, seed)  # exactly the Chapter 9 training's agent
    else:
        common = dict(
            learning_rate=setup["learning_rate"], buffer_size=setup["buffer_size"],
            learning_starts=setup["learning_starts"], batch_size=setup["batch_size"], tau=setup["tau"],
            gamma=setup["gamma"], train_freq=1, gradient_steps=1, action_noise=make_noise(setup, action_dim, seed),
            policy_kwargs=dict(net_arch=list(setup["net_arch"])), seed=seed, device="cpu", verbose=0,
        )
        if algo == "NAF":
            model = NAF("MlpPolicy", env, reward_scale=setup["reward_scale"], max_grad_norm=setup["max_grad_norm"], **common)
        else:
            cls = {"DDPG": DDPG, "TD3": TD3}[algo]
            model = cls("MlpPolicy", scaled(env, setup["peer_reward_scale"]), **common)
    t0 = time.perf_counter()
    model.learn(setup["steps"])
    seconds = time.perf_counter() - t0
    reward = evaluate(lambda o: model.predict(o, deterministic=True)[0], setup["make_env"](seed), seed, eval_episodes)
    return dict(final_reward=reward, seconds=seconds, steps_per_s=setup["steps"] / seconds)


# ---------------------------------------------------------------- pfrl's NAF


class UnitActions(gym.ActionWrapper):
    """Actions in [-1, 1] (pfrl's mu is tanh-scaled into the space it is given), mapped affinely onto
    the task's bounds and clipped there (the Case 4 task rejects out-of-bounds actions)."""

    def __init__(self, env: gym.Env):
        super().__init__(env)
        self._lo, self._hi = env.action_space.low, env.action_space.high
        self.action_space = gym.spaces.Box(-1.0, 1.0, env.action_space.shape, np.float32)

    def action(self, action):
        a = self._lo + (np.clip(action, -1.0, 1.0) + 1.0) * 0.5 * (self._hi - self._lo)
        return np.clip(a, self._lo, self._hi).astype(self.env.action_space.dtype)


def run_pfrl(setup: dict, seed: int, eval_episodes: int) -> dict:
    import pfrl  # optional: the bench extra
    from pfrl.agents import DQN
    from pfrl.q_functions import FCQuadraticStateQFunction
    from pfrl.replay_buffers import ReplayBuffer

    class OUExplorer(pfrl.explorer.Explorer):
        """Uniform actions during the warm-up, then greedy + the shared decaying OU noise, clipped."""

        def __init__(self, noise: DecayingOUNoise, warmup: int, rng: np.random.Generator):
            self.noise, self.warmup, self.rng = noise, warmup, rng

        def select_action(self, t, greedy_action_func, action_value=None):
            a = greedy_action_func()
            if t < self.warmup:
                return self.rng.uniform(-1.0, 1.0, a.shape).astype(np.float32)
            return np.clip(a + self.noise(), -1.0, 1.0).astype(np.float32)

    seed_all(seed)
    pfrl.utils.set_random_seed(seed)
    base = EpisodeSeeding(setup["make_env"](seed), seed)
    env = scaled(UnitActions(base), setup["reward_scale"])
    obs_dim = int(np.prod(env.observation_space.shape))
    action_dim = int(np.prod(env.action_space.shape))
    depth, width = len(setup["net_arch"]), setup["net_arch"][0]
    assert all(w == width for w in setup["net_arch"]), "pfrl's FCQuadraticStateQFunction has one hidden width"
    q_func = FCQuadraticStateQFunction(obs_dim, action_dim, n_hidden_channels=width, n_hidden_layers=depth,
                                       action_space=env.action_space)
    noise = make_noise(setup, action_dim, seed)
    explorer = OUExplorer(noise, setup["learning_starts"], np.random.default_rng([seed, 0x0A1]))
    agent = DQN(
        q_func, th.optim.Adam(q_func.parameters(), lr=setup["learning_rate"]), ReplayBuffer(setup["buffer_size"]),
        setup["gamma"], explorer,
        # pfrl asserts replay_start_size >= minibatch (SB3 samples with replacement from fewer)
        replay_start_size=max(setup["learning_starts"], setup["batch_size"]), minibatch_size=setup["batch_size"],
        update_interval=1, target_update_interval=1, target_update_method="soft", soft_update_tau=setup["tau"],
        clip_delta=False, max_grad_norm=setup["max_grad_norm"], phi=lambda x: np.asarray(x, dtype=np.float32),
    )
    t0 = time.perf_counter()
    obs, _ = env.reset(seed=seed)
    for _ in range(setup["steps"]):
        obs, r, terminated, truncated, _ = env.step(agent.act(obs))
        agent.observe(obs, r, terminated, truncated)
        if terminated or truncated:
            noise.reset()
            obs, _ = env.reset()
    seconds = time.perf_counter() - t0

    def act(o):
        with agent.eval_mode():
            return agent.act(o)

    reward = evaluate(act, UnitActions(setup["make_env"](seed)), seed, eval_episodes)
    return dict(final_reward=reward, seconds=seconds, steps_per_s=setup["steps"] / seconds)


# ---------------------------------------------------------------- driver


def bench_task(setup: dict, algos: list[str], seeds: list[int], eval_episodes: int) -> dict:
    runs: dict[str, list[dict]] = {a: [] for a in algos}
    for seed in seeds:
        for algo in algos:
            res = run_pfrl(setup, seed, eval_episodes) if algo == "pfrl_NAF" else run_sb3(algo, setup, seed, eval_episodes)
            runs[algo].append(res)
            print(f"  {setup['name']} {algo:9s} seed {seed}: final reward {res['final_reward']:12.4g}  "
                  f"{res['steps_per_s']:6.0f} steps/s  {res['seconds']:6.0f} s", flush=True)
    out = {"steps": setup["steps"], "seeds": list(seeds), "eval_episodes": eval_episodes}
    for algo, rs in runs.items():
        out[algo] = {
            "final_reward": float(np.mean([r["final_reward"] for r in rs])),
            "per_seed": [r["final_reward"] for r in rs],
            "steps_per_s": float(np.mean([r["steps_per_s"] for r in rs])),
            "seconds": float(np.mean([r["seconds"] for r in rs])),
        }
    return out


def print_table(title: str, res: dict, algos: list[str]) -> None:
    print(f"\n{title}")
    head = f"{'':24s}" + "".join(f"{a:>12s}" for a in algos)
    print(head)
    rows = (("final_reward", "final reward (mean)", "{:12.4g}"), ("steps_per_s", "env steps / s", "{:12.0f}"),
            ("seconds", "wall s / run", "{:12.0f}"))
    for key, label, fmt in rows:
        print(f"{label:24s}" + "".join(fmt.format(res[a][key]) for a in algos))
        if "NAF" in algos:
            # Rewards are negative on both tasks: ratio > 1 is a peer *worse* than NAF by that factor.
            print(f"{'  ratio to NAF':24s}" + "".join(f"{res[a][key] / res['NAF'][key]:12.2f}" for a in algos))
    for a in algos:
        print(f"  per-seed final reward {a:9s}: " + ", ".join(f"{v:.4g}" for v in res[a]["per_seed"]))
    print("  (rewards are negative: a reward ratio above 1 is a peer worse than NAF by that factor)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pendulum-steps", type=int, default=10_000)
    parser.add_argument("--case4-episodes", type=int, default=20)
    parser.add_argument("--seeds", type=int, nargs="+", default=None,
                        help="seeds of both tasks (default: 0 1 2 on Pendulum, 0 1 on Case 4)")
    parser.add_argument("--eval-episodes", type=int, default=5)
    parser.add_argument("--only", nargs="+", default=[], choices=[*TASKS, *ALGOS],
                        help="restrict to these tasks and/or algorithms")
    parser.add_argument("--params", default=str(ROOT / "params.yaml"))
    parser.add_argument("--out", default=str(RESULTS), help="JSON to update (the tasks run replace their entries)")
    args = parser.parse_args()
    th.set_num_threads(1)
    tasks = [t for t in TASKS if t in args.only] or list(TASKS)
    algos = [a for a in ALGOS if a in args.only] or list(ALGOS)
    if "pfrl_NAF" in algos and importlib.util.find_spec("pfrl") is None:  # before any training, not after
        raise SystemExit("pfrl_NAF needs pfrl, the optional bench extra: `make bench` installs it "
                         "(or `pip install -c requirements.lock -e '.[bench]'`); or leave pfrl_NAF out with --only")

    out_path = Path(args.out)
    results = json.loads(out_path.read_text()) if out_path.exists() else {}
    t_start = time.perf_counter()
    for task in tasks:
        if task == "pendulum":
            setup, seeds = pendulum_setup(args.pendulum_steps), args.seeds or [0, 1, 2]
        else:
            setup, seeds = case4_setup(args.case4_episodes, args.params), args.seeds or [0, 1]
        print(f"{setup['name']}: {len(seeds)} seeds x {setup['steps']} steps, net {setup['net_arch']}, "
              f"batch {setup['batch_size']}, tau {setup['tau']}, lr {setup['learning_rate']}", flush=True)
        res = bench_task(setup, algos, seeds, args.eval_episodes)
        if task == "case4":
            res["episodes"] = args.case4_episodes
            res["note"] = (f"{args.case4_episodes} training episodes of {setup['episode_steps']} steps per run, "
                           "far below the thesis' 550: a short-budget comparison, not the thesis' result")
        results[task] = res
        title = (f"Pendulum-v1: {len(seeds)} seeds x {setup['steps']} steps, {args.eval_episodes} eval episodes/seed"
                 if task == "pendulum" else
                 f"Case 4: {len(seeds)} seeds x {args.case4_episodes} episodes ({setup['steps']} steps), "
                 f"{args.eval_episodes} eval episodes/seed, task reward units\n"
                 f"  NOTE: {args.case4_episodes} episodes is far from the thesis' 550-episode training budget")
        print_table(title, res, algos)
    print(f"\ntotal wall time {time.perf_counter() - t_start:.0f} s")
    out_path.parent.mkdir(parents=True, exist_ok=True)
    out_path.write_text(json.dumps(results, indent=2) + "\n")
    print(f"wrote {out_path.relative_to(ROOT) if out_path.is_relative_to(ROOT) else out_path}")


if __name__ == "__main__":
    main()
