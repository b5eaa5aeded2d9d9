"""The collision-avoidance task of Chapter 9 as a dm_control suite-style environment.

* Observation, exactly the state (9.4), an ``OrderedDict`` in this order: ``q`` (6, rad),
  ``qdot`` (6, rad/s), ``p_e`` (3, m), ``p_target`` (3, m), ``p_obstacle`` (3, m),
  ``obstacle_speed`` (1, m/s, |p_o dot|, 0 while stopped): 22 values, world frame.
* Action, the input (9.5): six joint-velocity references qdot*, rad/s, bounded by the joint
  velocity limits of :mod:`selfconf.robots.comau_smart3`. An action that is not finite or is out
  of bounds raises ``ValueError`` naming the joint and the bound: it is never clipped.
* Each control step (``EnvCfg.control_dt`` = 50 ms) runs ``control_dt / physics_dt`` physics
  steps of the stiff velocity loop ("near-perfect tracking", Sec 9.2.2), whose gains are
  rescheduled from M(q) at the start of the step (:class:`~selfconf.robots.comau_smart3.VelocityLoop`).
* Reward (9.6)-(9.10) through :func:`selfconf.envs.reward.reward` with d = |p_e - p*|, u = the
  action and d_O = the minimum distance between the robot's collision capsules and the obstacle
  sphere (``mujoco.mj_geomDistance``, capped at :data:`DISTANCE_CAP`); a collision is d_O <= 0.
  The per-step quantities are in :attr:`CollisionAvoidance.last_info`.
* Cases (Sec 9.4, :class:`~selfconf.config.TaskCfg`): target ``fixed`` (line centre, 0.60 m from
  the home end-effector) or ``random`` (uniform over the line surface, per episode); obstacle
  ``deterministic`` (back and forth at 0.2 m/s, starting at the -y end moving to +y) or
  ``random`` (start uniform on the path with a random direction (ours), then at each control step
  it stops with probability ``p_stop`` for a uniform number of steps in ``stop_steps``, or else
  reverses with probability ``p_reverse``; it bounces at the path ends in both modes);
  ``random_init``: q0 uniform over ``EnvCfg.random_init_range`` of each joint's range around home
  (the whole range at 1; otherwise q0 = home, q = 0). qdot0 = 0.
* Chapter 10's cases (Sec 10.2): Case 5, a ``conveyor`` target (uniform start on the line, then
  ``target_speed`` = 0.15 m/s along it, reflected at its ends; direction drawn at random, ours)
  with the random 1-D obstacle; Cases 6 and 7, a random target with the obstacle moving in an
  area (``random_plane``, 1.3 m x 0.75 m over the line at the path height) or a volume
  (``random_3d``): start uniform in the region with a random direction, then per control step the
  same stop / turn rates as on the path, a turn being a new uniform direction, reflected at the
  region's faces (ours).
* An episode is ``EnvCfg.n_steps`` (360) control steps; the end is a time limit (dm_env
  truncation, discount 1), never a termination.

Randomness comes only from the task's ``random`` (a ``numpy.random.Generator`` seeded from the
``seed`` argument), drawn in a fixed order at each reset (target, q0, obstacle) and, for the random
obstacle, once per control step.
"""

from __future__ import annotations

import logging
import math
from collections import OrderedDict

import mujoco
import numpy as np
from dm_control import mujoco as dm_mujoco
from dm_control.mujoco import engine as dm_engine
from dm_control.rl import control
from dm_env import specs

from selfconf.config import EnvCfg, Params, RewardCfg, SceneCfg, TaskCfg
from selfconf.envs import reward as reward_mod
from selfconf.envs.actions import action_bound
from selfconf.envs.seeding import SeededTask
from selfconf.robots import comau_smart3 as robot

#: Observation keys of (9.4), in order, with their sizes.
OBSERVATION_KEYS = ("q", "qdot", "p_e", "p_target", "p_obstacle", "obstacle_speed")
OBSERVATION_SIZES = (6, 6, 3, 3, 3, 1)
#: ``mj_geomDistance`` reports at most this distance, m (far beyond the scene; R_O ~ 1e-10 there).
DISTANCE_CAP = 10.0
#: The per-step quantities kept in ``last_info`` (the training code logs them).
INFO_KEYS = ("d_target", "d_obstacle", "collision", "R_T", "R_A", "R_O", "reward")
_RK4 = int(mujoco.mjtIntegrator.mjINT_RK4)  # an int: comparing with the pybind enum costs ~1 us

