"""Epson VT6 (VT6-A901S) kinematics and limits (Chapter 13, Table 13.1).

Joint ranges, speeds and torques are the thesis' Table 13.1. The kinematics are the public
standard-DH parameters of the VT6-A901S (920 mm reach): d1 = 0.412, a1 = 0.100, a2 = 0.420,
d4 = 0.400, d6 = 0.080 m (``DH`` below; joint offsets are ours, see ``DH``).
"""

from __future__ import annotations

import numpy as np

JOINT_NAMES = ("j1", "j2", "j3", "j4", "j5", "j6")

#: Table 13.1: position range (deg), velocity limit (deg/s), torque (N m).
JOINT_RANGE_DEG = np.array([[-170.0, 170.0], [-160.0, 65.0], [-51.0, 190.0],
                            [-200.0, 200.0], [-125.0, 125.0], [-360.0, 360.0]])
JOINT_VMAX_DEG = np.array([166.2, 122.2, 118.8, 271.4, 296.8, 293.2])
TORQUE_LIMIT = np.array([50.0, 50.0, 50.0, 12.0, 12.0, 7.0])

#: Standard DH rows (a, alpha, d, theta_offset), m and rad.
DH = np.array([
    [0.100, -np.pi / 2, 0.412, 0.0],
    [0.420, 0.0, 0.0, -np.pi / 2],
    [0.0, -np.pi / 2, 0.0, 0.0],
    [0.0, np.pi / 2, 0.400, 0.0],
    [0.0, -np.pi / 2, 0.0, 0.0],
    [0.0, 0.0, 0.080, 0.0],
])


def joint_limits() -> np.ndarray:
    """Joint ranges, rad, shape (6, 2) as [lower, upper] (Table 13.1)."""
    return np.deg2rad(JOINT_RANGE_DEG)


def velocity_limits() -> np.ndarray:
    """Maximum joint speeds, rad/s, shape (6,) (Table 13.1)."""
    return np.deg2rad(JOINT_VMAX_DEG)


def dh_transform(a: float, alpha: float, d: float, theta: float) -> np.ndarray:
    """Homogeneous transform of one standard-DH row."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct],
                     [st, ct * ca, -ct * sa, a * st],
                     [0.0, sa, ca, d],
                     [0.0, 0.0, 0.0, 1.0]])


def fk(q) -> np.ndarray:
    """Flange pose (4x4) in the base frame at joint angles ``q`` (rad), by the DH product."""
    q = np.asarray(q, dtype=float)
    if q.shape != (6,):
        raise ValueError(f"q must have shape (6,), got {q.shape}")
    t = np.eye(4)
    for (a, alpha, d, off), qi in zip(DH, q):
        t = t @ dh_transform(a, alpha, d, qi + off)
    return t
