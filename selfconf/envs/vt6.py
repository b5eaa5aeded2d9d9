"""The collision-avoidance task of Chapter 9 on the Epson VT6 (Chapter 13, Secs 13.1.3 and 13.2).

The arm is :mod:`selfconf.robots.epson_vt6` (Table 13.1's ranges, speeds and torques) in its
scaled scene (``ch13.scene``, ``epson_vt6.scaled_scene``); the task is Chapter 9's (:class:`~selfconf.envs.
collision_avoidance.CollisionAvoidance`: state (9.4), action (9.5), reward (9.6)) with the VT6's
joint limits, one spherical obstacle moving in a plane (the virtual scene of Figure 13.6: "a
spherical obstacle ... where it can move freely in two directions", Case 6's motion in the area
``ch13.area``, ``epson_vt6.scaled_task``) and, for the experiment of Sec 13.2, the spot-welding target
(:class:`selfconf.envs.weld.WeldSequence`).

The VT6 model keeps the Comau model's geom, site and body names, so Chapter 9's
:class:`~selfconf.envs.collision_avoidance.Physics` (distances, positions, velocity loop) serves it
unchanged; only the limits the task checks and draws from are the VT6's.
"""

from __future__ import annotations

import numpy as np
from dm_control.rl import control

from selfconf.config import EnvCfg, RewardCfg, SceneCfg, TaskCfg, WeldCfg
from selfconf.envs import collision_avoidance as ca
from selfconf.envs.gym_adapter import DmControlGym
from selfconf.envs.weld import WeldSequence, WeldTarget, weld_points
from selfconf.robots import epson_vt6 as robot


class VT6Task(WeldTarget, ca.CollisionAvoidance):
    """Chapter 9's task with the VT6's joint ranges and speeds, optionally the weld target."""

    def __init__(self, task: TaskCfg, scene: SceneCfg, env: EnvCfg, reward: RewardCfg,
                 weld: WeldCfg | None = None, random: int | np.random.Generator | None = None):
        super().__init__(task, scene, env, reward, random)
        lim = robot.joint_limits()
        self._q_lo, self._q_hi = lim[:, 0].copy(), lim[:, 1].copy()
        self.set_speed_limits(robot.velocity_limits())
        self._weld = None if weld is None else WeldSequence(weld_points(scene, weld), weld.tolerance)


def make_env(task: TaskCfg, scene: SceneCfg, env: EnvCfg, reward: RewardCfg, weld: WeldCfg | None = None,
             seed: int | None = 0, n_steps: int | None = None) -> DmControlGym:
    """The Gymnasium view of the VT6 task (``n_steps`` control steps, default ``env.n_steps``)."""
    physics = ca.Physics.from_xml_string(robot.build_mjcf(scene, env))
    physics.set_velocity_gain(env.velocity_gain)
    n_sub = int(round(env.control_dt / env.physics_dt))
    steps = env.n_steps if n_steps is None else n_steps
    time_limit = (steps - 0.5) * physics.timestep() * n_sub
    return DmControlGym(control.Environment(physics, VT6Task(task, scene, env, reward, weld, random=seed),
                                            time_limit=time_limit, n_sub_steps=n_sub))
