"""Chapter 11's scenes with two obstacles (Sec 11.4, Case C; the spot-welding task, Figure 11.6).

The Chapter 9 task (:mod:`selfconf.envs.collision_avoidance`) with a second obstacle of another
shape: a box (``Obstacle2Cfg``) that moves at its own height. Everything of the first obstacle, the
target, the arm and the reward is the Chapter 9 task's own code; this module adds

* the box, a mocap body appended to the Chapter 9 MJCF (:func:`build_mjcf`);
* its motion: ``random_plane`` (the Case 6 motion of Sec 10.2 in the same area, at
  ``Obstacle2Cfg.height``, drawn from the task's generator after the first obstacle's draws) or
  ``deterministic`` (back and forth along y at ``Obstacle2Cfg.x`` and the same speed: the
  "different behaviour" of the welding task);
* the state: (9.4) followed by ``p_obstacle2`` (3) and ``obstacle2_speed`` (1), 26 values;
* d_O of (9.9) = min(d_o1, d_o2), the minimum over both obstacles (Sec 11.4: "in case of
  multiple obstacles, the minimum among all of the measured distances"); ``last_info`` also has
  ``d_obstacle1`` and ``d_obstacle2``;
* the ``weld`` target (Figure 11.7, :class:`selfconf.envs.weld.WeldSequence`): points on a circle
  on the production line, each reached at d_t <= ``WeldCfg.tolerance``, then the next;
  ``last_info["welds"]`` counts the points reached.
"""

from __future__ import annotations

from collections import OrderedDict

import mujoco
import numpy as np
from dm_control.rl import control
from dm_env import specs

from selfconf.config import EnvCfg, Obstacle2Cfg, RewardCfg, SceneCfg, TaskCfg, WeldCfg
from selfconf.envs import collision_avoidance as ca
from selfconf.envs.weld import WeldSequence, WeldTarget
from selfconf.envs.weld import weld_points as _weld_points
from selfconf.robots import comau_smart3 as robot

OBSTACLE2_BODY = OBSTACLE2_GEOM = "obstacle2"
OBSERVATION_KEYS = ca.OBSERVATION_KEYS + ("p_obstacle2", "obstacle2_speed")
OBSERVATION_SIZES = ca.OBSERVATION_SIZES + (3, 1)


def build_mjcf(scene: SceneCfg, env: EnvCfg, obstacle2: Obstacle2Cfg) -> str:
    """The Chapter 9 scene (:func:`selfconf.robots.comau_smart3.build_mjcf`) plus the box."""
    xml = robot.build_mjcf(scene, env)
    hx, hy, hz = obstacle2.half_size
    body = (f'    <body name="{OBSTACLE2_BODY}" mocap="true" pos="{obstacle2.x:.9g} 0 {obstacle2.height:.9g}">\n'
            f'      <geom name="{OBSTACLE2_GEOM}" type="box" size="{hx:.9g} {hy:.9g} {hz:.9g}" '
            f'rgba="0.9 0.2 0.2 0.6"/>\n    </body>\n  </worldbody>')
    if xml.count("</worldbody>") != 1:
        raise ValueError("the Chapter 9 MJCF must have exactly one </worldbody>")
    return xml.replace("  </worldbody>", body)


def weld_points(scene: SceneCfg, weld: WeldCfg) -> np.ndarray:
    """The weld points about the line centre (:func:`selfconf.envs.weld.weld_points`), m, (n, 3)."""
    return _weld_points(scene, weld, robot.line_centre(scene))


class Physics(ca.Physics):
    """The Chapter 9 physics with the box: d_O is the minimum over both obstacles."""

    def _reload_from_data(self, data):
        super()._reload_from_data(data)
        m = self.model.ptr
        self._obstacle2_geom = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, OBSTACLE2_GEOM)
        self._obstacle2_mocap = m.body_mocapid[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, OBSTACLE2_BODY)]

    def obstacle2_position(self) -> np.ndarray:
        return self._d.mocap_pos[self._obstacle2_mocap]

    def set_obstacle2_position(self, p) -> None:
        self._d.mocap_pos[self._obstacle2_mocap] = p

    def obstacle2_distance(self, distmax: float = ca.DISTANCE_CAP) -> float:
        """d_o2: minimum distance between the robot's structure and the box, m."""
        m, d, o = self._m, self._d, self._obstacle2_geom
        return min(mujoco.mj_geomDistance(m, d, g, o, distmax, None) for g in self._robot_geoms)

    def obstacle_distance(self, distmax: float = ca.DISTANCE_CAP) -> float:
        """d_O = min(d_o1, d_o2) (Sec 11.4)."""
        return min(super().obstacle_distance(distmax), self.obstacle2_distance(distmax))


