"""MJCF model of the UR5 (CB3) and the teleoperation scene of Chapter 12 (Figures 12.1-12.2).

Kinematics are the public standard DH parameters of the UR5 (ros-industrial ``ur_description``):

=====  ===========  ==========  ==========
joint  d, m         a, m        alpha, rad
=====  ===========  ==========  ==========
1      0.089159     0           pi/2
2      0            -0.425      0
3      0            -0.39225    0
4      0.10915      0           pi/2
5      0.09465      0           -pi/2
6      0.0823       0           0
=====  ===========  ==========  ==========

Every joint turns about the z axis of its DH frame; the MJCF body of joint i+1 sits at
(a_i, 0, d_i) of frame i, turned by alpha_i about x, so MuJoCo's forward kinematics and
:func:`forward_kinematics` (the DH product Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)) agree to rounding
(a test checks it). The robot frame O-xyz of the thesis is the base frame: z up, the operator in
front (+y, the scene of :class:`~selfconf.config.TeleopSceneCfg`). p_e is the tool flange centre.

===============================  ==========================  =======================================
quantity                         value                       source
===============================  ==========================  =======================================
DH parameters                    table above                 ``ur_description`` (real)
joint ranges                     +-360 deg, every joint      UR5 CB3 data sheet (real); the
                                                             teleoperation never nears them
max joint speeds                 180 deg/s, every joint      UR5 CB3 data sheet (real)
torque limits                    150, 150, 150, 28, 28, 28   UR5 CB3 joint sizes 3 and 1 (real,
                                 N m                         rated)
link masses                      3.7, 8.393, 2.275, 1.219,   ``ur_description`` (real)
                                 1.219, 0.1879 kg
link inertias                    from the capsule shapes     ours (MuJoCo computes them from the mass)
reflected rotor inertia          ARMATURE below              ours (order of J_m k_r^2, k_r = 101)
lateral link offsets             upper arm 0.136 m, forearm  ``ur_description`` shoulder / elbow
                                 0.016 m along the joint     offsets (0.13585, -0.1197; real), used
                                 axes                        for the collision capsules only: the DH
                                                             chain folds them into d4
collision geometry               6 capsules                  ours, around the real link envelopes
velocity loop, gravity           as the Comau model          ours (:mod:`selfconf.robots.comau_smart3`)
home configuration               :data:`HOME_DEG`            ours: tool down, in front of the box
===============================  ==========================  =======================================

Scene: the table top at ``scene.table_z`` (the base stands on a riser), the box on it; both are
obstacles (d_O of (9.9) is the minimum robot-obstacle distance over the two), contacts are
disabled and a collision is d_O <= 0, as in Chapter 9. The target p* is a mocap site.
"""

from __future__ import annotations

import functools
import math

import mujoco
import numpy as np

from selfconf.config import EnvCfg, TeleopSceneCfg
from selfconf.robots.comau_smart3 import reflected_inertia

#: Standard DH parameters (d, a, alpha) of joints 1-6, m and rad (``ur_description``).
DH_D = (0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823)
DH_A = (0.0, -0.425, -0.39225, 0.0, 0.0, 0.0)
DH_ALPHA = (math.pi / 2, 0.0, 0.0, math.pi / 2, -math.pi / 2, 0.0)

