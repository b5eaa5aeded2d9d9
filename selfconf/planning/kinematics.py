"""The planning model of Sec 11.2: the arm's kinematics and its distance to the obstacles it is told
about, on a private ``MjData`` of the scene's MJCF (the simulation's state is never touched).

* :meth:`KinematicModel.fk`: x_e = k(q), the tool tip (Algorithm 3, line 2);
* :meth:`KinematicModel.ik`: damped least-squares position IK of the target (orientation free:
  the task of Chapter 9 is a point), within the joint ranges;
* :meth:`KinematicModel.clearance`: min over the robot's capsules and the planning model's
  obstacles of ``mujoco.mj_geomDistance``. Without obstacles every configuration inside the joint
  ranges is valid: as in the simulation, only the obstacles count as collisions (contacts are
  disabled, :mod:`selfconf.robots.comau_smart3`).
"""

from __future__ import annotations

from typing import Sequence

import mujoco
import numpy as np

from selfconf.robots import comau_smart3 as robot


class KinematicModel:
    """Kinematics and obstacle clearance of the arm in the scene of ``xml``.

    ``obstacle_geoms``: names of the geoms that the planning model treats as obstacles (their
    poses are those of the mocap bodies set by :meth:`place`); empty = "without obstacles".
    ``joint_limits`` (6, 2) rad: the arm's ranges (default: the Comau's); any arm whose MJCF uses
    the Comau model's site and geom names (the VT6 of Chapter 13 does) plans here.
    """

    def __init__(self, xml: str, obstacle_geoms: Sequence[str] = (), joint_limits: np.ndarray | None = None):
        self.model = mujoco.MjModel.from_xml_string(xml)
        self.data = mujoco.MjData(self.model)
        m = self.model
        self._ee = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, robot.EE_SITE)
        self._robot = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, g) for g in robot.COLLISION_GEOMS]
        self._obstacles = []
        for g in obstacle_geoms:
            gid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, g)
            if gid < 0:
                raise ValueError(f"planning model: no geom named {g!r} in the scene")
            self._obstacles.append(gid)
        lim = robot.joint_limits() if joint_limits is None else np.asarray(joint_limits, float)
        self.q_lo, self.q_hi = lim[:, 0].copy(), lim[:, 1].copy()
        self._jac = np.zeros((3, m.nv))
        self.checks = 0  #: configurations whose clearance was computed (the planner's work)

    @property
    def has_obstacles(self) -> bool:
        return bool(self._obstacles)

    def place(self, body: str, position) -> None:
        """Put mocap body ``body`` (an obstacle of the planning model) at ``position``."""
        bid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, body)
        if bid < 0 or self.model.body_mocapid[bid] < 0:
            raise ValueError(f"planning model: {body!r} is not a mocap body")
        self.data.mocap_pos[self.model.body_mocapid[bid]] = position

    def _kinematics(self, q) -> None:
        self.data.qpos[:] = q
        mujoco.mj_kinematics(self.model, self.data)

    def fk(self, q) -> np.ndarray:
        """x_e = k(q): the tool-tip position, m."""
        self._kinematics(q)
        return self.data.site_xpos[self._ee].copy()

    def clearance(self, q) -> float:
        """Minimum distance between the arm at ``q`` and the planning model's obstacles, m
        (``inf`` without obstacles)."""
        self.checks += 1
        if not self._obstacles:
            return np.inf
        self._kinematics(q)
        m, d = self.model, self.data
        return min(mujoco.mj_geomDistance(m, d, g, o, 10.0, None) for g in self._robot for o in self._obstacles)

    def valid(self, q) -> bool:
        """Inside the joint ranges and not touching an obstacle of the planning model."""
        q = np.asarray(q)
        return bool(np.all(q >= self.q_lo) and np.all(q <= self.q_hi) and self.clearance(q) > 0.0)

    def ik(self, target, q0, tolerance: float = 0.005, iterations: int = 300,
           damping: float = 0.05, max_step: float = 0.2) -> tuple[np.ndarray, float]:
        """Damped least squares, dq = J^T (J J^T + lambda^2 I)^-1 (x* - k(q)) (at most ``max_step``
        rad per joint and iteration), clipped to the joint ranges, from ``q0`` and, if that stalls
        (a joint range in the way), again from home. Returns (q, residual distance in m): the best
        iterate if ``tolerance`` is not met (the caller decides what an unreachable target means)."""
        best = (np.asarray(q0, float), np.inf)
        for start in (q0, robot.home_qpos()):
            q, err = self._dls(np.asarray(target, float), np.asarray(start, float), tolerance, iterations,
                               damping, max_step)
            if err < best[1]:
                best = (q, err)
            if err <= tolerance:
                break
        return best

    def _dls(self, target, q, tolerance, iterations, damping, max_step):
        q = np.clip(q, self.q_lo, self.q_hi)
        best_q, best_e = q.copy(), np.inf
        lam2 = damping * damping
        for _ in range(iterations):
            self._kinematics(q)
            e = target - self.data.site_xpos[self._ee]
            err = float(np.linalg.norm(e))
            if err < best_e:
                best_q, best_e = q.copy(), err
            if err <= tolerance:
                break
            mujoco.mj_comPos(self.model, self.data)  # mj_jac reads cdof and subtree_com
            mujoco.mj_jacSite(self.model, self.data, self._jac, None, self._ee)
            j = self._jac
            dq = j.T @ np.linalg.solve(j @ j.T + lam2 * np.eye(3), e)
            big = np.max(np.abs(dq))
            if big > max_step:
                dq *= max_step / big
            q = np.clip(q + dq, self.q_lo, self.q_hi)
        return best_q, best_e