class Physics(dm_mujoco.Physics):
    """The scene's MuJoCo physics with the geometric queries of the task (no reward logic)."""

    def _reload_from_data(self, data):
        super()._reload_from_data(data)
        m = self.model.ptr
        self._m, self._d = m, self.data.ptr
        self._ee = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, robot.EE_SITE)
        self._obstacle_geom = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, robot.OBSTACLE_GEOM)
        self._obstacle_mocap = m.body_mocapid[
            mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, robot.OBSTACLE_BODY)]
        self._target_mocap = m.body_mocapid[
            mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, robot.TARGET_BODY)]
        self._robot_geoms = tuple(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, g)
                                  for g in robot.COLLISION_GEOMS)
        gain = getattr(self, "_velocity_gain", None)
        self.velocity_loop = None if gain is None else robot.VelocityLoop(m, gain)

    def step(self, nstep: int = 1) -> None:
        """dm_control's ``Physics.step``: the same MuJoCo calls in the same order (legacy step:
        ``mj_step2``, ``mj_step`` x (nstep - 1), ``mj_step1``, so mjData's position and velocity
        fields match the new state), the same check that no MuJoCo warning was raised, and the same
        error; without the per-call Python cost of the wrapper's context manager and ``model.opt``
        lookup (~15 us of a ~130 us control step)."""
        m, d, warnings, before = self._m, self._d, self._warnings, self._warnings_before
        np.copyto(before, warnings)
        if not self.legacy_step:
            mujoco.mj_step(m, d, nstep)
        elif m.opt.integrator != _RK4:
            mujoco.mj_step2(m, d)
            if nstep > 1:
                mujoco.mj_step(m, d, nstep - 1)
            mujoco.mj_step1(m, d)
        else:
            mujoco.mj_step(m, d, nstep)
            mujoco.mj_step1(m, d)
        if (warnings > before).any():
            self._invalid_state(before)

    def _invalid_state(self, before: np.ndarray) -> None:
        """dm_control's reaction to new MuJoCo warnings: ``PhysicsError``, or a logged warning
        inside ``suppress_physics_errors``."""
        new = np.greater(self._warnings, before)
        names = ", ".join(n for n, hit in zip(mujoco.mjtWarning.__members__, new) if hit)
        message = dm_engine._INVALID_PHYSICS_STATE.format(warning_names=names)  # noqa: SLF001
        if self._warnings_cause_exception:
            raise control.PhysicsError(message)
        logging.warning(message)

    def __getstate__(self):
        return self.data, getattr(self, "_velocity_gain", None)

    def __setstate__(self, state):
        data, self._velocity_gain = state
        super().__setstate__(data)

    def copy(self, share_model=False):
        self_copy = super().copy(share_model=share_model)
        gain = getattr(self, "_velocity_gain", None)
        if gain is not None:
            self_copy.set_velocity_gain(gain)
        return self_copy

    def set_velocity_gain(self, gain: float) -> None:
        """Bandwidth of the velocity loop, 1/s (``EnvCfg.velocity_gain``), kept across reloads."""
        self._velocity_gain = float(gain)
        self.velocity_loop = robot.VelocityLoop(self.model.ptr, gain)

    def update_velocity_gains(self) -> None:
        """Reschedule kv_i = gain * M_ii(q) at the current configuration (once per control step)."""
        self.velocity_loop.update(self._d)

    def ee_position(self) -> np.ndarray:
        """p_e, the tool-tip site position, m (a view into mjData)."""
        return self._d.site_xpos[self._ee]

    def target_position(self) -> np.ndarray:
        """p*, m (a view into mjData.mocap_pos)."""
        return self._d.mocap_pos[self._target_mocap]

    def obstacle_position(self) -> np.ndarray:
        """p_o, the sphere centre, m (a view into mjData.mocap_pos)."""
        return self._d.mocap_pos[self._obstacle_mocap]

    def set_target_position(self, p) -> None:
        self._d.mocap_pos[self._target_mocap] = p

    def set_obstacle_position(self, p) -> None:
        self._d.mocap_pos[self._obstacle_mocap] = p

    def obstacle_distances(self, distmax: float = DISTANCE_CAP) -> np.ndarray:
        """Signed distance of each robot collision geom to the obstacle sphere, m (<0: overlap).

        Uses the geom poses of the last kinematics pass (``Physics.step`` ends with one).
        """
        m, d, o = self._m, self._d, self._obstacle_geom
        return np.array([mujoco.mj_geomDistance(m, d, g, o, distmax, None) for g in self._robot_geoms])

    def obstacle_distance(self, distmax: float = DISTANCE_CAP) -> float:
        """d_O of (9.9): minimum distance between the robot's structure and the obstacle, m."""
        m, d, o = self._m, self._d, self._obstacle_geom
        best = distmax
        for g in self._robot_geoms:
            dist = mujoco.mj_geomDistance(m, d, g, o, distmax, None)
            if dist < best:
                best = dist
        return best


