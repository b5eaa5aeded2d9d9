"""The UR5 teleoperation task of Chapter 12 as a dm_control environment.

* Observation, the state (12.1), an ``OrderedDict``: ``q`` (6, rad), ``p_e`` (3, m), ``p_target``
  (p*, 3, m), ``p_obstacle`` (the box centre, 3, m): 15 values in the robot frame. No velocities
  (Sec 12.2: they are not observed on the real robot).
* Action: qdot* (6, rad/s) within the UR5's joint speed limits; out of bounds or not finite raises
  (never clipped), as in Chapter 9.
* The reference: each episode plays one operator trajectory, ``reference_fn(random)`` -> (n, 3),
  n = the episode's steps. Step k (0-based) places the target at ``reference[k]`` before the
  physics runs and scores the robot against it after: the controller acts on the latest sample it
  has received (``reference[k-1]``, in its observation) while the operator has moved on, as a
  streamed reference arrives (ours). The reset shows ``reference[0]``.
* Reward (9.6) with Table 12.1's weights (:func:`selfconf.envs.reward.reward`); d_O is the minimum
  distance between the robot's capsules and the two obstacles, the box and the table
  (``mujoco.mj_geomDistance``); a collision is d_O <= 0. ``last_info`` adds the per-step terms of
  R_n (12.2) and R̂_n (12.6) (:mod:`selfconf.envs.reward`).
* Each control step (50 ms) runs the velocity loop of Chapter 9 for ``control_dt / physics_dt``
  physics steps (200 Hz, Sec 12.2.1). The robot starts at home at rest every episode.
"""

from __future__ import annotations

from collections import OrderedDict
from typing import Callable

import mujoco
import numpy as np
from dm_control.rl import control
from dm_env import specs

from selfconf.config import EnvCfg, RewardCfg, TeleopSceneCfg
from selfconf.envs import collision_avoidance as ca
from selfconf.envs import reward as reward_mod
from selfconf.envs.actions import action_bound
from selfconf.envs.reward import quadratic_reward, tracking_reward
from selfconf.envs.seeding import SeededTask
from selfconf.robots import ur5

OBSERVATION_KEYS = ("q", "p_e", "p_target", "p_obstacle")
OBSERVATION_SIZES = (6, 3, 3, 3)
INFO_KEYS = ("d_target", "d_obstacle", "collision", "R_T", "R_A", "R_O", "reward", "r_n", "r_hat")
ReferenceFn = Callable[[np.random.Generator], np.ndarray]


class TeleopPhysics(ca.Physics):
    """The UR5 scene's physics: Chapter 9's velocity loop and target, two static obstacles."""

    def _reload_from_data(self, data):
        super(ca.Physics, self)._reload_from_data(data)  # dm_control's own reload, not Chapter 9's names
        m = self.model.ptr
        self._m, self._d = m, self.data.ptr
        name = lambda kind, n: mujoco.mj_name2id(m, kind, n)  # noqa: E731
        self._ee = name(mujoco.mjtObj.mjOBJ_SITE, ur5.EE_SITE)
        self._target_mocap = m.body_mocapid[name(mujoco.mjtObj.mjOBJ_BODY, ur5.TARGET_BODY)]
        self._robot_geoms = tuple(name(mujoco.mjtObj.mjOBJ_GEOM, g) for g in ur5.COLLISION_GEOMS)
        self._obstacle_geoms = tuple(name(mujoco.mjtObj.mjOBJ_GEOM, g) for g in ur5.OBSTACLE_GEOMS)
        self._box_body = name(mujoco.mjtObj.mjOBJ_BODY, ur5.OBSTACLE_BODY)
        gain = getattr(self, "_velocity_gain", None)
        self.velocity_loop = None if gain is None else ca.robot.VelocityLoop(m, gain)

    def obstacle_position(self) -> np.ndarray:
        """p_o of (12.1): the box centre, m."""
        return self._d.xpos[self._box_body]

    def obstacle_distances(self, distmax: float = ca.DISTANCE_CAP) -> np.ndarray:
        """Distance of each robot capsule (rows) to the box and the table (columns), m."""
        m, d = self._m, self._d
        return np.array([[mujoco.mj_geomDistance(m, d, g, o, distmax, None) for o in self._obstacle_geoms]
                         for g in self._robot_geoms])

    def obstacle_distance(self, distmax: float = ca.DISTANCE_CAP) -> float:
        """d_O: the minimum robot-obstacle distance over the box and the table, m."""
        m, d = self._m, self._d
        best = distmax
        for g in self._robot_geoms:
            for o in self._obstacle_geoms:
                dist = mujoco.mj_geomDistance(m, d, g, o, distmax, None)
                if dist < best:
                    best = dist
        return best


