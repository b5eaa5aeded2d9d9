"""The scenes and policies of Sec 11.4 (Cases A-C, spot welding) from ``params.yaml``'s ``ch11``.

* A and B deploy Chapter 10's experience-transfer policies of Cases 6 and 7 (run
  ``<policy>_s<ch11.policy_seed>`` under ``<data_dir>/ch10/train``) in their own training scene;
* C adds the box of :mod:`selfconf.envs.multi_obstacle` and deploys ``ch11``: an ex-novo training
  on the two-obstacle state with Chapter 9's settings (:func:`case_c_spec`), because the state
  changed and nothing could be transferred (Sec 11.4.2);
* the welding task is Case C's scene with the weld target and the box on its deterministic path.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import numpy as np

from selfconf.config import Params, ScenarioCfg, TaskCfg
from selfconf.envs.gym_adapter import DmControlGym

#: Case C's training run (``<data_dir>/ch11/train/case_c_s<seed>``).
CASE_C_RUN = "case_c"


def scenario(p: Params, name: str) -> ScenarioCfg:
    if name not in p.ch11.scenarios:
        raise KeyError(f"unknown scenario {name!r}; params.yaml ch11.scenarios has {sorted(p.ch11.scenarios)}")
    return p.ch11.scenarios[name]


def task_of(p: Params, name: str, random_init: bool) -> TaskCfg:
    """The scenario's TaskCfg: its Chapter 10 case with the initial pose of the protocol."""
    return p.ch10.cases[scenario(p, name).case].model_copy(update={"random_init": random_init})


def make_env(p: Params, name: str, seed: int, *, random_init: bool, weld: bool = False,
             n_steps: int | None = None) -> DmControlGym:
    """A Gymnasium view of scenario ``name`` (``weld``: the welding task in Case C's scene)."""
    from selfconf.envs import collision_avoidance as ca
    from selfconf.envs import multi_obstacle as mo

    c9, sc = p.ch9, scenario(p, name)
    task = task_of(p, name, random_init)
    if not sc.two_obstacles:
        if weld:
            raise ValueError("the welding task has two obstacles: use a two-obstacle scenario")
        env = c9.env if n_steps is None else c9.env.model_copy(update={"n_steps": n_steps})
        return DmControlGym(ca.make_env(task, c9.scene, env, c9.reward, seed))
    o2 = p.ch11.obstacle2
    if weld:
        o2 = o2.model_copy(update={"motion": p.ch11.weld.obstacle2_motion})
    return DmControlGym(mo.make_env(task, c9.scene, c9.env, c9.reward, o2, p.ch11.weld if weld else None,
                                    seed, n_steps=n_steps))


def run_paths(p: Params, name: str):
    """The :class:`~selfconf.rl.training.RunPaths` of the policy scenario ``name`` deploys."""
    from selfconf.rl.training import RunPaths

    sc, seed = scenario(p, name), p.ch11.policy_seed
    if sc.policy == "ch11":
        return RunPaths(Path(p.data_dir), CASE_C_RUN, seed, chapter="ch11")
    return RunPaths(Path(p.data_dir), sc.policy, seed, chapter="ch10")


def load_policy(p: Params, name: str) -> Callable[[np.ndarray], np.ndarray]:
    """The deterministic policy mu(x) (Eq. 3.22) of scenario ``name``, batch in, batch out.

    Raises ``FileNotFoundError`` naming the weights file (and the stage that makes it) if missing.
    """
    from selfconf.rl.runs import greedy, load_agent
    from selfconf.rl.training import WEIGHTS

    stage = "ch11_train" if scenario(p, name).policy == "ch11" else "ch10_scalability"
    model = load_agent(p.ch9.naf, make_env(p, name, 0, random_init=False), p.ch11.policy_seed,
                       run_paths(p, name).train / WEIGHTS, made_by=stage)
    return greedy(model)


def case_c_spec(p: Params, seed: int):
    """Case C's ex-novo training: Chapter 9's NAF, episodes and reward on the two-obstacle state."""
    from selfconf.rl.runs import RunSpec
    from selfconf.rl.training import RunPaths

    name = next(n for n, sc in p.ch11.scenarios.items() if sc.policy == "ch11")
    cfg = p.ch9
    return RunSpec(
        paths=RunPaths(Path(p.data_dir), CASE_C_RUN, seed, chapter="ch11"), seed=seed,
        make_env=lambda s: make_env(p, name, s, random_init=False), naf=cfg.naf, episodes=cfg.episodes,
        n_steps=cfg.env.n_steps,
        shaping={"task": task_of(p, name, False), "scene": cfg.scene, "env": cfg.env, "reward": cfg.reward,
                 "obstacle2": p.ch11.obstacle2},
        meta={"case": CASE_C_RUN, "seed": seed, "scenario": name}, stage="ch11_train",
        checkpoint_every=cfg.episodes, resume_every=cfg.resume_every, desc=f"Case C (two obstacles) seed {seed}")