class CollisionAvoidance(SeededTask):
    """One case of Sec 9.4: reach the target with the tool tip, keep the arm off the obstacle."""

    def __init__(self, task: TaskCfg, scene: SceneCfg, env: EnvCfg, reward: RewardCfg,
                 random: int | np.random.Generator | None = None):
        super().__init__(random)
        self.cfg, self.scene, self.env, self.reward_cfg = task, scene, env, reward
        lim = robot.joint_limits()
        self._q_lo, self._q_hi = lim[:, 0].copy(), lim[:, 1].copy()
        self.set_speed_limits(robot.velocity_limits())
        self._path_lo, self._path_hi = -0.5 * scene.path_length, 0.5 * scene.path_length
        self._obstacle_step = scene.obstacle_speed * env.control_dt
        mot = scene.obstacle_motion
        if task.obstacle == "random" and mot.p_stop + mot.p_reverse > 1.0:
            raise ValueError(f"obstacle_motion: p_stop + p_reverse = {mot.p_stop + mot.p_reverse} > 1")
        self._p_stop, self._p_stop_or_reverse = mot.p_stop, mot.p_stop + mot.p_reverse
        self._stop_lo, self._stop_hi = mot.stop_steps
        if self._stop_lo > self._stop_hi:
            raise ValueError(f"obstacle_motion.stop_steps must be (min, max), got {mot.stop_steps}")
        self._random_obstacle = task.obstacle == "random"
        self._region_obstacle = task.obstacle in ("random_plane", "random_3d")
        if self._region_obstacle and mot.p_stop + mot.p_reverse > 1.0:
            raise ValueError(f"obstacle_motion: p_stop + p_reverse = {mot.p_stop + mot.p_reverse} > 1")
        self._region_lo = self._region_hi = None
        if self._region_obstacle:
            ax, ay = task.obstacle_area
            self._region_lo = np.array([task.obstacle_area_x - 0.5 * ax, -0.5 * ay, scene.path_z])
            self._region_hi = np.array([task.obstacle_area_x + 0.5 * ax, 0.5 * ay, scene.path_z])
            if task.obstacle == "random_3d":
                self._region_lo[2], self._region_hi[2] = task.obstacle_height
        self._region_dims = 3 if task.obstacle == "random_3d" else 2
        self._obs_vec = np.zeros(3)
        self._conveyor = task.target == "conveyor"
        self._target_step = task.target_speed * env.control_dt if self._conveyor else 0.0
        self._target_pos = np.zeros(3)
        self._target_dir = 1.0
        self._obs_pos = np.array([scene.path_x, self._path_lo, scene.path_z])
        self._obs_dir = 1.0
        self._obs_speed = 0.0
        self._stop_left = 0
        self._action = np.zeros(len(robot.JOINT_NAMES))
        self._reward = 0.0
        self.last_info: dict = {}


    def set_speed_limits(self, speed_limits: np.ndarray) -> None:
        """The arm's joint speeds; the action's bound is :func:`~selfconf.envs.actions.action_bound`
        of them and ``EnvCfg.action_bound``."""
        self._v_max = action_bound(speed_limits, self.env.action_bound)
        self._v_lo = -self._v_max

    # -- spec -----------------------------------------------------------------------------------
    def action_spec(self, physics):
        return specs.BoundedArray(shape=(len(robot.JOINT_NAMES),), dtype=np.float64,
                                  minimum=self._v_lo, maximum=self._v_max,
                                  name="qdot_ref[" + ",".join(robot.JOINT_NAMES) + "]")

    def observation_spec(self, physics):
        return OrderedDict((k, specs.Array((n,), np.float64, name=k))
                           for k, n in zip(OBSERVATION_KEYS, OBSERVATION_SIZES))

    # -- episode --------------------------------------------------------------------------------
    def sample_target(self) -> np.ndarray:
        """The target at the start of an episode: the line centre (``fixed``) or uniform over the
        line surface (``random``, and the start of a ``conveyor`` target)."""
        s = self.scene
        if self.cfg.target == "fixed":
            return robot.line_centre(s)
        x = s.line_x + s.line_depth * (self._random.random() - 0.5)
        y = s.line_width * (self._random.random() - 0.5)
        return np.array([x, y, s.line_height])

    def _random_direction(self) -> np.ndarray:
        """A uniform unit vector in the obstacle's plane (random_plane) or in space (random_3d)."""
        if self._region_dims == 2:
            a = self._random.uniform(0.0, 2.0 * np.pi)
            return np.array([np.cos(a), np.sin(a), 0.0])
        v = self._random.standard_normal(3)
        return v / np.linalg.norm(v)

    def initialize_episode(self, physics):
        target = self.sample_target()
        if self._conveyor:
            self._target_dir = 1.0 if self._random.random() < 0.5 else -1.0
        if self.cfg.random_init:
            q0 = self._random.uniform(*self.init_range())
        else:
            q0 = robot.home_qpos()
        if self._region_obstacle:
            self._obs_pos[:] = self._random.uniform(self._region_lo, self._region_hi)
            self._obs_vec = self._random_direction()
            y0 = self._obs_pos[1]
        elif self._random_obstacle:
            y0 = self._random.uniform(self._path_lo, self._path_hi)
            self._obs_dir = 1.0 if self._random.random() < 0.5 else -1.0
        else:
            y0, self._obs_dir = self._path_lo, 1.0
        d = physics.data
        d.qpos[:] = q0
        d.qvel[:] = 0.0
        d.ctrl[:] = 0.0
        d.act[:] = 0.0
        self._obs_pos[1] = y0
        self._target_pos[:] = target
        self._obs_speed = 0.0
        self._stop_left = 0
        physics.set_target_position(target)
        physics.set_obstacle_position(self._obs_pos)
        self._action[:] = 0.0
        self._reward = 0.0
        self.last_info = {}

    def init_range(self) -> tuple[np.ndarray, np.ndarray]:
        """Where ``random_init`` draws q0: ``EnvCfg.random_init_range`` of each joint's range around
        home (the whole range at 1, exactly)."""
        keep, home = 1.0 - self.env.random_init_range, robot.home_qpos()
        return self._q_lo + keep * (home - self._q_lo), self._q_hi + keep * (home - self._q_hi)

    def place_target(self, physics, target) -> None:
        """Move this episode's target to ``target`` after a reset (the reset's own draw is discarded);
        a conveyor target moves on from there."""
        self._target_pos[:] = target
        physics.set_target_position(self._target_pos)

    def _check_action(self, a: np.ndarray) -> None:
        if a.shape != self._v_max.shape:
            raise ValueError(f"action must have shape {self._v_max.shape} (joint velocity references "
                             f"of {', '.join(robot.JOINT_NAMES)}), got {a.shape}")
        if not (np.abs(a) <= self._v_max).all():  # the bound is symmetric; False for NaN too
            for i, (v, hi) in enumerate(zip(a, self._v_max)):
                if not (-hi <= v <= hi):
                    raise ValueError(
                        f"action[{i}] = {float(v)!r} rad/s for joint {robot.JOINT_NAMES[i]} is outside its "
                        f"action bound [-{hi:.6g}, {hi:.6g}] rad/s (actions are never clipped)")

    def _advance_target(self) -> None:
        """Conveyor target: one control step along the line (y), reflected at its ends."""
        half = 0.5 * self.scene.line_width
        y = self._target_pos[1] + self._target_dir * self._target_step
        if y > half:
            y, self._target_dir = 2.0 * half - y, -1.0
        elif y < -half:
            y, self._target_dir = -2.0 * half - y, 1.0
        self._target_pos[1] = y

    def _advance_region_obstacle(self) -> None:
        """Obstacle in an area or volume: per control step it stops (p_stop) or turns to a new
        random direction (p_reverse) as on the path, else moves at ``obstacle_speed``, reflected
        at the region's faces."""
        if self._stop_left == 0:
            u = self._random.random()
            if u < self._p_stop:
                self._stop_left = int(self._random.integers(self._stop_lo, self._stop_hi, endpoint=True))
            elif u < self._p_stop_or_reverse:
                self._obs_vec = self._random_direction()
        if self._stop_left > 0:
            self._stop_left -= 1
            self._obs_speed = 0.0
            return
        p = self._obs_pos + self._obstacle_step * self._obs_vec
        for i in range(self._region_dims):
            lo, hi = self._region_lo[i], self._region_hi[i]
            if p[i] > hi:
                p[i], self._obs_vec[i] = 2.0 * hi - p[i], -self._obs_vec[i]
            elif p[i] < lo:
                p[i], self._obs_vec[i] = 2.0 * lo - p[i], -self._obs_vec[i]
        self._obs_pos[:] = p
        self._obs_speed = self.scene.obstacle_speed

    def _advance_obstacle(self) -> None:
        if self._region_obstacle:
            self._advance_region_obstacle()
            return
        if self._random_obstacle and self._stop_left == 0:
            u = self._random.random()
            if u < self._p_stop:
                self._stop_left = int(self._random.integers(self._stop_lo, self._stop_hi, endpoint=True))
            elif u < self._p_stop_or_reverse:
                self._obs_dir = -self._obs_dir
        if self._stop_left > 0:
            self._stop_left -= 1
            self._obs_speed = 0.0
            return
        y = self._obs_pos[1] + self._obs_dir * self._obstacle_step
        if y > self._path_hi:
            y, self._obs_dir = 2.0 * self._path_hi - y, -1.0
        elif y < self._path_lo:
            y, self._obs_dir = 2.0 * self._path_lo - y, 1.0
        self._obs_pos[1] = y
        self._obs_speed = self.scene.obstacle_speed

    def before_step(self, action, physics):
        a = np.asarray(action, dtype=np.float64)
        self._check_action(a)
        self._action[:] = a
        physics._d.ctrl[:] = a  # noqa: SLF001 (as in get_observation)
        physics.update_velocity_gains()
        # The obstacle is kinematic: place it where it is at the end of this control step, so the
        # kinematics pass that ends Physics.step sees robot and obstacle at the same instant.
        self._advance_obstacle()
        physics.set_obstacle_position(self._obs_pos)
        if self._conveyor:
            self._advance_target()
            physics.set_target_position(self._target_pos)

    def after_step(self, physics):
        e = physics.ee_position() - physics.target_position()
        d_target = math.sqrt(e.dot(e))  # np.linalg.norm's own sum and root, without its wrapper
        d_obstacle = physics.obstacle_distance()
        cfg = self.reward_cfg
        r_t, r_a, r_o = reward_mod.reward_terms(d_target, self._action, d_obstacle, cfg)
        self._reward = float(reward_mod.weighted(r_t, r_a, r_o, cfg))  # (9.6)
        self.last_info = {"d_target": d_target, "d_obstacle": d_obstacle,
                          "collision": bool(d_obstacle <= 0.0), "R_T": float(r_t), "R_A": float(r_a),
                          "R_O": float(r_o), "reward": self._reward}

    def get_observation(self, physics):
        d = physics._d  # noqa: SLF001 (mujoco's MjData: dm_control's wrapper costs a lookup per field)
        obs = OrderedDict()
        obs["q"] = d.qpos.copy()
        obs["qdot"] = d.qvel.copy()
        obs["p_e"] = physics.ee_position().copy()
        obs["p_target"] = physics.target_position().copy()
        obs["p_obstacle"] = physics.obstacle_position().copy()
        obs["obstacle_speed"] = np.array([self._obs_speed])
        return obs

    def get_reward(self, physics):
        return self._reward