class Teleoperation(SeededTask):
    """Track the operator's hand p* with the flange, keep the arm off the box and the table."""

    def __init__(self, reference_fn: ReferenceFn, n_steps: int, reward: RewardCfg,
                 random: int | np.random.Generator | None = None, *, bound: object):
        """``bound``: ``EnvCfg.action_bound`` (the UR5's own speed limits cap it)."""
        super().__init__(random)
        self.reference_fn, self.n_steps, self.reward_cfg = reference_fn, int(n_steps), reward
        self._v_max = action_bound(ur5.velocity_limits(), bound)
        self._action = np.zeros(6)
        self._k = 0
        self._reward = 0.0
        self.reference = np.zeros((self.n_steps, 3))
        self.last_info: dict = {}

    def action_spec(self, physics):
        return specs.BoundedArray(shape=(6,), dtype=np.float64, minimum=-self._v_max, maximum=self._v_max,
                                  name="qdot_ref[" + ",".join(ur5.JOINT_NAMES) + "]")

    def observation_spec(self, physics):
        return OrderedDict((k, specs.Array((n,), np.float64, name=k))
                           for k, n in zip(OBSERVATION_KEYS, OBSERVATION_SIZES))

    def initialize_episode(self, physics):
        ref = np.asarray(self.reference_fn(self._random), dtype=np.float64)
        if ref.shape != (self.n_steps, 3) or not np.all(np.isfinite(ref)):
            raise ValueError(f"reference must be a finite ({self.n_steps}, 3) array of p* points, m; "
                             f"got shape {ref.shape}")
        self.reference = ref
        d = physics.data
        d.qpos[:] = ur5.home_qpos()
        d.qvel[:] = 0.0
        d.ctrl[:] = 0.0
        self._k = 0
        physics.set_target_position(ref[0])
        self._action[:] = 0.0
        self._reward = 0.0
        self.last_info = {}

    def _check_action(self, a: np.ndarray) -> None:
        if a.shape != (6,):
            raise ValueError(f"action must have shape (6,) (qdot* of {', '.join(ur5.JOINT_NAMES)}), got {a.shape}")
        if not np.all(np.abs(a) <= self._v_max):  # False for NaN too
            i = int(np.argmax(~(np.abs(a) <= self._v_max)))
            raise ValueError(f"action[{i}] = {float(a[i])!r} rad/s for joint {ur5.JOINT_NAMES[i]} is outside its action "
                             f"bound [-{self._v_max[i]:.6g}, {self._v_max[i]:.6g}] rad/s (actions are never clipped)")

    def before_step(self, action, physics):
        a = np.asarray(action, dtype=np.float64)
        self._check_action(a)
        self._action[:] = a
        physics.data.ctrl[:] = a
        physics.update_velocity_gains()
        physics.set_target_position(self.reference[min(self._k, self.n_steps - 1)])
        self._k += 1

    def after_step(self, physics):
        d_target = float(np.linalg.norm(physics.ee_position() - physics.target_position()))
        d_obstacle = physics.obstacle_distance()
        cfg = self.reward_cfg
        r_t, r_a, r_o = reward_mod.reward_terms(d_target, self._action, d_obstacle, cfg)
        self._reward = float(reward_mod.weighted(r_t, r_a, r_o, cfg))  # (9.6)
        self.last_info = {"d_target": d_target, "d_obstacle": d_obstacle, "collision": bool(d_obstacle <= 0.0),
                          "R_T": float(r_t), "R_A": float(r_a), "R_O": float(r_o), "reward": self._reward,
                          "r_n": float(tracking_reward(d_target, self._action, cfg)),
                          "r_hat": float(quadratic_reward(d_target, self._action, cfg))}

    def get_observation(self, physics):
        obs = OrderedDict()
        obs["q"] = physics.data.qpos.copy()
        obs["p_e"] = physics.ee_position().copy()
        obs["p_target"] = physics.target_position().copy()
        obs["p_obstacle"] = physics.obstacle_position().copy()
        return obs

    def get_reward(self, physics):
        return self._reward


def make_env(reference_fn: ReferenceFn, n_steps: int, scene: TeleopSceneCfg, env: EnvCfg,
             reward: RewardCfg, seed: int | None = 0) -> control.Environment:
    """The dm_control environment: episodes of ``n_steps`` control steps, each playing
    ``reference_fn(task.random)``."""
    physics = TeleopPhysics.from_xml_string(ur5.build_mjcf(scene, env))
    physics.set_velocity_gain(env.velocity_gain)
    n_sub = int(round(env.control_dt / env.physics_dt))
    task = Teleoperation(reference_fn, n_steps, reward, random=seed, bound=env.action_bound)
    time_limit = (n_steps - 0.5) * physics.timestep() * n_sub
    return control.Environment(physics, task, time_limit=time_limit, n_sub_steps=n_sub)


def make_gym_env(reference_fn: ReferenceFn, n_steps: int, scene: TeleopSceneCfg, env: EnvCfg,
                 reward: RewardCfg, seed: int | None = 0):
    """The Gymnasium view (flattened (12.1), float32) for stable-baselines3."""
    from selfconf.envs.gym_adapter import DmControlGym

    return DmControlGym(make_env(reference_fn, n_steps, scene, env, reward, seed))


def fixed_reference(points: np.ndarray) -> ReferenceFn:
    """A reference function that always plays ``points`` (a test, experiment or replayed bag)."""
    pts = np.asarray(points, dtype=np.float64)
    return lambda random: pts
