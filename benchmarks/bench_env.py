"""Control steps per second of the Chapter 9 collision-avoidance task against raw MuJoCo.

Usage (from the repository root)::

    .venv/bin/python benchmarks/bench_env.py [--params params.yaml] [--case case4]
                                             [--steps 20000] [--repeat 3]

What it measures (best of ``--repeat`` runs each, same model, same random actions):

* dm_control: ``Environment.step`` of the task (reset every 360 steps, as in training);
* gym: the same through :class:`selfconf.envs.gym_adapter.DmControlGym` (float32 flattening);
* raw: ``mujoco.mj_step(model, data, n_sub)`` on the task's compiled model with the same controls,
  i.e. the physics alone, ``control_dt / physics_dt`` physics steps per control step: the limit
  that no environment on this model can beat;
* the ratio env / raw, and the cost of the pieces of one control step (velocity-gain update,
  ``d_O`` by ``mj_geomDistance`` over the robot capsules, the reward of (9.6)).

Steps per second depend on the machine; only the ratios are meant to travel. Takes ~10 s.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import mujoco
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from selfconf.config import load_params  # noqa: E402
from selfconf.envs import collision_avoidance as ca  # noqa: E402
from selfconf.envs import reward as reward_mod  # noqa: E402
from selfconf.envs.actions import action_bound  # noqa: E402
from selfconf.envs.gym_adapter import DmControlGym  # noqa: E402
from selfconf.robots import comau_smart3 as robot  # noqa: E402


def _best(fn, repeat: int) -> float:
    return min(fn() for _ in range(repeat))


def _per_call_us(fn, n: int = 20_000) -> float:
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n * 1e6


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default=str(ROOT / "params.yaml"))
    ap.add_argument("--case", default="case4")
    ap.add_argument("--steps", type=int, default=20_000)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)

    cfg = load_params(args.params).ch9
    task = cfg.cases[args.case]
    n_sub = int(round(cfg.env.control_dt / cfg.env.physics_dt))
    rng = np.random.default_rng(0)
    vmax = action_bound(robot.velocity_limits(), cfg.env.action_bound)  # the task refuses actions beyond it
    actions = 0.5 * vmax * rng.uniform(-1.0, 1.0, (args.steps, 6))
    actions32 = actions.astype(np.float32)

    env = ca.make_env(task, cfg.scene, cfg.env, cfg.reward, seed=0)
    gym_env = DmControlGym(ca.make_env(task, cfg.scene, cfg.env, cfg.reward, seed=0))

    def run_dm() -> float:
        env.reset()
        t0 = time.perf_counter()
        for a in actions:
            if env.step(a).last():
                env.reset()
        return time.perf_counter() - t0

    def run_gym() -> float:
        gym_env.reset(seed=0)
        t0 = time.perf_counter()
        for a in actions32:
            _, _, term, trunc, _ = gym_env.step(a)
            if term or trunc:
                gym_env.reset()
        return time.perf_counter() - t0

    model = mujoco.MjModel.from_xml_string(robot.build_mjcf(cfg.scene, cfg.env))
    data = mujoco.MjData(model)

    def run_raw() -> float:
        mujoco.mj_resetData(model, data)
        t0 = time.perf_counter()
        for k, a in enumerate(actions):
            if k % cfg.env.n_steps == 0:
                mujoco.mj_resetData(model, data)
            data.ctrl[:] = a
            mujoco.mj_step(model, data, n_sub)
        return time.perf_counter() - t0

    run_dm(), run_gym(), run_raw()  # warm-up
    t_dm, t_gym, t_raw = (_best(f, args.repeat) for f in (run_dm, run_gym, run_raw))
    sps = {k: args.steps / t for k, t in (("dm_control", t_dm), ("gym", t_gym), ("raw", t_raw))}

    ph = env.physics
    env.reset()
    env.step(actions[0])
    a0 = actions[0]
    pieces = {
        "velocity-gain update": _per_call_us(ph.update_velocity_gains),
        f"d_O ({len(robot.COLLISION_GEOMS)} x mj_geomDistance)": _per_call_us(ph.obstacle_distance),
        "reward terms + (9.6)": _per_call_us(
            lambda: reward_mod.weighted(*reward_mod.reward_terms(0.3, a0, 0.2, cfg.reward), cfg.reward)),
        "observation (9.4)": _per_call_us(lambda: env.task.get_observation(ph)),
    }

    print(f"Chapter 9 collision avoidance, {args.case}: {n_sub} physics steps of {cfg.env.physics_dt:g} s "
          f"per control step; {args.steps} control steps, best of {args.repeat}")
    print(f"raw mj_step x {n_sub}  : {sps['raw']:10,.0f} control steps/s  ({1e6 / sps['raw']:6.1f} us/step)")
    for k in ("dm_control", "gym"):
        print(f"{k:<17}: {sps[k]:10,.0f} control steps/s  ({1e6 / sps[k]:6.1f} us/step)  "
              f"ratio to raw {sps[k] / sps['raw']:.2f}")
    print("pieces of one control step (us):")
    for k, v in pieces.items():
        print(f"  {k:<34} {v:6.2f}")
    per_training = cfg.episodes * cfg.env.n_steps
    print(f"one training ({cfg.episodes} x {cfg.env.n_steps} = {per_training:,} steps) spends "
          f"{per_training / sps['gym']:.0f} s in the environment (gym)")


if __name__ == "__main__":
    main()
