"""The Epson VT6's collision-avoidance agent (Sec 13.2, Figure 13.7): Chapter 9's NAF training on
the VT6 task of :mod:`selfconf.envs.vt6`, from ``params.yaml``'s ``ch13``.

The task is Chapter 10's ``ch13.case`` (Case 6: random target on the line, the sphere moving at
random in a plane) with the obstacle area scaled to the VT6 (``epson_vt6.scaled_task``), in the
VT6 scene (``epson_vt6.default_scene``); NAF, reward and episode length are Chapter 9's.
Artifacts as a Chapter 9 training under ``<data_dir>/ch13/`` (run ``vt6_s<seed>``).
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Callable

import numpy as np

from selfconf.config import Params, TaskCfg
from selfconf.envs.gym_adapter import DmControlGym
from selfconf.rl.training import RunPaths

RUN = "vt6"


def task(p: Params) -> TaskCfg:
    from selfconf.robots import epson_vt6

    return epson_vt6.scaled_task(p.ch10.cases[p.ch13.case])


def make_env(p: Params, seed: int, *, weld: bool = False, n_steps: int | None = None) -> DmControlGym:
    """The VT6 task (``weld``: with the spot-welding target of ``ch13.weld``)."""
    from selfconf.envs import vt6
    from selfconf.robots import epson_vt6

    return vt6.make_env(task(p), epson_vt6.default_scene(p.ch9.scene), p.ch9.env, p.ch9.reward,
                        p.ch13.weld if weld else None, seed, n_steps)


def run_paths(p: Params) -> RunPaths:
    return RunPaths(Path(p.data_dir), RUN, p.ch13.seed, chapter="ch13")


def train(p: Params, *, progress: bool = True, stop_after: int | None = None) -> list[dict]:
    """550 episodes of NAF on the VT6 task (Figure 13.7)."""
    from selfconf.rl.training import ReachingStats, make_naf, train_naf

    c, seed, paths = p.ch13, p.ch13.seed, run_paths(p)
    shaping = [p.ch9.model_dump_json(include={"reward", "env", "naf"}), task(p).model_dump_json(),
               str(c.episodes), str(seed)]
    key = hashlib.sha256("|".join(shaping).encode()).hexdigest()[:16]  # the resume guard
    return train_naf(
        make_env(p, seed), lambda vec: make_naf(p.ch9.naf, vec, seed), key, seed=seed, episodes=c.episodes,
        n_steps=p.ch9.env.n_steps, out_dir=paths.train, model_dir=paths.models, work_dir=paths.work,
        meta={"run": RUN, "seed": seed}, stats=ReachingStats(), checkpoint_every=c.episodes,
        resume_every=c.resume_every, progress=progress, stop_after=stop_after, timings_path=paths.timings,
        desc=f"Epson VT6 seed {seed}")


def load_policy(p: Params) -> Callable[[np.ndarray], np.ndarray]:
    """The trained VT6 policy mu(x), batch in, batch out; a clear error if it is not trained."""
    import torch

    from selfconf.rl.evaluation import model_predict
    from selfconf.rl.training import WEIGHTS, load_weights, make_naf

    torch.set_num_threads(1)
    path = run_paths(p).train / WEIGHTS
    if not path.exists():
        raise FileNotFoundError(f"VT6 policy weights {path} not found (made by the ch13_train stage)")
    model = load_weights(make_naf(p.ch9.naf, make_env(p, 0), p.ch13.seed), path)
    return model_predict(model)