JOINT_NAMES = ("shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3")
BODY_NAMES = ("shoulder", "upper_arm", "forearm", "wrist1", "wrist2", "wrist3")
JOINT_RANGE_DEG = np.array([[-360.0, 360.0]] * 6)
JOINT_VMAX_DEG = np.full(6, 180.0)
TORQUE_LIMIT = np.array([150.0, 150.0, 150.0, 28.0, 28.0, 28.0])
MASS = (3.7, 8.393, 2.275, 1.219, 1.219, 0.1879)
ARMATURE = np.array([0.4, 0.4, 0.2, 0.05, 0.05, 0.05])
#: Lateral offsets of the upper arm and forearm along their joint axes, m (``ur_description``).
UPPER_ARM_OFFSET, FOREARM_OFFSET = 0.13585, 0.13585 - 0.1197
#: Collision capsules (name, body index, from, to, radius), in the body's DH frame, m (ours).
CAPSULES = (
    ("shoulder_col", 0, (0.0, 0.0, -0.05), (0.0, 0.0, 0.09), 0.065),
    ("upper_arm_col", 1, (0.0, 0.0, UPPER_ARM_OFFSET), (DH_A[1], 0.0, UPPER_ARM_OFFSET), 0.06),
    ("forearm_col", 2, (0.0, 0.0, FOREARM_OFFSET), (DH_A[2], 0.0, FOREARM_OFFSET), 0.045),
    ("wrist1_col", 3, (0.0, 0.0, 0.0), (0.0, 0.0, DH_D[3]), 0.045),
    ("wrist2_col", 4, (0.0, 0.0, 0.0), (0.0, 0.0, DH_D[4]), 0.045),
    ("wrist3_col", 5, (0.0, 0.0, 0.0), (0.0, 0.0, DH_D[5]), 0.04),
)
COLLISION_GEOMS = tuple(c[0] for c in CAPSULES)
#: Home configuration, deg (ours): flange at (-0.11, 0.49, 0.43) m, above the box, tool down.
HOME_DEG = np.array([-90.0, -90.0, 90.0, -90.0, -90.0, 0.0])

EE_SITE = "ee"
TARGET_BODY = TARGET_SITE = "target"
BOX_GEOM, TABLE_GEOM, OBSTACLE_BODY = "box", "table", "box_body"
OBSTACLE_GEOMS = (BOX_GEOM, TABLE_GEOM)


def home_qpos() -> np.ndarray:
    return np.deg2rad(HOME_DEG)


def joint_limits() -> np.ndarray:
    """Joint ranges, rad, shape (6, 2)."""
    return np.deg2rad(JOINT_RANGE_DEG)


def velocity_limits() -> np.ndarray:
    """Maximum joint speeds, rad/s: the bounds of the action qdot*."""
    return np.deg2rad(JOINT_VMAX_DEG)


def dh_transform(theta, d: float, a: float, alpha: float) -> np.ndarray:
    """Rz(theta) Tz(d) Tx(a) Rx(alpha), 4x4."""
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct],
                     [st, ct * ca, -ct * sa, a * st],
                     [0.0, sa, ca, d],
                     [0.0, 0.0, 0.0, 1.0]])