def make_env(task: TaskCfg, scene: SceneCfg, env: EnvCfg, reward: RewardCfg,
             seed: int | None = 0) -> control.Environment:
    """The dm_control environment of one case: ``EnvCfg.n_steps`` control steps per episode."""
    physics = Physics.from_xml_string(robot.build_mjcf(scene, env))
    physics.set_velocity_gain(env.velocity_gain)
    n_sub = int(round(env.control_dt / env.physics_dt))
    ca = CollisionAvoidance(task, scene, env, reward, random=seed)
    # dm_control ends the episode once step_count >= time_limit / control_timestep; the half step
    # keeps float rounding from moving the end to step n_steps + 1.
    time_limit = (env.n_steps - 0.5) * physics.timestep() * n_sub
    return control.Environment(physics, ca, time_limit=time_limit, n_sub_steps=n_sub)


def load(case: str, p: Params, seed: int | None = 0) -> control.Environment:
    """A thesis case by name, as ``dm_control.suite.load``: ``case1`` ... ``case4`` (and their
    ``_random_init`` variants) of ``ch9.cases``, ``case5`` ... ``case7`` of ``ch10.cases``, in
    Chapter 9's scene, timing and reward (``p``: :func:`selfconf.config.load_params`)."""
    cases = {**p.ch9.cases, **p.ch10.cases}
    if case not in cases:
        raise KeyError(f"no case {case!r}: ch9.cases and ch10.cases have {sorted(cases)}")
    return make_env(cases[case], p.ch9.scene, p.ch9.env, p.ch9.reward, seed)
