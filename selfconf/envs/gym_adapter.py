"""Gymnasium view of a dm_control environment (for stable-baselines3), without shimmy.

* observation: the dm_control ``OrderedDict`` flattened in its own order into one float32 ``Box``
  (for the collision-avoidance task: (9.4) = q, qdot, p_e, p_target, p_obstacle, |p_o dot|);
* action: a float32 ``Box`` with the bounds of the dm_control action spec; values are passed on
  unchanged (the task rejects out-of-spec actions, it never clips);
* ``reset(seed=s)`` re-seeds the task (``task.reseed(s)`` when it has one, else a fresh
  ``RandomState(s)``), so the same seed gives the same episode;
* ``step`` returns ``(obs, reward, terminated, truncated, info)``: a dm_control episode ends with
  ``discount == 0`` (terminated) or by the time limit (``discount == 1``: truncated); ``info`` is a
  copy of the task's ``last_info`` (per-step quantities) when it has one.

The wrapped environment stays usable through :attr:`DmControlGym.dm_env`.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from dm_control.rl import control

from selfconf.config import EnvCfg, RewardCfg, SceneCfg, TaskCfg


def _flat_size(spec) -> int:
    return int(sum(int(np.prod(s.shape)) for s in spec.values()))


def _inner_float32(bound: np.ndarray, up: bool) -> np.ndarray:
    """float32 bound inside the float64 one (a clipped float32 action must pass the task's check)."""
    b32 = bound.astype(np.float32)
    outside = (b32 < bound) if up else (b32 > bound)
    toward = np.float32(np.inf) if up else np.float32(-np.inf)
    return np.where(outside, np.nextafter(b32, toward), b32).astype(np.float32)


class DmControlGym(gym.Env):
    """A ``gymnasium.Env`` wrapping any dm_control ``control.Environment``."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(self, dm_env: control.Environment, render_mode: str | None = None,
                 render_size: tuple[int, int] = (240, 320), camera_id: int | str = -1):
        self.dm_env = dm_env
        self.render_mode = render_mode
        self._render_size = render_size
        self._camera_id = camera_id
        obs_spec = dm_env.observation_spec()
        self._obs_keys = tuple(obs_spec.keys())
        self._obs = np.zeros(_flat_size(obs_spec), dtype=np.float32)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, shape=self._obs.shape, dtype=np.float32)
        aspec = dm_env.action_spec()
        self._action_dtype = aspec.dtype
        lo = np.broadcast_to(np.asarray(aspec.minimum, np.float64), aspec.shape)
        hi = np.broadcast_to(np.asarray(aspec.maximum, np.float64), aspec.shape)
        self.action_space = gym.spaces.Box(_inner_float32(lo, up=True), _inner_float32(hi, up=False),
                                           shape=aspec.shape, dtype=np.float32)

    @property
    def task(self):
        return self.dm_env.task

    def _flatten(self, observation) -> np.ndarray:
        return np.concatenate([observation[k].ravel() for k in self._obs_keys], dtype=np.float32)

    def _info(self) -> dict[str, Any]:
        info = getattr(self.dm_env.task, "last_info", None)
        return dict(info) if info else {}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            task = self.dm_env.task
            if hasattr(task, "reseed"):
                task.reseed(seed)
            else:
                task._random = np.random.RandomState(seed)  # noqa: SLF001 (dm_control's own field)
        ts = self.dm_env.reset()
        return self._flatten(ts.observation), self._info()

    def step(self, action):
        ts = self.dm_env.step(np.asarray(action, dtype=self._action_dtype))
        terminated = bool(ts.last() and ts.discount == 0.0)
        truncated = bool(ts.last() and not terminated)
        return self._flatten(ts.observation), float(ts.reward), terminated, truncated, self._info()

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        h, w = self._render_size
        return self.dm_env.physics.render(height=h, width=w, camera_id=self._camera_id)

    def close(self):
        close = getattr(self.dm_env, "close", None)
        if close is not None:
            close()


def make_gym_env(task: TaskCfg, scene: SceneCfg, env: EnvCfg, reward: RewardCfg,
                 seed: int | None = 0) -> DmControlGym:
    """The collision-avoidance task of Chapter 9 as a Gymnasium environment."""
    from selfconf.envs.collision_avoidance import make_env

    return DmControlGym(make_env(task, scene, env, reward, seed))