class TwoObstacles(WeldTarget, ca.CollisionAvoidance):
    """A Chapter 9 case with a second, box-shaped obstacle, and optionally the weld target."""

    def __init__(self, task: TaskCfg, scene: SceneCfg, env: EnvCfg, reward: RewardCfg,
                 obstacle2: Obstacle2Cfg, weld: WeldCfg | None = None,
                 random: int | np.random.Generator | None = None):
        if task.target == "conveyor":
            raise ValueError("the two-obstacle scenes take a fixed or random target (or the weld target)")
        super().__init__(task, scene, env, reward, random)
        if task.obstacle_area is None:
            raise ValueError("the second obstacle moves in the case's obstacle_area: take a random_plane or random_3d case")
        self.obstacle2 = obstacle2
        self.weld = weld
        self._weld = None if weld is None else WeldSequence(weld_points(scene, weld), weld.tolerance)
        ax, ay = task.obstacle_area
        self._o2_lo = np.array([task.obstacle_area_x - 0.5 * ax, -0.5 * ay])
        self._o2_hi = np.array([task.obstacle_area_x + 0.5 * ax, 0.5 * ay])
        self._o2_pos = np.array([obstacle2.x, 0.0, obstacle2.height])
        self._o2_vec = np.zeros(3)
        self._o2_stop = 0
        self._o2_speed = 0.0

    def observation_spec(self, physics):
        return OrderedDict((k, specs.Array((n,), np.float64, name=k))
                           for k, n in zip(OBSERVATION_KEYS, OBSERVATION_SIZES))

    # -- the box's motion ----------------------------------------------------------------------
    def _draw_direction2(self) -> np.ndarray:
        a = self._random.uniform(0.0, 2.0 * np.pi)
        return np.array([np.cos(a), np.sin(a), 0.0])

    def _advance_obstacle2(self) -> None:
        step = self.scene.obstacle_speed * self.env.control_dt
        if self.obstacle2.motion == "deterministic":
            y = self._o2_pos[1] + self._o2_vec[1] * step
            half = 0.5 * self.obstacle2.path_length
            if abs(y) > half:
                y, self._o2_vec[1] = np.sign(y) * 2.0 * half - y, -self._o2_vec[1]
            self._o2_pos[1] = y
            self._o2_speed = self.scene.obstacle_speed
            return
        mot = self.scene.obstacle_motion
        if self._o2_stop == 0:
            u = self._random.random()
            if u < mot.p_stop:
                self._o2_stop = int(self._random.integers(mot.stop_steps[0], mot.stop_steps[1], endpoint=True))
            elif u < mot.p_stop + mot.p_reverse:
                self._o2_vec = self._draw_direction2()
        if self._o2_stop > 0:
            self._o2_stop -= 1
            self._o2_speed = 0.0
            return
        p = self._o2_pos[:2] + step * self._o2_vec[:2]
        for i in range(2):
            if p[i] > self._o2_hi[i]:
                p[i], self._o2_vec[i] = 2.0 * self._o2_hi[i] - p[i], -self._o2_vec[i]
            elif p[i] < self._o2_lo[i]:
                p[i], self._o2_vec[i] = 2.0 * self._o2_lo[i] - p[i], -self._o2_vec[i]
        self._o2_pos[:2] = p
        self._o2_speed = self.scene.obstacle_speed

    # -- episode ---------------------------------------------------------------------------------
    def initialize_episode(self, physics):
        super().initialize_episode(physics)  # target, q0, first obstacle: Chapter 9's draws
        if self.obstacle2.motion == "deterministic":
            self._o2_pos[:] = (self.obstacle2.x, -0.5 * self.obstacle2.path_length, self.obstacle2.height)
            self._o2_vec[:] = (0.0, 1.0, 0.0)
        else:
            self._o2_pos[:2] = self._random.uniform(self._o2_lo, self._o2_hi)
            self._o2_pos[2] = self.obstacle2.height
            self._o2_vec = self._draw_direction2()
        self._o2_stop, self._o2_speed = 0, 0.0
        physics.set_obstacle2_position(self._o2_pos)

    def before_step(self, action, physics):
        super().before_step(action, physics)
        self._advance_obstacle2()
        physics.set_obstacle2_position(self._o2_pos)

    def after_step(self, physics):
        super().after_step(physics)
        info = self.last_info
        info["d_obstacle1"] = float(ca.Physics.obstacle_distance(physics))
        info["d_obstacle2"] = float(physics.obstacle2_distance())

    def get_observation(self, physics):
        obs = super().get_observation(physics)
        obs["p_obstacle2"] = physics.obstacle2_position().copy()
        obs["obstacle2_speed"] = np.array([self._o2_speed])
        return obs


def make_env(task: TaskCfg, scene: SceneCfg, env: EnvCfg, reward: RewardCfg, obstacle2: Obstacle2Cfg,
             weld: WeldCfg | None = None, seed: int | None = 0, n_steps: int | None = None) -> control.Environment:
    """The dm_control environment of a two-obstacle scene (``n_steps`` control steps, default
    ``env.n_steps``)."""
    physics = Physics.from_xml_string(build_mjcf(scene, env, obstacle2))
    physics.set_velocity_gain(env.velocity_gain)
    n_sub = int(round(env.control_dt / env.physics_dt))
    task_ = TwoObstacles(task, scene, env, reward, obstacle2, weld, random=seed)
    steps = env.n_steps if n_steps is None else n_steps
    time_limit = (steps - 0.5) * physics.timestep() * n_sub
    return control.Environment(physics, task_, time_limit=time_limit, n_sub_steps=n_sub)
