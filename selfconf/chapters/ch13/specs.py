"""The Epson VT6's collision-avoidance agent (Sec 13.2, Figure 13.7): Chapter 9's NAF training on
the VT6 task of :mod:`selfconf.envs.vt6`, from ``params.yaml``'s ``ch13``.

The task is Chapter 10's ``ch13.case`` (Case 6: random target on the line, the sphere moving at
random in a plane) with the obstacle area scaled to the VT6 (``ch13.area``), in the VT6 scene
(``ch13.scene``: Chapter 9's with the lengths scaled); NAF (``ch13.naf``), reward and episode length
are Chapter 9's.
Artifacts as a Chapter 9 training under ``<data_dir>/ch13/`` (run ``vt6_s<seed>``).
"""

from __future__ import annotations

from pathlib import Path

from selfconf.config import Params, SceneCfg, TaskCfg
from selfconf.envs.gym_adapter import DmControlGym
from selfconf.rl.runs import RunSpec
from selfconf.rl.training import RunPaths

RUN = "vt6"


def task(p: Params) -> TaskCfg:
    from selfconf.robots import epson_vt6

    return epson_vt6.scaled_task(p.ch10.cases[p.ch13.case], p.ch13.area)


def scene(p: Params) -> SceneCfg:
    """Chapter 9's scene with the VT6's lengths (``ch13.scene``)."""
    from selfconf.robots import epson_vt6

    return epson_vt6.scaled_scene(p.ch9.scene, p.ch13.scene)


def make_env(p: Params, seed: int, *, weld: bool = False, n_steps: int | None = None) -> DmControlGym:
    """The VT6 task (``weld``: with the spot-welding target of ``ch13.weld``)."""
    from selfconf.envs import vt6

    return vt6.make_env(task(p), scene(p), p.ch9.env, p.ch9.reward,
                        p.ch13.weld if weld else None, seed, n_steps)


def run_paths(p: Params) -> RunPaths:
    return RunPaths(Path(p.data_dir), RUN, p.ch13.seed, chapter="ch13")


def run_spec(p: Params) -> RunSpec:
    """550 episodes of NAF on the VT6 task (Figure 13.7), with Chapter 9's NAF (``ch13.naf``), reward and
    episode length."""
    c, c9, seed = p.ch13, p.ch9, p.ch13.seed
    return RunSpec(
        paths=run_paths(p), seed=seed, make_env=lambda s: make_env(p, s), naf=c.naf, episodes=c.episodes,
        n_steps=c9.env.n_steps,
        shaping={"task": task(p), "scene": scene(p), "reward": c9.reward, "env": c9.env},
        meta={"run": RUN, "seed": seed}, stage="ch13_train", checkpoint_every=c.episodes,
        resume_every=c.resume_every, desc=f"Epson VT6 seed {seed}")