def link_frames(q) -> list[np.ndarray]:
    """The pose (4x4, base frame) of each joint's body: DH frame i-1 turned by q_i about its z
    axis, the frame :data:`CAPSULES` and the MPC's spheres are written in (MuJoCo's body pose)."""
    T = np.eye(4)
    out = []
    for i in range(6):
        ct, st = math.cos(q[i]), math.sin(q[i])
        Rz = np.array([[ct, -st, 0, 0], [st, ct, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])
        out.append(T @ Rz)
        T = T @ dh_transform(q[i], DH_D[i], DH_A[i], DH_ALPHA[i])
    return out


def forward_kinematics(q) -> np.ndarray:
    """p_e = k(q): the flange centre in the base frame, m (the DH product)."""
    T = np.eye(4)
    for i in range(6):
        T = T @ dh_transform(q[i], DH_D[i], DH_A[i], DH_ALPHA[i])
    return T[:3, 3].copy()


def _f(*v) -> str:
    return " ".join(f"{float(x):.9g}" for x in v)


def _quat_x(alpha: float) -> str:
    return _f(math.cos(alpha / 2), math.sin(alpha / 2), 0.0, 0.0)


def _xml(scene: TeleopSceneCfg, env: EnvCfg, kv: np.ndarray) -> str:
    rng, vmax = joint_limits(), velocity_limits()
    tz = scene.table_z
    bx, by, bz = scene.box_centre_3d

    def body(i: int, inner: str) -> str:
        pos = _f(0, 0, 0) if i == 0 else _f(DH_A[i - 1], 0.0, DH_D[i - 1])
        quat = _f(1, 0, 0, 0) if i == 0 else _quat_x(DH_ALPHA[i - 1])
        caps = "".join(
            f'\n<geom name="{n}" type="capsule" material="{"robot" if b < 3 else "dark"}" size="{r:.9g}" '
            f'mass="{MASS[i] if j == 0 else 0:.9g}" fromto="{_f(*p0, *p1)}"/>'
            for j, (n, b, p0, p1, r) in enumerate(c for c in CAPSULES if c[1] == i))
        return (f'<body name="{BODY_NAMES[i]}" pos="{pos}" quat="{quat}" gravcomp="1">'
                f'\n<joint name="{JOINT_NAMES[i]}" axis="0 0 1" range="{_f(*rng[i])}" armature="{ARMATURE[i]:.9g}"/>'
                f'{caps}\n{inner}\n</body>')

    chain = f'<site name="{EE_SITE}" pos="{_f(0, 0, DH_D[5])}" size="0.012" rgba="0 0.8 0 1"/>'
    for i in reversed(range(6)):
        chain = body(i, chain)
    actuators = "\n    ".join(
        f'<velocity name="v{i + 1}" joint="{JOINT_NAMES[i]}" kv="{kv[i]:.9g}" '
        f'ctrlrange="{_f(-vmax[i], vmax[i])}" forcerange="{_f(-TORQUE_LIMIT[i], TORQUE_LIMIT[i])}"/>'
        for i in range(6))
    tx, ty = scene.table_centre
    sx, sy = scene.table_size
    hx, hy, hz = (0.5 * s for s in scene.box_size)
    return f"""<mujoco model="ur5_teleoperation">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{env.physics_dt:.9g}" integrator="implicitfast" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <default>
    <geom contype="0" conaffinity="0" group="0"/>
    <joint limited="true" damping="0" solreflimit="0.01 1"/>
  </default>
  <visual><global offwidth="640" offheight="480"/></visual>
  <asset>
    <material name="robot" rgba="0.6 0.7 0.8 1"/>
    <material name="dark" rgba="0.25 0.25 0.25 1"/>
    <material name="table" rgba="0.8 0.75 0.65 1"/>
    <material name="box" rgba="0.85 0.15 0.1 1"/>
  </asset>
  <worldbody>
    <light name="top" pos="0 0.3 2.5" dir="0 0 -1"/>
    <camera name="overview" pos="1.6 -1.3 1.0" xyaxes="0.63 0.78 0 -0.3 0.24 0.92"/>
    <geom name="{TABLE_GEOM}" type="box" material="table" pos="{_f(tx, ty, tz - 0.02)}" size="{_f(0.5 * sx, 0.5 * sy, 0.02)}"/>
    <geom name="riser" type="cylinder" material="dark" pos="{_f(0, 0, 0.5 * tz)}" size="{_f(0.08, -0.5 * tz)}"/>
    <body name="{OBSTACLE_BODY}" pos="{_f(bx, by, bz)}">
      <geom name="{BOX_GEOM}" type="box" material="box" size="{_f(hx, hy, hz)}"/>
    </body>
    <body name="{TARGET_BODY}" mocap="true" pos="{_f(*forward_kinematics(home_qpos()))}">
      <site name="{TARGET_SITE}" type="sphere" size="0.02" rgba="0.1 0.8 0.1 1"/>
    </body>
    {chain}
  </worldbody>
  <actuator>
    {actuators}
  </actuator>
</mujoco>
"""


@functools.lru_cache(maxsize=8)
def build_mjcf(scene: TeleopSceneCfg, env: EnvCfg) -> str:
    """The MJCF (XML string) of the UR5 in the Chapter 12 scene; kv_i = ``env.velocity_gain`` *
    M_ii(home), rescheduled by :class:`~selfconf.robots.comau_smart3.VelocityLoop` each step."""
    provisional = _xml(scene, env, np.ones(6))
    kv = env.velocity_gain * reflected_inertia(provisional, home_qpos())
    return _xml(scene, env, kv)
