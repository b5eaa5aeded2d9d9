"""Chapter 9's trainings (Sec 9.4): the run specification of one collision-avoidance training,
case ``paths.case`` with seed ``paths.seed``, from a ``Ch9Cfg`` (Chapter 9's own, an ablation
variant's, or Chapter 10's with its cases added). :mod:`selfconf.rl.runs` trains and loads it;
:mod:`selfconf.chapters.ch09.population` trains a case's seeds as one population."""

from __future__ import annotations

import gymnasium as gym

from selfconf.config import Ch9Cfg, TaskCfg
from selfconf.rl.runs import RunSpec
from selfconf.rl.training import RunPaths


def make_gym(cfg: Ch9Cfg, task: TaskCfg, seed: int) -> gym.Env:
    """The Gymnasium view of the Chapter 9 task (one home for how configs become an env)."""
    from selfconf.envs.gym_adapter import make_gym_env

    return make_gym_env(task, cfg.scene, cfg.env, cfg.reward, seed)


def run_spec(cfg: Ch9Cfg, paths: RunPaths, *, case: str | None = None, stage: str = "ch9_train") -> RunSpec:
    """The training of case ``case`` (default: the run's name, ``paths.case``) with seed
    ``paths.seed`` under ``cfg``, its artifacts at ``paths`` (made by DVC stage ``stage``)."""
    case, seed = case or paths.case, paths.seed
    if case not in cfg.cases:
        raise KeyError(f"unknown case {case!r}; params.yaml ch9.cases has {sorted(cfg.cases)}")
    task = cfg.cases[case]
    return RunSpec(
        paths=paths, seed=seed, make_env=lambda s: make_gym(cfg, task, s), naf=cfg.naf, episodes=cfg.episodes,
        n_steps=cfg.env.n_steps, shaping={"case": task, "reward": cfg.reward, "scene": cfg.scene, "env": cfg.env},
        meta={"case": case, "seed": seed}, stage=stage, checkpoint_every=cfg.eval.checkpoint_every,
        resume_every=cfg.resume_every, desc=f"{case} seed {seed}")
