"""Throughput of the Chapter 6 switching environment against the compiled loop it steps.

Usage (from the repository root)::

    PYTHONPATH=. python benchmarks/bench_switching_env.py [--params params.yaml] [--episodes 20]

What it measures, in this invocation, on the same references:

* kernel: the Chapter 5 ``simulate`` call over a whole 5 s episode reference (100,000 steps at
  5e-5 s, one structure, no per-step logs), i.e. the compiled loop with no environment around it;
* environment: ``--episodes`` episodes of the Gymnasium view (``reset`` + 99 ``step`` calls, each
  one decision of 1000 simulation steps, a switch every 5 decisions), counted in simulation steps;
* the ratio environment / kernel: what dm_control, the Gymnasium adapter, the observation and the
  reward (6.17) cost on top of the physics. A training needs 500 x 100,000 = 50 million steps.

Only the ratio is meant to travel between machines. Takes well under a minute.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from selfconf.config import load_params  # noqa: E402
from selfconf.control.switched import Reference, simulate  # noqa: E402
from selfconf.envs import ism_switching as sw  # noqa: E402
from selfconf.robots.planar import comau_planar  # noqa: E402


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default=str(ROOT / "params.yaml"))
    ap.add_argument("--episodes", type=int, default=20)
    args = ap.parse_args(argv)
    p = load_params(args.params)
    c = p.ch5.comau
    robot = comau_planar(c.robot)
    rng = np.random.default_rng(0)
    specs = [sw.sample_episode(rng, p.ch6) for _ in range(args.episodes)]
    refs = []
    for s in specs:
        r = sw.episode_reference(s, p.ch6.episode.t_final, c.sim.dt, c.cruise_factor)
        n = r.q.shape[0] - 1
        refs.append(Reference(r.q[:n], r.qd[:n], r.qdd[:n]))

    def kernel():
        for s, r in zip(specs, refs):
            simulate(robot, c.control, r, c.sim.dt, s.q0, k_r_nominal=np.array(c.robot.k_r), mode="dec",
                     log_every=10 ** 9)

    env = sw.make_gym_env(c, p.ch6, 50.0, seed=0)
    actions = [np.array([1.0 + (k // 5) % 2], np.float32) for k in range(99)]

    def environment():
        steps = 0
        for s in specs:
            env.dm_env.task.fixed = s
            env.reset(seed=0)
            for a in actions:
                *_, term, trunc, _ = env.step(a)
                if term or trunc:
                    break
            steps += env.dm_env.physics._k
        return steps

    kernel()  # warm-up: JIT compile or cache load
    environment()
    t0 = time.perf_counter()
    kernel()
    t_kernel = time.perf_counter() - t0
    t0 = time.perf_counter()
    steps = environment()
    t_env = time.perf_counter() - t0
    n_kernel = sum(r.q.shape[0] for r in refs)
    k_sps, e_sps = n_kernel / t_kernel, steps / t_env
    print(f"{args.episodes} episodes of {p.ch6.episode.t_final:g} s at dt = {c.sim.dt:g} s")
    print(f"kernel      : {n_kernel} steps in {t_kernel:.3f} s -> {k_sps:,.0f} steps/s")
    print(f"environment : {steps} steps in {t_env:.3f} s -> {e_sps:,.0f} steps/s "
          f"({e_sps / 1000:,.0f} decisions of 1000 steps per second)")
    print(f"ratio environment / kernel: {e_sps / k_sps:.2f}")
    print(f"one training's simulation (50 million steps) at this rate: {50e6 / e_sps:.0f} s")


if __name__ == "__main__":
    main()
