"""Analytic planar models of Chapter 5: the 2-DoF VGA arm (Table 5.1) and the Comau Smart3-S2
vertical-planar 3-DoF model (Appendix A, Table A.1).

Both follow (2.19)/(5.7)-(5.8) with the rotor inertias of (5.13)-(5.15) reflected onto the joints:

    (B(q) + K_r^2 J_m) qdd + C(q, qd) qd + F_v qd + F_s sign(qd) + g(q) = tau

The numerical kernels are ``numba`` functions taking a flat parameter vector so that the compiled
simulation core (:mod:`selfconf.control.sim`) can call them; :class:`VGAArm` and
:class:`ComauPlanar` wrap them for Python use.

Conventions
-----------
* VGA arm: angles from the horizontal, gravity along -y (Siciliano et al., Ch 7). Link-side
  inertia only: the rotor term k_r^2 J_m is added by the caller, since k_r varies in time.
* Comau: angles from the vertical (``zero_pose``): (A.5) as printed, g_i = +gamma sin(...), is
  the gravity torque of an arm whose q = 0 hangs down; for q = 0 upright (the default: the Comau's
  home pose, and the only choice that reproduces the torque levels and the switching instants of
  Table 5.4 / Fig 5.9) g = -(A.5). B(q) of (A.2) with the
  typo in B_23 resolved (gamma_1 + gamma_6 l_2 cos q_3, the only value consistent with B_22 and
  B_13); C(q, qd) is *derived* from B by Christoffel symbols instead of transcribing (A.3), whose
  entries carry typos; g(q) of (A.5). In (A.5) the gamma_4 term lacks the gravity constant that
  multiplies the other two; ``gravity_on_gamma4`` chooses between (A.5) as printed (default: the
  torque and perturbation levels of Table 5.4 are only consistent with it) and the dimensionally
  consistent g gamma_4 sin q_1. Either way g = dU/dq for a potential U. See Deviations in
  thesis_tables.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

VGA = 0
COMAU = 1


# ---------------------------------------------------------------------------------------------
# VGA arm: rp = [a1, a2, l1, l2, m1, m2, I1, I2, grav]
# ---------------------------------------------------------------------------------------------
@njit(cache=True)
def _vga_mass(rp, q, out):
    a1, l1, l2, m1, m2, i1, i2 = rp[0], rp[2], rp[3], rp[4], rp[5], rp[6], rp[7]
    c2 = math.cos(q[1])
    out[0, 0] = i1 + m1 * l1 * l1 + i2 + m2 * (a1 * a1 + l2 * l2 + 2.0 * a1 * l2 * c2)
    out[0, 1] = i2 + m2 * (l2 * l2 + a1 * l2 * c2)
    out[1, 0] = out[0, 1]
    out[1, 1] = i2 + m2 * l2 * l2


@njit(cache=True)
def _vga_dmass(rp, q, out):
    a1, l2, m2 = rp[0], rp[3], rp[5]
    s2 = math.sin(q[1])
    out[:] = 0.0
    out[1, 0, 0] = -2.0 * m2 * a1 * l2 * s2
    out[1, 0, 1] = -m2 * a1 * l2 * s2
    out[1, 1, 0] = out[1, 0, 1]


@njit(cache=True)
def _vga_gravity(rp, q, out):
    a1, l1, l2, m1, m2, grav = rp[0], rp[2], rp[3], rp[4], rp[5], rp[8]
    c1 = math.cos(q[0])
    c12 = math.cos(q[0] + q[1])
    out[0] = (m1 * l1 + m2 * a1) * grav * c1 + m2 * l2 * grav * c12
    out[1] = m2 * l2 * grav * c12


# ---------------------------------------------------------------------------------------------
# Comau Smart3-S2 planar: rp = [g1..g6, l1, l2, l3, grav, grav_g4]
# ---------------------------------------------------------------------------------------------
@njit(cache=True)
def _comau_mass(rp, q, out):
    g1, g2, g3, g5, g6 = rp[0], rp[1], rp[2], rp[4], rp[5]
    l1, l2 = rp[6], rp[7]
    c2 = math.cos(q[1])
    c3 = math.cos(q[2])
    c23 = math.cos(q[1] + q[2])
    out[0, 0] = g3 + 2.0 * g5 * l1 * c2 + 2.0 * g6 * l2 * c3 + 2.0 * g6 * l1 * c23
    out[0, 1] = g2 + g5 * l1 * c2 + 2.0 * g6 * l2 * c3 + g6 * l1 * c23
    out[0, 2] = g1 + g6 * l2 * c3 + g6 * l1 * c23
    out[1, 1] = g2 + 2.0 * g6 * l2 * c3
    out[1, 2] = g1 + g6 * l2 * c3
    out[2, 2] = g1
    out[1, 0] = out[0, 1]
    out[2, 0] = out[0, 2]
    out[2, 1] = out[1, 2]


@njit(cache=True)
def _comau_dmass(rp, q, out):
    g5, g6 = rp[4], rp[5]
    l1, l2 = rp[6], rp[7]
    s2 = math.sin(q[1])
    s3 = math.sin(q[2])
    s23 = math.sin(q[1] + q[2])
    out[:] = 0.0
    # d/dq2
    out[1, 0, 0] = -2.0 * g5 * l1 * s2 - 2.0 * g6 * l1 * s23
    out[1, 0, 1] = -g5 * l1 * s2 - g6 * l1 * s23
    out[1, 0, 2] = -g6 * l1 * s23
    # d/dq3
    out[2, 0, 0] = -2.0 * g6 * l2 * s3 - 2.0 * g6 * l1 * s23
    out[2, 0, 1] = -2.0 * g6 * l2 * s3 - g6 * l1 * s23
    out[2, 0, 2] = -g6 * l2 * s3 - g6 * l1 * s23
    out[2, 1, 1] = -2.0 * g6 * l2 * s3
    out[2, 1, 2] = -g6 * l2 * s3
    for k in range(3):
        for i in range(3):
            for j in range(i):
                out[k, i, j] = out[k, j, i]


@njit(cache=True)
def _comau_gravity(rp, q, out):
    g4, g5, g6, grav, grav4 = rp[3], rp[4], rp[5], rp[9], rp[10]
    s1 = math.sin(q[0])
    s12 = math.sin(q[0] + q[1])
    s123 = math.sin(q[0] + q[1] + q[2])
    out[0] = grav4 * g4 * s1 + grav * (g5 * s12 + g6 * s123)
    out[1] = grav * (g5 * s12 + g6 * s123)
    out[2] = grav * g6 * s123


# ---------------------------------------------------------------------------------------------
# Generic kernels
# ---------------------------------------------------------------------------------------------
@njit(cache=True)
def link_terms(robot, rp, q, B, dB, g):
    """Fill the link inertia B(q), its partial derivatives dB[k] = dB/dq_k and gravity g(q)."""
    if robot == VGA:
        _vga_mass(rp, q, B)
        _vga_dmass(rp, q, dB)
        _vga_gravity(rp, q, g)
    else:
        _comau_mass(rp, q, B)
        _comau_dmass(rp, q, dB)
        _comau_gravity(rp, q, g)


@njit(cache=True)
def coriolis_from_mass(dB, qd, C):
    """C(q, qd) by Christoffel symbols of the first kind:
    C_ij = sum_k 1/2 (dB_ij/dq_k + dB_ik/dq_j - dB_jk/dq_i) qd_k, so that dB/dt - 2C is skew."""
    n = qd.shape[0]
    for i in range(n):
        for j in range(n):
            acc = 0.0
            for k in range(n):
                acc += 0.5 * (dB[k, i, j] + dB[j, i, k] - dB[i, j, k]) * qd[k]
            C[i, j] = acc


@njit(cache=True)
def solve_spd(A, b, x):
    """Solve A x = b for a small symmetric positive-definite A (Cholesky, no allocation of A)."""
    n = b.shape[0]
    L = np.zeros((n, n))
    for i in range(n):
        for j in range(i + 1):
            s = A[i, j]
            for k in range(j):
                s -= L[i, k] * L[j, k]
            if i == j:
                L[i, i] = math.sqrt(s)
            else:
                L[i, j] = s / L[j, j]
    y = np.empty(n)
    for i in range(n):
        s = b[i]
        for k in range(i):
            s -= L[i, k] * y[k]
        y[i] = s / L[i, i]
    for i in range(n - 1, -1, -1):
        s = y[i]
        for k in range(i + 1, n):
            s -= L[k, i] * x[k]
        x[i] = s / L[i, i]


# ---------------------------------------------------------------------------------------------
# Python-facing models
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class PlanarRobot:
    """A planar arm: kernel id, flat parameter vector, friction and rotor data."""

    robot: int
    rp: np.ndarray
    F_v: np.ndarray
    F_s: np.ndarray
    J_m: np.ndarray
    lengths: np.ndarray
    #: Comau only: q = 0 points up (True) or hangs down (False).
    upright: bool = True

    @property
    def n(self) -> int:
        return self.F_v.shape[0]

    def _terms(self, q):
        n = self.n
        B = np.zeros((n, n))
        dB = np.zeros((n, n, n))
        g = np.zeros(n)
        link_terms(self.robot, self.rp, np.asarray(q, float), B, dB, g)
        return B, dB, g

    def B(self, q, k_r=None) -> np.ndarray:
        """Joint-space inertia; with ``k_r`` the reflected rotor inertias k_r^2 J_m are added."""
        B = self._terms(q)[0]
        if k_r is not None:
            B = B + np.diag(np.asarray(k_r, float) ** 2 * self.J_m)
        return B

    def dB(self, q) -> np.ndarray:
        """dB[k] = partial derivative of B with respect to q_k."""
        return self._terms(q)[1]

    def C(self, q, qd) -> np.ndarray:
        C = np.zeros((self.n, self.n))
        coriolis_from_mass(self._terms(q)[1], np.asarray(qd, float), C)
        return C

    def g(self, q) -> np.ndarray:
        return self._terms(q)[2]

    def friction(self, qd) -> np.ndarray:
        qd = np.asarray(qd, float)
        return self.F_v * qd + self.F_s * np.sign(qd)

    def forward_dynamics(self, q, qd, tau, k_r=None) -> np.ndarray:
        """qdd from (2.19) with the rotor inertias of (5.15)."""
        rhs = np.asarray(tau, float) - self.C(q, qd) @ np.asarray(qd, float) - self.friction(qd) - self.g(q)
        return np.linalg.solve(self.B(q, k_r), rhs)

    def fk(self, q) -> np.ndarray:
        """End-effector position in the plane of motion, shape (..., 2).

        VGA: (x, y) with angles from the horizontal. Comau: (x, z) with angles from the vertical
        (x = sum l_i sin(q_1+..+q_i), z = +-sum l_i cos(...), + when q = 0 is upright).
        """
        q = np.asarray(q, float)
        cum = np.cumsum(q, axis=-1)
        if self.robot == VGA:
            a, b = np.cos(cum), np.sin(cum)
        else:
            a, b = np.sin(cum), (1.0 if self.upright else -1.0) * np.cos(cum)
        return np.stack([(self.lengths * a).sum(-1), (self.lengths * b).sum(-1)], axis=-1)


def vga_arm(cfg) -> PlanarRobot:
    """Build the 2-DoF VGA arm from :class:`selfconf.config.VGAArmCfg`."""
    rp = np.array([cfg.a[0], cfg.a[1], cfg.l[0], cfg.l[1], cfg.m_l[0], cfg.m_l[1],
                   cfg.I_l[0], cfg.I_l[1], cfg.gravity], dtype=float)
    return PlanarRobot(VGA, rp, np.array(cfg.F_v, float), np.array(cfg.F_s, float),
                       np.array(cfg.J_m, float), np.array(cfg.a, float))


def comau_planar(cfg) -> PlanarRobot:
    """Build the Comau Smart3-S2 planar model from :class:`selfconf.config.ComauPlanarCfg`."""
    gm = list(cfg.gamma)
    grav4 = cfg.gravity if cfg.gravity_on_gamma4 else 1.0
    sign = -1.0 if cfg.zero_pose == "upright" else 1.0  # (A.5) as printed is the hanging case
    rp = np.array(gm[:6] + list(cfg.l) + [sign * cfg.gravity, sign * grav4], dtype=float)
    F_s = np.array([gm[6], gm[8], gm[10]], float)  # gamma_7, gamma_9, gamma_11 (A.4)
    F_v = np.array([gm[7], gm[9], gm[11]], float)  # gamma_8, gamma_10, gamma_12 (A.4)
    return PlanarRobot(COMAU, rp, F_v, F_s, np.array(cfg.J_m, float), np.array(cfg.l, float),
                       upright=cfg.zero_pose == "upright")
