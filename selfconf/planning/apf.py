"""Artificial Potential Fields (Khatib [64]) as the model-based avoidance of Sec 11.4.3.

A torque controller at the physics rate (200 Hz), on the arm's dynamic model (MuJoCo's M(q), bias
forces and Jacobians: "the knowledge of the dynamical model of the manipulator"):

    tau = J_e^T Lambda_e (-k_vel (xdot_e - v_d))                      attraction to x*
        + sum_{links, obstacles, rho < rho0} J_p^T eta (1/rho - 1/rho0) / rho^2 n    repulsion
        - k_null M(q) qdot                                             joint damping (null space)
        + c(q, qdot)                                                   Coriolis / centrifugal

with v_d = (k_att / k_vel)(x* - x_e) saturated at ``v_att`` (Khatib's velocity limit),
Lambda_e = (J_e M^-1 J_e^T)^-1, rho and the closest points p (on the link) and p_o (on the obstacle)
from ``mujoco.mj_geomDistance``'s ``fromto``, n = (p - p_o) / |p - p_o|, J_p the translational
Jacobian of the link at p. Gravity is compensated by the model (``gravcomp``), as for the DRL arm;
tau is clipped to the torque limits. The arm's velocity actuators are switched off (zero gains):
APF commands torques, where DRL commands velocity references.
"""

from __future__ import annotations

import mujoco
import numpy as np

from selfconf.config import APFCfg
from selfconf.robots import comau_smart3 as robot

#: rho is floored at this distance in the repulsion (a penetrating link is pushed at its maximum), m.
RHO_MIN = 0.01


class APF:
    """The APF torque law on the model ``model`` (an ``mujoco.MjModel`` of the scene)."""

    def __init__(self, model: mujoco.MjModel, cfg: APFCfg, obstacle_geoms: tuple[str, ...]):
        self.m, self.cfg = model, cfg
        name = lambda kind, n: mujoco.mj_name2id(model, kind, n)  # noqa: E731
        self._ee = name(mujoco.mjtObj.mjOBJ_SITE, robot.EE_SITE)
        self._robot = [name(mujoco.mjtObj.mjOBJ_GEOM, g) for g in robot.COLLISION_GEOMS]
        self._obstacles = [name(mujoco.mjtObj.mjOBJ_GEOM, g) for g in obstacle_geoms]
        nv = model.nv
        self._jac, self._jp = np.zeros((3, nv)), np.zeros((3, nv))
        self._M = np.zeros((nv, nv))
        self._fromto = np.zeros(6)
        self._tau_max = robot.TORQUE_LIMIT

    def torque(self, d: mujoco.MjData, target) -> np.ndarray:
        """tau at the state of ``d`` (after ``mj_step1``: kinematics, M, bias and passive forces)."""
        m, c = self.m, self.cfg
        mujoco.mj_jacSite(m, d, self._jac, None, self._ee)
        mujoco.mj_fullM(m, d, self._M)
        j, qd = self._jac, d.qvel
        minv_jt = np.linalg.solve(self._M, j.T)
        lam = np.linalg.inv(j @ minv_jt + 1e-6 * np.eye(3))
        v_d = (c.k_att / c.k_vel) * (np.asarray(target) - d.site_xpos[self._ee])
        speed = np.linalg.norm(v_d)
        if speed > c.v_att:
            v_d *= c.v_att / speed
        tau = j.T @ (lam @ (-c.k_vel * (j @ qd - v_d)))
        for g in self._robot:
            body = m.geom_bodyid[g]
            for o in self._obstacles:
                rho = mujoco.mj_geomDistance(m, d, g, o, c.rho0, self._fromto)
                if rho >= c.rho0:
                    continue
                p, n = self._fromto[:3], self._fromto[:3] - self._fromto[3:]
                norm = np.linalg.norm(n)
                if rho <= 0.0 or norm < 1e-9:  # touching or inside: away from the obstacle's centre
                    n = p - d.geom_xpos[o]
                    norm = np.linalg.norm(n)
                n = n / max(norm, 1e-9)
                r = max(rho, RHO_MIN)
                mujoco.mj_jac(m, d, self._jp, None, p, body)
                tau += self._jp.T @ (c.eta * (1.0 / r - 1.0 / c.rho0) / r**2 * n)
        tau += -c.k_null * (self._M @ qd) + (d.qfrc_bias - d.qfrc_gravcomp)
        return np.clip(tau, -self._tau_max, self._tau_max)


def step_env(env, apf: APF, n_sub: int) -> dict:
    """One control step of a scenario's environment (a ``DmControlGym``) under APF torques: the
    task moves the obstacles and the target as in any step, the arm integrates ``n_sub`` physics
    steps with tau recomputed at each. Returns the task's ``last_info``."""
    dm = env.dm_env
    physics, task = dm.physics, dm.task
    task.before_step(np.zeros(len(robot.JOINT_NAMES)), physics)
    m, d = physics.model.ptr, physics.data.ptr
    m.actuator_gainprm[:, 0] = 0.0  # velocity loop off: torques only
    m.actuator_biasprm[:, 2] = 0.0
    target = physics.target_position().copy()
    for _ in range(n_sub):
        mujoco.mj_step1(m, d)
        d.qfrc_applied[:] = apf.torque(d, target)
        mujoco.mj_step2(m, d)
    d.qfrc_applied[:] = 0.0
    mujoco.mj_forward(m, d)
    task.after_step(physics)
    return dict(task.last_info)
